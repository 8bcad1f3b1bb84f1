#pragma once
// Procedural test worlds made of boxes (see docs/maps.md for pictures in words).
//
// Convention: the global path runs along +x at height z = 1.5 m through y = 0; the floor is
// the plane z = 0. Worlds carry no floor unless FloorParams::enabled (the room kinds always
// have one). All lengths in metres, angles in radians. Every generator validates its params
// and throws std::invalid_argument listing each problem (field and value).
#include <array>
#include <cstdint>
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

// ---- Kinds of the safety and escape suites (scenarios/safety, scenarios/escape; see
// docs/safety-suites.md). Unlike the kinds above, these carry a floor by default
// (FloorParams enabled), because tilting towards the floor is part of what they test.

//! A floor that is on by default: x in [-1, 12], |y| <= 4, 0.1 thick.
inline FloorParams suite_floor() { return FloorParams{true, -1.0, 12.0, 4.0, 0.1}; }

//! `floor`: only the floor slab (open space with a ground).
struct FloorWorldParams {
  FloorParams floor = suite_floor();
  std::vector<std::string> validate() const;
};

//! `doorway`: one wall across the path, x in [wall_x_m - t/2, wall_x_m + t/2], |y| <= width/2,
//! z in [0, height], with a door door_width_m wide centred on y = door_offset_m, from the floor
//! up to door_height_m (a lintel above it when door_height_m < height_m).
struct DoorwayWorldParams {
  double wall_x_m = 5.0;
  double thickness_m = 0.25;
  double width_m = 7.0;
  double height_m = 3.2;
  double door_width_m = 1.8;
  double door_height_m = 2.5;
  double door_offset_m = 0.0;  //!< y of the door's centre
  FloorParams floor = suite_floor();
  std::vector<std::string> validate() const;
};

//! `corridor`: floor, ceiling and two side walls around the inner space |y| <= width/2,
//! z in [0, height], from x = start_x_m to x = end_x_m. With turn_length_m > 0 the corridor
//! turns left (+y) at its end: the first leg's inner space reaches x = end_x_m + width/2, and a
//! second leg of the same cross-section runs along +y, x in [end_x_m - width/2, end_x_m +
//! width/2], from y = 0 to y = turn_length_m. Both ends are open.
struct CorridorWorldParams {
  double start_x_m = -1.0;
  double end_x_m = 11.0;
  double width_m = 2.8;
  double height_m = 2.6;
  double wall_thickness_m = 0.2;
  double turn_length_m = 0.0;  //!< 0 = straight
  std::vector<std::string> validate() const;
};

//! `poles`: a forest of rows x cols square vertical poles (pole_size_m side, floor to
//! height_m). Row i stands at x = first_x_m + i spacing_x_m; column j at y = y_offset_m +
//! (j - (cols - 1)/2) spacing_y_m; each pole is moved by up to +-jitter_m in x and y by a
//! fixed, platform-independent generator seeded with `seed` (splitmix64), so the STL is
//! reproducible.
struct PolesWorldParams {
  int rows = 4;
  int cols = 4;  //!< even: the default path (y = 0) runs between two columns
  double first_x_m = 3.0;
  double spacing_x_m = 1.7;
  double spacing_y_m = 2.1;
  double y_offset_m = 0.0;
  double pole_size_m = 0.2;
  double height_m = 3.5;
  double jitter_m = 0.15;
  std::uint64_t seed = 7;
  FloorParams floor = suite_floor();
  std::vector<std::string> validate() const;
};

//! `u_trap`: a U open towards the start (-x): a back wall across the path at x in
//! [back_x_m, back_x_m + t], |y| <= inner_width/2 + t, and two arms along x from
//! back_x_m - depth_m to back_x_m at |y| in [inner_width/2, inner_width/2 + t], floor to height.
struct UTrapWorldParams {
  double back_x_m = 5.5;
  double inner_width_m = 2.6;
  double depth_m = 2.2;
  double thickness_m = 0.2;
  double height_m = 3.0;
  FloorParams floor = suite_floor();
  std::vector<std::string> validate() const;
};

//! `closed_room`: a small closed shell (the `room` generator) standing on the floor: the goal
//! inside it is unreachable from outside. Default inner space x in [7, 9.6], |y| <= 1.3,
//! z in [0, 2.8].
struct ClosedRoomWorldParams {
  RoomWorldParams room{2.6, 2.6, 2.8, 0.2, 7.0};
  FloorParams floor = suite_floor();
  std::vector<std::string> validate() const;
};

//! `wall_around`: under a ceiling at ceiling_z_m (floor and ceiling slabs x in [-1, 12],
//! |y| <= 4), a floor-to-ceiling wall across the path, x in [wall_x_m - t/2, wall_x_m + t/2],
//! y in [wall_y_min_m, wall_y_max_m]: the only way past is around its end(s).
struct WallAroundWorldParams {
  double wall_x_m = 5.0;
  double thickness_m = 0.3;
  double wall_y_min_m = -4.0;  //!< meets the floor's -y edge: closed on that side
  double wall_y_max_m = 1.9;
  double ceiling_z_m = 2.8;
  double ceiling_thickness_m = 0.1;
  FloorParams floor = suite_floor();
  std::vector<std::string> validate() const;
};

std::vector<BoxPiece> floor_world_boxes(const FloorWorldParams& p = {});
std::vector<BoxPiece> doorway_world_boxes(const DoorwayWorldParams& p = {});
std::vector<BoxPiece> corridor_world_boxes(const CorridorWorldParams& p = {});
std::vector<BoxPiece> poles_world_boxes(const PolesWorldParams& p = {});
std::vector<BoxPiece> u_trap_world_boxes(const UTrapWorldParams& p = {});
std::vector<BoxPiece> closed_room_world_boxes(const ClosedRoomWorldParams& p = {});
std::vector<BoxPiece> wall_around_world_boxes(const WallAroundWorldParams& p = {});

//! The suite kinds, in a fixed order: floor, doorway, corridor, poles, u_trap, closed_room,
//! wall_around (world_boxes() and make-world accept them beside world_kinds()).
const std::vector<std::string>& suite_world_kinds();

//! world_kinds() followed by suite_world_kinds().
const std::vector<std::string>& all_world_kinds();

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

//! The boxes of `kind` (any of all_world_kinds()) with default params; std::invalid_argument
//! naming the kind and the valid ones when unknown.
std::vector<BoxPiece> world_boxes(std::string_view kind);

}  // namespace omnidwa::io
