// `omnidwa make-world KIND --out FILE.stl`: writes one of the procedural test worlds
// (omnidwa/io/worlds.hpp) as a byte-for-byte reproducible binary STL; KIND may also be a
// Gazebo world (.sdf, .world): its known collisions, placed, as one STL.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "command.hpp"
#include "omnidwa/io/mesh_entry.hpp"
#include "omnidwa/io/mesh_io.hpp"
#include "omnidwa/io/sdf_world.hpp"
#include "omnidwa/io/worlds.hpp"

namespace {

struct MakeWorldOptions {
  std::string kind;
  std::filesystem::path out;
  double distance_m = 0.0;
  double offset_m = 0.0;
  double slot_height_m = 0.0;
  double slot_length_m = 0.0;
  std::vector<double> size_m;
  bool floor = false;
  // Suite kinds (docs/safety-suites.md).
  double door_offset_m = 0.0;
  double door_width_m = 0.0;
  double turn_m = 0.0;
  int rows = 0;
  int cols = 0;
  std::vector<double> spacing_m;
  double y_offset_m = 0.0;
  double jitter_m = 0.0;
  std::uint64_t seed = 0;
  omnidwa::io::SdfWorldOptions sdf;
};

bool is_sdf(const std::string& k) {
  const std::string ext = std::filesystem::path(k).extension().string();
  return ext == ".sdf" || ext == ".world";
}

// The floor reaches at least 3 m past the last obstacle.
void extend_floor(omnidwa::io::FloorParams& f, double last_x_m) { f.x_max_m = std::max(f.x_max_m, last_x_m + 3.0); }

std::function<int()> setup_make_world(CLI::App& sub) {
  auto o = std::make_shared<MakeWorldOptions>();
  sub.add_option("kind", o->kind,
                 "world kind: wall | box | gaps | room | default | floor | doorway | corridor | poles | u_trap | "
                 "closed_room | wall_around, or a Gazebo world file (.sdf, .world)")
      ->required()
      ->check([](const std::string& k) -> std::string {
        if (is_sdf(k)) return {};
        const auto& kinds = omnidwa::io::all_world_kinds();
        if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) return {};
        std::string list;
        for (const auto& x : kinds) list += (list.empty() ? "" : ", ") + x;
        return "'" + k + "' is neither a world kind (" + list + ") nor an .sdf / .world file";
      });
  sub.add_option("--out,-o", o->out, "output binary STL file")->required();
  auto* distance = sub.add_option("--distance", o->distance_m, "wall: x of the wall [m] (4); box: x of the box [m] (4)");
  auto* offset = sub.add_option("--offset", o->offset_m, "box: y of the box centre [m] (0 = on the path; 0.8 = beside)");
  auto* size = sub.add_option("--size", o->size_m, "box: full extents X Y Z [m] (0.6 0.6 3)")->expected(3);
  auto* slot_h = sub.add_option("--slot-height", o->slot_height_m, "gaps: short side of each slot [m] (0.75)");
  auto* slot_l = sub.add_option("--slot-length", o->slot_length_m, "gaps: long side of each slot [m] (1.3)");
  auto* floor = sub.add_flag("--floor", o->floor, "wall, box, gaps: add a floor slab (top at z = 0)");
  auto* door_offset = sub.add_option("--door-offset", o->door_offset_m, "doorway: y of the door's centre [m] (0)");
  auto* door_width = sub.add_option("--door-width", o->door_width_m, "doorway: width of the door [m] (1.8)");
  auto* turn = sub.add_option("--turn", o->turn_m, "corridor: length of a second leg along +y [m] (0 = straight)");
  auto* rows = sub.add_option("--rows", o->rows, "poles: rows along x (4)");
  auto* cols = sub.add_option("--cols", o->cols, "poles: columns along y (5)");
  auto* spacing = sub.add_option("--spacing", o->spacing_m, "poles: spacing X Y [m] (1.7 2.1)")->expected(2);
  auto* y_offset = sub.add_option("--y-offset", o->y_offset_m, "poles: y of the middle column [m] (0)");
  auto* jitter = sub.add_option("--jitter", o->jitter_m, "poles: position jitter half-width [m] (0.15)");
  auto* seed = sub.add_option("--seed", o->seed, "poles: jitter seed (7)");
  auto* model_path = sub.add_option("--model-path", o->sdf.model_paths,
                                    "SDF world: a folder searched for model://NAME (repeatable; then $GAZEBO_MODEL_PATH)");
  auto* plane_size = sub.add_option("--plane-size", o->sdf.plane_size_m, "SDF world: side of the square a <plane> becomes [m] (20)");

  return [o, distance, offset, size, slot_h, slot_l, floor, door_offset, door_width, turn, rows, cols, spacing,
          y_offset, jitter, seed, model_path, plane_size]() -> int {
    namespace io = omnidwa::io;
    const std::string& k = o->kind;
    if (is_sdf(k)) {
      for (CLI::Option* opt : {distance, offset, size, slot_h, slot_l, floor, door_offset, door_width, turn, rows, cols,
                               spacing, y_offset, jitter, seed})
        if (opt->count())
          throw std::invalid_argument("make-world: option " + opt->get_name() + " does not apply to an SDF world");
      const io::SdfWorld w = io::load_sdf_world(k, o->sdf);
      omnidwa::TriangleMesh mesh;
      for (const auto& e : w.known) mesh.append(io::load_mesh_entry(e));
      io::write_stl_binary(mesh, o->out, "omnidwa make-world from SDF");
      const auto b = mesh.bounds();
      fmt::print("wrote {}: SDF world '{}' ({}), {} known collisions ({} unknown left out), {} triangles, bounds "
                 "[{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}] m\n",
                 o->out.string(), w.world_name, k, w.known.size(), w.unknown.size(), mesh.size(), b[0].x(), b[0].y(),
                 b[0].z(), b[1].x(), b[1].y(), b[1].z());
      return 0;
    }
    for (CLI::Option* opt : {model_path, plane_size})
      if (opt->count())
        throw std::invalid_argument("make-world: option " + opt->get_name() + " applies only to an SDF world");
    // An option the kind does not use is an error, not silently ignored.
    const auto only_for = [&](CLI::Option* opt, std::initializer_list<const char*> kinds) {
      if (opt->count() == 0) return;
      for (const char* ok : kinds)
        if (k == ok) return;
      std::string list;
      for (const char* ok : kinds) list += (list.empty() ? "" : ", ") + std::string(ok);
      throw std::invalid_argument("make-world: option " + opt->get_name() + " does not apply to kind '" + k +
                                  "' (only to: " + list + ")");
    };
    only_for(distance, {"wall", "box", "doorway", "wall_around", "poles"});
    only_for(offset, {"box"});
    only_for(size, {"box"});
    only_for(slot_h, {"gaps"});
    only_for(slot_l, {"gaps"});
    only_for(floor, {"wall", "box", "gaps"});
    only_for(door_offset, {"doorway"});
    only_for(door_width, {"doorway"});
    only_for(turn, {"corridor"});
    for (CLI::Option* opt : {rows, cols, spacing, y_offset, jitter, seed}) only_for(opt, {"poles"});

    std::vector<io::BoxPiece> boxes;
    if (k == "wall") {
      io::WallWorldParams p;
      if (distance->count()) p.distance_m = o->distance_m;
      p.floor.enabled = o->floor;
      extend_floor(p.floor, p.distance_m);
      boxes = io::wall_world_boxes(p);
    } else if (k == "box") {
      io::BoxWorldParams p;
      if (distance->count()) p.x_m = o->distance_m;
      if (offset->count()) p.offset_m = o->offset_m;
      if (size->count()) p.size_m = omnidwa::Vec3(o->size_m[0], o->size_m[1], o->size_m[2]);
      p.floor.enabled = o->floor;
      extend_floor(p.floor, p.x_m);
      boxes = io::box_world_boxes(p);
    } else if (k == "gaps") {
      io::GapsWorldParams p;
      if (slot_h->count()) p.slot_height_m = o->slot_height_m;
      if (slot_l->count()) p.slot_length_m = o->slot_length_m;
      p.floor.enabled = o->floor;
      p.floor.half_width_m = 0.5 * p.width_m;
      extend_floor(p.floor, std::max(p.wall_x_m[0], p.wall_x_m[1]));
      boxes = io::gaps_world_boxes(p);
    } else if (k == "doorway") {
      io::DoorwayWorldParams p;
      if (distance->count()) p.wall_x_m = o->distance_m;
      if (door_offset->count()) p.door_offset_m = o->door_offset_m;
      if (door_width->count()) p.door_width_m = o->door_width_m;
      boxes = io::doorway_world_boxes(p);
    } else if (k == "corridor") {
      io::CorridorWorldParams p;
      if (turn->count()) p.turn_length_m = o->turn_m;
      boxes = io::corridor_world_boxes(p);
    } else if (k == "poles") {
      io::PolesWorldParams p;
      if (distance->count()) p.first_x_m = o->distance_m;
      if (rows->count()) p.rows = o->rows;
      if (cols->count()) p.cols = o->cols;
      if (spacing->count()) {
        p.spacing_x_m = o->spacing_m[0];
        p.spacing_y_m = o->spacing_m[1];
      }
      if (y_offset->count()) p.y_offset_m = o->y_offset_m;
      if (jitter->count()) p.jitter_m = o->jitter_m;
      if (seed->count()) p.seed = o->seed;
      boxes = io::poles_world_boxes(p);
    } else if (k == "wall_around") {
      io::WallAroundWorldParams p;
      if (distance->count()) p.wall_x_m = o->distance_m;
      boxes = io::wall_around_world_boxes(p);
    } else {
      boxes = io::world_boxes(k);
    }
    const omnidwa::TriangleMesh mesh = io::to_mesh(boxes);
    io::write_stl_binary(mesh, o->out, "omnidwa make-world " + k);
    const auto b = mesh.bounds();
    fmt::print("wrote {}: world '{}', {} boxes, {} triangles, bounds [{:.3f}, {:.3f}, {:.3f}] .. [{:.3f}, {:.3f}, {:.3f}] m\n",
               o->out.string(), k, boxes.size(), mesh.size(), b[0].x(), b[0].y(), b[0].z(), b[1].x(), b[1].y(),
               b[1].z());
    return 0;
  };
}

static omnidwa::cli::Registrar reg_make_world{{"make-world", "write a procedural test world (wall, box, gaps, room, default, or a suite kind: floor, doorway, corridor, poles, u_trap, closed_room, wall_around) as binary STL", setup_make_world}};

}  // namespace
