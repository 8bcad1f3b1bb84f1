// The suite worlds (floor, doorway, corridor, poles, u_trap, closed_room, wall_around): boxes
// on a floor for scenarios/safety and scenarios/escape (docs/safety-suites.md).
#include "omnidwa/io/worlds.hpp"
#include "world_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace omnidwa::io {

using namespace world_detail;

namespace {

void add_box_if_solid(std::vector<BoxPiece>& out, const Vec3& lo, const Vec3& hi) {
  if ((hi - lo).minCoeff() > kMinPiece_m) out.push_back(aabb(lo, hi));
}

// splitmix64 (Steele, Lea, Flood 2014): a fixed integer sequence, so a seeded world is the same
// on every platform (std:: distributions are implementation-defined).
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in [-1, 1) from the top 53 bits.
double unit_symmetric(std::uint64_t& state) {
  return 2.0 * (static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53) - 1.0;
}

}  // namespace

std::vector<std::string> FloorWorldParams::validate() const {
  Problems pr;
  if (!floor.enabled) pr.note("floor.enabled = false: the floor world is only its floor");
  check_floor(pr, floor);
  return pr.list;
}

std::vector<std::string> DoorwayWorldParams::validate() const {
  Problems pr;
  pr.finite("wall_x_m", wall_x_m);
  pr.positive("thickness_m", thickness_m);
  pr.positive("width_m", width_m);
  pr.positive("height_m", height_m);
  pr.positive("door_width_m", door_width_m);
  pr.positive("door_height_m", door_height_m);
  pr.finite("door_offset_m", door_offset_m);
  check_floor(pr, floor);
  if (!pr.list.empty()) return pr.list;
  if (std::abs(door_offset_m) + 0.5 * door_width_m > 0.5 * width_m)
    pr.add("door_offset_m", door_offset_m, "puts the door (door_width_m " + std::to_string(door_width_m) +
                                               ") outside the wall's width");
  if (door_height_m > height_m) pr.add("door_height_m", door_height_m, "must be <= height_m");
  return pr.list;
}

std::vector<std::string> CorridorWorldParams::validate() const {
  Problems pr;
  pr.finite("start_x_m", start_x_m);
  pr.finite("end_x_m", end_x_m);
  pr.positive("width_m", width_m);
  pr.positive("height_m", height_m);
  pr.positive("wall_thickness_m", wall_thickness_m);
  if (!(std::isfinite(turn_length_m) && turn_length_m >= 0.0))
    pr.add("turn_length_m", turn_length_m, "must be finite and >= 0");
  if (pr.list.empty() && !(end_x_m - start_x_m > width_m))
    pr.add("end_x_m", end_x_m, "must exceed start_x_m + width_m");
  if (pr.list.empty() && turn_length_m > 0.0 && !(turn_length_m > 0.5 * width_m + wall_thickness_m))
    pr.add("turn_length_m", turn_length_m, "must exceed width_m / 2 + wall_thickness_m (or be 0)");
  return pr.list;
}

std::vector<std::string> PolesWorldParams::validate() const {
  Problems pr;
  if (rows < 1) pr.add("rows", rows, "must be >= 1");
  if (cols < 1) pr.add("cols", cols, "must be >= 1");
  pr.finite("first_x_m", first_x_m);
  pr.positive("spacing_x_m", spacing_x_m);
  pr.positive("spacing_y_m", spacing_y_m);
  pr.finite("y_offset_m", y_offset_m);
  pr.positive("pole_size_m", pole_size_m);
  pr.positive("height_m", height_m);
  if (!(std::isfinite(jitter_m) && jitter_m >= 0.0)) pr.add("jitter_m", jitter_m, "must be finite and >= 0");
  check_floor(pr, floor);
  if (!pr.list.empty()) return pr.list;
  // Poles of neighbouring rows / columns may not touch, whatever the jitter.
  const double min_spacing = std::min(spacing_x_m, spacing_y_m);
  if (pole_size_m + 2.0 * jitter_m >= min_spacing)
    pr.add("jitter_m", jitter_m, "lets neighbouring poles touch (pole_size_m + 2 jitter_m >= the smaller spacing)");
  return pr.list;
}

std::vector<std::string> UTrapWorldParams::validate() const {
  Problems pr;
  pr.finite("back_x_m", back_x_m);
  pr.positive("inner_width_m", inner_width_m);
  pr.positive("depth_m", depth_m);
  pr.positive("thickness_m", thickness_m);
  pr.positive("height_m", height_m);
  check_floor(pr, floor);
  return pr.list;
}

std::vector<std::string> ClosedRoomWorldParams::validate() const {
  Problems pr;
  for (auto& e : room.validate()) pr.note("room." + e);
  check_floor(pr, floor);
  return pr.list;
}

std::vector<std::string> WallAroundWorldParams::validate() const {
  Problems pr;
  pr.finite("wall_x_m", wall_x_m);
  pr.positive("thickness_m", thickness_m);
  pr.finite("wall_y_min_m", wall_y_min_m);
  pr.finite("wall_y_max_m", wall_y_max_m);
  pr.positive("ceiling_z_m", ceiling_z_m);
  pr.positive("ceiling_thickness_m", ceiling_thickness_m);
  if (!floor.enabled) pr.note("floor.enabled = false: wall_around needs its floor (it also sizes the ceiling)");
  check_floor(pr, floor);
  if (pr.list.empty() && !(wall_y_max_m > wall_y_min_m)) pr.add("wall_y_max_m", wall_y_max_m, "must be > wall_y_min_m");
  return pr.list;
}

std::vector<BoxPiece> floor_world_boxes(const FloorWorldParams& p) {
  throw_if(p.validate(), "floor world");
  std::vector<BoxPiece> out;
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> doorway_world_boxes(const DoorwayWorldParams& p) {
  throw_if(p.validate(), "doorway world");
  const double x0 = p.wall_x_m - 0.5 * p.thickness_m, x1 = p.wall_x_m + 0.5 * p.thickness_m;
  const double W2 = 0.5 * p.width_m, H = p.height_m;
  const double d0 = p.door_offset_m - 0.5 * p.door_width_m, d1 = p.door_offset_m + 0.5 * p.door_width_m;
  std::vector<BoxPiece> out;
  add_box_if_solid(out, Vec3(x0, -W2, 0.0), Vec3(x1, d0, H));                  // -y of the door
  add_box_if_solid(out, Vec3(x0, d1, 0.0), Vec3(x1, W2, H));                   // +y of the door
  add_box_if_solid(out, Vec3(x0, d0, p.door_height_m), Vec3(x1, d1, H));       // lintel
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> corridor_world_boxes(const CorridorWorldParams& p) {
  throw_if(p.validate(), "corridor world");
  const double t = p.wall_thickness_m, w2 = 0.5 * p.width_m, H = p.height_m;
  const double x0 = p.start_x_m, xe = p.end_x_m;
  std::vector<BoxPiece> out;
  if (p.turn_length_m <= 0.0) {
    out.push_back(aabb(Vec3(x0, -w2 - t, -t), Vec3(xe, w2 + t, 0.0)));     // floor
    out.push_back(aabb(Vec3(x0, -w2 - t, H), Vec3(xe, w2 + t, H + t)));    // ceiling
    out.push_back(aabb(Vec3(x0, -w2 - t, 0.0), Vec3(xe, -w2, H)));         // -y wall
    out.push_back(aabb(Vec3(x0, w2, 0.0), Vec3(xe, w2 + t, H)));           // +y wall
    return out;
  }
  const double xo = xe + w2;     // outer (+x) inner face of the corner
  const double xi = xe - w2;     // inner (-x) face of the second leg
  const double y1 = p.turn_length_m;
  // First leg (along +x) up to the corner's outer wall; second leg (along +y) beside it.
  out.push_back(aabb(Vec3(x0, -w2 - t, -t), Vec3(xo + t, w2 + t, 0.0)));   // floor, leg 1
  out.push_back(aabb(Vec3(x0, -w2 - t, H), Vec3(xo + t, w2 + t, H + t)));  // ceiling, leg 1
  out.push_back(aabb(Vec3(xi - t, w2 + t, -t), Vec3(xo + t, y1, 0.0)));    // floor, leg 2
  out.push_back(aabb(Vec3(xi - t, w2 + t, H), Vec3(xo + t, y1, H + t)));   // ceiling, leg 2
  out.push_back(aabb(Vec3(x0, -w2 - t, 0.0), Vec3(xo + t, -w2, H)));       // -y wall (outer)
  out.push_back(aabb(Vec3(xo, -w2, 0.0), Vec3(xo + t, y1, H)));            // +x wall (outer)
  out.push_back(aabb(Vec3(x0, w2, 0.0), Vec3(xi, w2 + t, H)));             // +y wall of leg 1 (inner)
  out.push_back(aabb(Vec3(xi - t, w2 + t, 0.0), Vec3(xi, y1, H)));         // -x wall of leg 2 (inner)
  return out;
}

std::vector<BoxPiece> poles_world_boxes(const PolesWorldParams& p) {
  throw_if(p.validate(), "poles world");
  std::uint64_t state = p.seed;
  std::vector<BoxPiece> out;
  const double s = p.pole_size_m;
  for (int i = 0; i < p.rows; ++i)
    for (int j = 0; j < p.cols; ++j) {
      const double jx = p.jitter_m * unit_symmetric(state);
      const double jy = p.jitter_m * unit_symmetric(state);
      const double x = p.first_x_m + i * p.spacing_x_m + jx;
      const double y = p.y_offset_m + (j - 0.5 * (p.cols - 1)) * p.spacing_y_m + jy;
      out.push_back({Vec3(x, y, 0.5 * p.height_m), Vec3(s, s, p.height_m), Quat::Identity()});
    }
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> u_trap_world_boxes(const UTrapWorldParams& p) {
  throw_if(p.validate(), "u_trap world");
  const double t = p.thickness_m, w2 = 0.5 * p.inner_width_m, H = p.height_m;
  const double xb = p.back_x_m, xf = p.back_x_m - p.depth_m;
  std::vector<BoxPiece> out;
  out.push_back(aabb(Vec3(xb, -w2 - t, 0.0), Vec3(xb + t, w2 + t, H)));  // back wall
  out.push_back(aabb(Vec3(xf, -w2 - t, 0.0), Vec3(xb, -w2, H)));        // -y arm
  out.push_back(aabb(Vec3(xf, w2, 0.0), Vec3(xb, w2 + t, H)));          // +y arm
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> closed_room_world_boxes(const ClosedRoomWorldParams& p) {
  throw_if(p.validate(), "closed_room world");
  std::vector<BoxPiece> out = room_world_boxes(p.room);
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> wall_around_world_boxes(const WallAroundWorldParams& p) {
  throw_if(p.validate(), "wall_around world");
  const auto& f = p.floor;
  std::vector<BoxPiece> out;
  add_floor(out, f);
  out.push_back(aabb(Vec3(f.x_min_m, -f.half_width_m, p.ceiling_z_m),
                     Vec3(f.x_max_m, f.half_width_m, p.ceiling_z_m + p.ceiling_thickness_m)));  // ceiling
  out.push_back(aabb(Vec3(p.wall_x_m - 0.5 * p.thickness_m, p.wall_y_min_m, 0.0),
                     Vec3(p.wall_x_m + 0.5 * p.thickness_m, p.wall_y_max_m, p.ceiling_z_m)));  // wall
  return out;
}

}  // namespace omnidwa::io
