#include "omnidwa/io/worlds.hpp"
#include "world_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omnidwa::io {

namespace {

using namespace world_detail;

// One wall of the gaps world: slab x in [x - t/2, x + t/2], |y| <= W/2, z in [0, H], minus the
// rotated slot. Axis-aligned pieces cover the slab outside the slot's bounding box (wy, wz
// half extents); inside it, the four corner triangles between slot and bounding box are each
// covered by one slot-aligned box standing on the slot edge that is the triangle's hypotenuse
// (edge length l, depth = triangle height l |cos a| |sin a|).
std::vector<BoxPiece> slotted_wall(const GapsWorldParams& p, double x, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double ac = std::abs(c), as = std::abs(s);
  const double L = p.slot_length_m, h = p.slot_height_m, t = p.thickness_m;
  const double W2 = 0.5 * p.width_m, H = p.height_m, zc = p.path_z_m;
  const double wy = 0.5 * L * ac + 0.5 * h * as;
  const double wz = 0.5 * L * as + 0.5 * h * ac;
  const double x0 = x - 0.5 * t, x1 = x + 0.5 * t;
  std::vector<BoxPiece> out;
  add_if_solid(out, aabb(Vec3(x0, -W2, 0.0), Vec3(x1, -wy, H)));       // -y side, full height
  add_if_solid(out, aabb(Vec3(x0, wy, 0.0), Vec3(x1, W2, H)));         // +y side, full height
  add_if_solid(out, aabb(Vec3(x0, -wy, 0.0), Vec3(x1, wy, zc - wz)));  // below the slot's box
  add_if_solid(out, aabb(Vec3(x0, -wy, zc + wz), Vec3(x1, wy, H)));    // above the slot's box
  // Slot frame: u along the long side, v along the short side; box frame x, y, z = x, u, v.
  const Quat q(Eigen::AngleAxisd(angle, Vec3::UnitX()));
  const Vec3 C(x, 0.0, zc), u = q * Vec3::UnitY(), v = q * Vec3::UnitZ();
  const double dL = L * ac * as, dh = h * ac * as;
  for (const double sign : {1.0, -1.0}) {
    add_if_solid(out, {C + sign * (0.5 * h + 0.5 * dL) * v, Vec3(t, L, dL), q});  // on a long edge
    add_if_solid(out, {C + sign * (0.5 * L + 0.5 * dh) * u, Vec3(t, dh, h), q});  // on a short edge
  }
  return out;
}

}  // namespace

bool BoxPiece::contains(const Vec3& p_W, double tol) const {
  const Vec3 local = q_W_box.conjugate() * (p_W - center_W);
  return (local.cwiseAbs() - (0.5 * size + Vec3::Constant(tol))).maxCoeff() <= 0.0;
}

TriangleMesh to_mesh(const std::vector<BoxPiece>& pieces) {
  TriangleMesh m;
  for (const auto& b : pieces) m.append(make_box(b.center_W, b.size, b.q_W_box));
  return m;
}

bool inside_any(const std::vector<BoxPiece>& pieces, const Vec3& p_W, double tol) {
  for (const auto& b : pieces)
    if (b.contains(p_W, tol)) return true;
  return false;
}

std::vector<std::string> WallWorldParams::validate() const {
  Problems pr;
  pr.finite("distance_m", distance_m);
  pr.positive("thickness_m", thickness_m);
  pr.positive("width_m", width_m);
  pr.positive("height_m", height_m);
  check_floor(pr, floor);
  return pr.list;
}

std::vector<std::string> BoxWorldParams::validate() const {
  Problems pr;
  pr.finite("x_m", x_m);
  pr.finite("offset_m", offset_m);
  pr.finite("z_m", z_m);
  pr.positive("size_m.x", size_m.x());
  pr.positive("size_m.y", size_m.y());
  pr.positive("size_m.z", size_m.z());
  check_floor(pr, floor);
  return pr.list;
}

std::vector<std::string> GapsWorldParams::validate() const {
  Problems pr;
  pr.finite("wall_x_m[0]", wall_x_m[0]);
  pr.finite("wall_x_m[1]", wall_x_m[1]);
  pr.positive("thickness_m", thickness_m);
  pr.positive("width_m", width_m);
  pr.positive("height_m", height_m);
  pr.finite("path_z_m", path_z_m);
  pr.positive("slot_length_m", slot_length_m);
  pr.positive("slot_height_m", slot_height_m);
  pr.finite("slot_angle_rad[0]", slot_angle_rad[0]);
  pr.finite("slot_angle_rad[1]", slot_angle_rad[1]);
  check_floor(pr, floor);
  if (!pr.list.empty()) return pr.list;
  if (std::abs(wall_x_m[1] - wall_x_m[0]) < thickness_m)
    pr.add("wall_x_m[1]", wall_x_m[1], "overlaps the first wall (distance < thickness_m)");
  // Every piece must stay inside the wall's width x height rectangle.
  const auto fits = [&](const BoxPiece& b) {
    const Vec3 h = 0.5 * b.size;
    const double e = 1e-9;
    for (int i = 0; i < 8; ++i) {
      const Vec3 corner =
          b.center_W + b.q_W_box * Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
      if (std::abs(corner.y()) > 0.5 * width_m + e || corner.z() < -e || corner.z() > height_m + e) return false;
    }
    return true;
  };
  for (int w = 0; w < 2; ++w) {
    const auto pieces = slotted_wall(*this, wall_x_m[w], slot_angle_rad[w]);
    // The slot itself, as a box, must fit too (its filler pieces vanish at 0 and 90 deg).
    const BoxPiece slot{Vec3(wall_x_m[w], 0.0, path_z_m), Vec3(thickness_m, slot_length_m, slot_height_m),
                        Quat(Eigen::AngleAxisd(slot_angle_rad[w], Vec3::UnitX()))};
    if (fits(slot) && std::all_of(pieces.begin(), pieces.end(), fits)) continue;
    std::ostringstream ss;
    ss << "slot " << w << " (slot_length_m = " << slot_length_m << ", slot_height_m = " << slot_height_m
       << ", slot_angle_rad[" << w << "] = " << slot_angle_rad[w] << ", path_z_m = " << path_z_m
       << ") does not fit inside the " << width_m << " x " << height_m << " m wall";
    pr.note(ss.str());
  }
  return pr.list;
}

std::vector<std::string> RoomWorldParams::validate() const {
  Problems pr;
  pr.positive("inner_length_x_m", inner_length_x_m);
  pr.positive("inner_width_y_m", inner_width_y_m);
  pr.positive("inner_height_z_m", inner_height_z_m);
  pr.positive("wall_thickness_m", wall_thickness_m);
  pr.finite("inner_min_x_m", inner_min_x_m);
  return pr.list;
}

std::vector<std::string> DefaultWorldParams::validate() const {
  std::vector<std::string> out;
  for (auto& e : room.validate()) out.push_back("room." + e);
  if (!out.empty()) return out;
  const Vec3 lo(room.inner_min_x_m, -0.5 * room.inner_width_y_m, 0.0);
  const Vec3 hi(room.inner_min_x_m + room.inner_length_x_m, 0.5 * room.inner_width_y_m, room.inner_height_z_m);
  for (std::size_t i = 0; i < pillars.size(); ++i) {
    const auto& b = pillars[i];
    const std::string name = "pillars[" + std::to_string(i) + "]";
    if (!all_finite(b.center_W) || !(b.size.minCoeff() > 0.0) || !all_finite(b.size) || !all_finite(b.q_W_box)) {
      out.push_back(name + " must have a finite centre and orientation and a positive finite size");
      continue;
    }
    if ((b.center_W.array() < lo.array()).any() || (b.center_W.array() > hi.array()).any()) {
      std::ostringstream ss;
      ss << name << ".center_W = (" << b.center_W.transpose() << ") is outside the room";
      out.push_back(ss.str());
    }
  }
  return out;
}

std::vector<BoxPiece> wall_world_boxes(const WallWorldParams& p) {
  throw_if(p.validate(), "wall world");
  std::vector<BoxPiece> out;
  out.push_back(aabb(Vec3(p.distance_m - 0.5 * p.thickness_m, -0.5 * p.width_m, 0.0),
                     Vec3(p.distance_m + 0.5 * p.thickness_m, 0.5 * p.width_m, p.height_m)));
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> box_world_boxes(const BoxWorldParams& p) {
  throw_if(p.validate(), "box world");
  std::vector<BoxPiece> out;
  out.push_back({Vec3(p.x_m, p.offset_m, p.z_m), p.size_m, Quat::Identity()});
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> gaps_world_boxes(const GapsWorldParams& p) {
  throw_if(p.validate(), "gaps world");
  std::vector<BoxPiece> out;
  for (int w = 0; w < 2; ++w) {
    const auto wall = slotted_wall(p, p.wall_x_m[w], p.slot_angle_rad[w]);
    out.insert(out.end(), wall.begin(), wall.end());
  }
  add_floor(out, p.floor);
  return out;
}

std::vector<BoxPiece> room_world_boxes(const RoomWorldParams& p) {
  throw_if(p.validate(), "room world");
  const double t = p.wall_thickness_m;
  const double x0 = p.inner_min_x_m, x1 = x0 + p.inner_length_x_m;
  const double y1 = 0.5 * p.inner_width_y_m, y0 = -y1;
  const double z1 = p.inner_height_z_m;
  // Floor and ceiling span the outer footprint; the x walls span the outer width; the y walls
  // fit between them: six disjoint slabs that close the shell.
  return {
      aabb(Vec3(x0 - t, y0 - t, -t), Vec3(x1 + t, y1 + t, 0.0)),   // floor
      aabb(Vec3(x0 - t, y0 - t, z1), Vec3(x1 + t, y1 + t, z1 + t)),  // ceiling
      aabb(Vec3(x0 - t, y0 - t, 0.0), Vec3(x0, y1 + t, z1)),        // -x wall
      aabb(Vec3(x1, y0 - t, 0.0), Vec3(x1 + t, y1 + t, z1)),        // +x wall
      aabb(Vec3(x0, y0 - t, 0.0), Vec3(x1, y0, z1)),                // -y wall
      aabb(Vec3(x0, y1, 0.0), Vec3(x1, y1 + t, z1)),                // +y wall
  };
}

std::vector<BoxPiece> default_world_boxes(const DefaultWorldParams& p) {
  throw_if(p.validate(), "default world");
  std::vector<BoxPiece> out = room_world_boxes(p.room);
  out.insert(out.end(), p.pillars.begin(), p.pillars.end());
  return out;
}

TriangleMesh wall_world(const WallWorldParams& p) { return to_mesh(wall_world_boxes(p)); }
TriangleMesh box_world(const BoxWorldParams& p) { return to_mesh(box_world_boxes(p)); }
TriangleMesh gaps_world(const GapsWorldParams& p) { return to_mesh(gaps_world_boxes(p)); }
TriangleMesh room_world(const RoomWorldParams& p) { return to_mesh(room_world_boxes(p)); }
TriangleMesh default_world(const DefaultWorldParams& p) { return to_mesh(default_world_boxes(p)); }

const std::vector<std::string>& suite_world_kinds() {
  static const std::vector<std::string> kinds = {"floor",  "doorway",     "corridor",   "poles",
                                                 "u_trap", "closed_room", "wall_around"};
  return kinds;
}

const std::vector<std::string>& all_world_kinds() {
  static const std::vector<std::string> kinds = [] {
    std::vector<std::string> k = world_kinds();
    k.insert(k.end(), suite_world_kinds().begin(), suite_world_kinds().end());
    return k;
  }();
  return kinds;
}

const std::vector<std::string>& world_kinds() {
  static const std::vector<std::string> kinds = {"wall", "box", "gaps", "room", "default"};
  return kinds;
}

std::vector<BoxPiece> world_boxes(std::string_view kind) {
  if (kind == "wall") return wall_world_boxes();
  if (kind == "box") return box_world_boxes();
  if (kind == "gaps") return gaps_world_boxes();
  if (kind == "room") return room_world_boxes();
  if (kind == "default") return default_world_boxes();
  if (kind == "floor") return floor_world_boxes();
  if (kind == "doorway") return doorway_world_boxes();
  if (kind == "corridor") return corridor_world_boxes();
  if (kind == "poles") return poles_world_boxes();
  if (kind == "u_trap") return u_trap_world_boxes();
  if (kind == "closed_room") return closed_room_world_boxes();
  if (kind == "wall_around") return wall_around_world_boxes();
  std::string valid;
  for (const auto& k : all_world_kinds()) valid += (valid.empty() ? "" : ", ") + k;
  throw std::invalid_argument("unknown world kind '" + std::string(kind) + "' (valid: " + valid + ")");
}

}  // namespace omnidwa::io
