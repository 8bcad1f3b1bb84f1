#pragma once
// Procedural test worlds made of boxes (see docs/maps.md for pictures in words).
//
// Convention: the global path runs along +x at height z = 1.5 m through y = 0; the floor is
// the plane z = 0. Worlds carry no floor unless FloorParams::enabled (the room kinds always
// have one). All lengths in metres, angles in radians. Every generator validates its params
// and throws std::invalid_argument listing each problem (field and value).
#include <array>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "omnidwa/geometry.hpp"
#include "omnidwa/mesh.hpp"

namespace omnidwa::io {

//! One solid box of a world, as omnidwa::make_box takes it: centre, full extents (box
//! frame), orientation of the box frame in W.
struct BoxPiece {
  Vec3 center_W = Vec3::Zero();
  Vec3 size = Vec3::Zero();
  Quat q_W_box = Quat::Identity();

  //! True when p_W is inside the closed box grown by tol [m] on every side.
  bool contains(const Vec3& p_W, double tol = 0.0) const;
};

//! Union of make_box() meshes of the pieces, in order (12 triangles per piece).
TriangleMesh to_mesh(const std::vector<BoxPiece>& pieces);

//! True when p_W is inside any piece (closed boxes grown by tol).
bool inside_any(const std::vector<BoxPiece>& pieces, const Vec3& p_W, double tol = 0.0);

//! Optional floor slab: top face at z = 0, x in [x_min_m, x_max_m], |y| <= half_width_m.
struct FloorParams {
  bool enabled = false;
  double x_min_m = -1.0;
  double x_max_m = 10.0;
  double half_width_m = 3.0;
  double thickness_m = 0.1;
};

//! `wall`: one wall across the path, centred on x = distance_m, |y| <= width/2, z in [0, height].
struct WallWorldParams {
  double distance_m = 4.0;
  double thickness_m = 0.2;  //!< along x
  double width_m = 6.0;      //!< along y, centred on y = 0
  double height_m = 3.0;     //!< along z, from the floor
  FloorParams floor;
  std::vector<std::string> validate() const;
};

//! `box`: one axis-aligned box obstacle centred at (x_m, offset_m, z_m); the default spans
//! z in [0, 3] on the path; offset_m = 0.8 puts it beside the path.
struct BoxWorldParams {
  double x_m = 4.0;
  double offset_m = 0.0;  //!< y of the centre
  double z_m = 1.5;
  Vec3 size_m = Vec3(0.6, 0.6, 3.0);
  FloorParams floor;
  std::vector<std::string> validate() const;
};

//! `gaps`: walls across the path at wall_x_m (each thickness x width x height, from z = 0),
//! each with one rectangular slot slot_length_m x slot_height_m centred on (y = 0, z = path_z_m),
//! its long side rotated by slot_angle_rad about +x from horizontal (+y towards +z).
//! The opening is exactly that rectangle; the rest of each wall's width x height rectangle is
//! solid, and nothing lies outside it (axis-aligned boxes around the slot's bounding box, plus
//! one slot-aligned box on each slot edge filling the corners of that bounding box).
struct GapsWorldParams {
  std::array<double, 2> wall_x_m = {3.0, 7.0};
  double thickness_m = 0.2;
  double width_m = 6.0;
  double height_m = 3.0;
  double path_z_m = 1.5;
  double slot_length_m = 1.3;   //!< the "1.3 m wide slot gap"
  double slot_height_m = 0.75;  //!< short side
  std::array<double, 2> slot_angle_rad = {kPi / 4, kPi / 2};
  FloorParams floor;
  std::vector<std::string> validate() const;
};

//! `room`: closed shell of six slabs. Inner space x in [inner_min_x_m, inner_min_x_m + length],
//! |y| <= width/2, z in [0, height] (floor top at z = 0, ceiling bottom at z = height).
struct RoomWorldParams {
  double inner_length_x_m = 12.0;
  double inner_width_y_m = 8.0;
  double inner_height_z_m = 4.0;
  double wall_thickness_m = 0.2;
  double inner_min_x_m = -1.0;
  std::vector<std::string> validate() const;
};

//! `default`: the shipped scenario's world: a 14 x 10 x 4 m room (x in [-1, 13]) with three
//! floor-to-ceiling 0.8 x 0.8 m pillars at (4, 0), (7, -1) and (10, 0.8): the straight
//! path from (1, 0, 1.5) to (12, 0, 1.5) hits the first, the other two flank a detour.
//! Free gaps between pillars and between pillars and walls are >= 1.6 m.
struct DefaultWorldParams {
  RoomWorldParams room{14.0, 10.0, 4.0, 0.2, -1.0};
  std::vector<BoxPiece> pillars = {
      {Vec3(4.0, 0.0, 2.0), Vec3(0.8, 0.8, 4.0)},
      {Vec3(7.0, -1.0, 2.0), Vec3(0.8, 0.8, 4.0)},
      {Vec3(10.0, 0.8, 2.0), Vec3(0.8, 0.8, 4.0)},
  };
  std::vector<std::string> validate() const;
};

std::vector<BoxPiece> wall_world_boxes(const WallWorldParams& p = {});
std::vector<BoxPiece> box_world_boxes(const BoxWorldParams& p = {});
std::vector<BoxPiece> gaps_world_boxes(const GapsWorldParams& p = {});
std::vector<BoxPiece> room_world_boxes(const RoomWorldParams& p = {});
std::vector<BoxPiece> default_world_boxes(const DefaultWorldParams& p = {});

TriangleMesh wall_world(const WallWorldParams& p = {});
TriangleMesh box_world(const BoxWorldParams& p = {});
TriangleMesh gaps_world(const GapsWorldParams& p = {});
TriangleMesh room_world(const RoomWorldParams& p = {});
TriangleMesh default_world(const DefaultWorldParams& p = {});

//! The kind names, in a fixed order: wall, box, gaps, room, default.
const std::vector<std::string>& world_kinds();

//! The boxes of `kind` with default params; std::invalid_argument naming the kind and the
//! valid ones when unknown.
std::vector<BoxPiece> world_boxes(std::string_view kind);

}  // namespace omnidwa::io
