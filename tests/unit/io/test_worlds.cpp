// Procedural box worlds: sizes, triangle counts, and that they block / leave free what the
// docs say.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "omnidwa/io/worlds.hpp"

using omnidwa::Vec3;
using namespace omnidwa::io;
using ::testing::HasSubstr;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

void expect_bounds(const omnidwa::TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const auto b = m.bounds();
  EXPECT_LT((b[0] - lo).cwiseAbs().maxCoeff(), 1e-9) << b[0].transpose() << " vs " << lo.transpose();
  EXPECT_LT((b[1] - hi).cwiseAbs().maxCoeff(), 1e-9) << b[1].transpose() << " vs " << hi.transpose();
}

// True when some point of the segment a-b (sampled every 1 cm) is inside a box.
bool segment_blocked(const std::vector<BoxPiece>& boxes, const Vec3& a, const Vec3& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.01));
  for (int i = 0; i <= n; ++i)
    if (inside_any(boxes, a + (b - a) * (double(i) / n))) return true;
  return false;
}

void expect_no_degenerate(const omnidwa::TriangleMesh& m) {
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto t = m.triangle(i);
    EXPECT_FALSE(omnidwa::is_degenerate(t[0], t[1], t[2])) << "triangle " << i;
  }
}

// Gap between two axis-aligned boxes (0 when they touch or overlap).
double aabb_gap(const BoxPiece& a, const BoxPiece& b) {
  const Vec3 d = ((a.center_W - b.center_W).cwiseAbs() - 0.5 * (a.size + b.size)).cwiseMax(0.0);
  return d.norm();
}

}  // namespace

TEST(Worlds, BoxPieceContains) {
  const BoxPiece b{Vec3(1, 2, 3), Vec3(2, 4, 6), omnidwa::Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()))};
  // Rotated 90 deg about z: world extents are 4 along x, 2 along y.
  EXPECT_TRUE(b.contains(Vec3(2.9, 2, 3)));
  EXPECT_FALSE(b.contains(Vec3(1, 3.1, 3)));
  EXPECT_TRUE(b.contains(Vec3(1, 3.1, 3), 0.2));
  EXPECT_TRUE(b.contains(Vec3(3, 3, 6), 1e-12));  // corner (rotation rounding: tiny tol)
  const BoxPiece unit{Vec3(0, 0, 0), Vec3(2, 2, 2)};
  EXPECT_TRUE(unit.contains(Vec3(1, -1, 1)));  // closed box
}

TEST(Worlds, WallBlocksThePath) {
  const auto boxes = wall_world_boxes();
  const auto m = wall_world();
  EXPECT_EQ(boxes.size(), 1u);
  EXPECT_EQ(m.size(), 12u);
  // Centred on x = 4, 0.2 thick, 6 wide, 3 tall from the floor.
  expect_bounds(m, Vec3(3.9, -3, 0), Vec3(4.1, 3, 3));
  expect_no_degenerate(m);
  EXPECT_TRUE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(8, 0, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(3.85, 0, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 3.1, 1.5), Vec3(8, 3.1, 1.5)));  // beside the wall
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 3.1), Vec3(8, 0, 3.1)));      // over it

  WallWorldParams p;
  p.distance_m = 6.0;
  p.floor.enabled = true;
  const auto mf = wall_world(p);
  EXPECT_EQ(mf.size(), 24u);
  // Floor slab x in [-1, 10], |y| <= 3, z in [-0.1, 0].
  expect_bounds(mf, Vec3(-1, -3, -0.1), Vec3(10, 3, 3));
  EXPECT_TRUE(inside_any(wall_world_boxes(p), Vec3(6, 0, 1.5)));
  p.thickness_m = 0.0;
  try {
    wall_world(p);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("thickness_m = 0"));
  }
}

TEST(Worlds, BoxOnAndBesideThePath) {
  const auto m = box_world();
  EXPECT_EQ(m.size(), 12u);
  expect_bounds(m, Vec3(3.7, -0.3, 0), Vec3(4.3, 0.3, 3));
  EXPECT_TRUE(segment_blocked(box_world_boxes(), Vec3(0, 0, 1.5), Vec3(8, 0, 1.5)));
  BoxWorldParams p;
  p.offset_m = 0.8;
  const auto beside = box_world_boxes(p);
  // Box spans y in [0.5, 1.1]: the path passes 0.5 m from it.
  EXPECT_FALSE(segment_blocked(beside, Vec3(0, 0, 1.5), Vec3(8, 0, 1.5)));
  EXPECT_TRUE(segment_blocked(beside, Vec3(0, 0.51, 1.5), Vec3(8, 0.51, 1.5)));
  EXPECT_FALSE(segment_blocked(beside, Vec3(0, 0.49, 1.5), Vec3(8, 0.49, 1.5)));
  p.size_m = Vec3(1, 1, 1);
  p.z_m = 0.5;
  expect_bounds(box_world(p), Vec3(3.5, 0.3, 0), Vec3(4.5, 1.3, 1));
}

TEST(Worlds, GapsHaveExactlyTheRotatedSlots) {
  const GapsWorldParams p;
  const auto boxes = gaps_world_boxes(p);
  const auto m = gaps_world(p);
  // Wall 1 (45 deg): 4 axis-aligned pieces + 4 slot-edge fillers; wall 2 (90 deg): the slot is
  // axis-aligned, its fillers have zero depth and are skipped: 4 pieces. 12 boxes, 144 triangles.
  EXPECT_EQ(boxes.size(), 12u);
  EXPECT_EQ(m.size(), 144u);
  expect_no_degenerate(m);
  // Nothing outside the two 0.2 x 6 x 3 wall slabs.
  expect_bounds(m, Vec3(2.9, -3, 0), Vec3(7.1, 3, 3));

  const double s45 = std::sqrt(0.5);
  const Vec3 c1(3, 0, 1.5), c2(7, 0, 1.5);
  // Slot frames: u along the long side, v = short-axis direction (u rotated +90 deg about x).
  const Vec3 u1(0, s45, s45), v1(0, -s45, s45);
  const Vec3 u2(0, 0, 1), v2(0, -1, 0);
  EXPECT_FALSE(inside_any(boxes, c1));
  EXPECT_FALSE(inside_any(boxes, c2));
  // 0.8 m along the short axis is past the 0.375 m half-height: wall material.
  EXPECT_TRUE(inside_any(boxes, c1 + 0.8 * v1));
  EXPECT_TRUE(inside_any(boxes, c1 - 0.8 * v1));
  EXPECT_TRUE(inside_any(boxes, c2 + 0.8 * v2));
  EXPECT_TRUE(inside_any(boxes, c2 - 0.8 * v2));
  // Exact slot extents: half length 0.65, half height 0.375.
  for (const auto& [c, u, v] : {std::tuple{c1, u1, v1}, std::tuple{c2, u2, v2}}) {
    for (const double sgn : {1.0, -1.0}) {
      EXPECT_FALSE(inside_any(boxes, c + sgn * 0.649 * u));
      EXPECT_TRUE(inside_any(boxes, c + sgn * 0.651 * u));
      EXPECT_FALSE(inside_any(boxes, c + sgn * 0.374 * v));
      EXPECT_TRUE(inside_any(boxes, c + sgn * 0.376 * v));
      EXPECT_FALSE(inside_any(boxes, c + sgn * (0.64 * u + 0.37 * v)));  // near a slot corner
    }
  }
  // The path through both slot centres is free. 0.7 m above it both walls block: at 45 deg
  // (u, v) = (0.7 s45, 0.7 s45) = (0.49, 0.49), |v| > 0.375; at 90 deg u = 0.7 > 0.65.
  // (0.5 m above is still inside the 45 deg slot: (0.35, 0.35).)
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(0, 0, 2.2), Vec3(5, 0, 2.2)));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(5, 0, 2.2), Vec3(10, 0, 2.2)));
  EXPECT_FALSE(inside_any(boxes, Vec3(3, 0, 2.0)));

  // Whole wall planes on a 2.5 cm grid, at three depths through the thickness: every point is
  // solid unless it lies in the slot (margins 1e-6 keep boundary points out of the test).
  int in_slot = 0, solid = 0;
  for (const auto& [c, u, v] : {std::tuple{c1, u1, v1}, std::tuple{c2, u2, v2}})
    for (const double dx : {-0.099, 0.0, 0.099})
      for (double y = -2.99; y <= 2.99; y += 0.025)
        for (double z = 0.01; z <= 2.99; z += 0.025) {
          const Vec3 q(c.x() + dx, y, z);
          const double a = (q - c).dot(u), b = (q - c).dot(v);
          if (std::abs(a) < 0.65 - 1e-6 && std::abs(b) < 0.375 - 1e-6) {
            ++in_slot;
            EXPECT_FALSE(inside_any(boxes, q)) << q.transpose();
          } else if (std::abs(a) > 0.65 + 1e-6 || std::abs(b) > 0.375 + 1e-6) {
            ++solid;
            ASSERT_TRUE(inside_any(boxes, q)) << q.transpose();
          }
        }
  // Slot area 1.3 * 0.75 = 0.975 m^2 of the 18 m^2 wall, i.e. ~1560 of the ~28800 samples per
  // depth and wall.
  EXPECT_GT(in_slot, 6 * 1400);
  EXPECT_GT(solid, 6 * 25000);
  // Just in front of / behind the walls is free.
  EXPECT_FALSE(inside_any(boxes, Vec3(3.101, 0.8, 2.5)));
  EXPECT_FALSE(inside_any(boxes, Vec3(6.899, 0.8, 2.5)));

  // Slot height is a parameter; too large a slot is rejected.
  GapsWorldParams q;
  q.slot_height_m = 0.5;
  const auto qb = gaps_world_boxes(q);
  EXPECT_TRUE(inside_any(qb, c1 + 0.26 * v1));
  EXPECT_FALSE(inside_any(qb, c1 + 0.24 * v1));
  q.slot_height_m = 2.5;
  EXPECT_THROW(gaps_world(q), std::invalid_argument);
  q.slot_height_m = 0.75;
  q.slot_length_m = 3.1;  // vertical 3.1 m slot does not fit a 3 m wall (second wall, 90 deg)
  try {
    gaps_world(q);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("slot 1"));
    EXPECT_THAT(e.what(), HasSubstr("does not fit"));
  }
  GapsWorldParams flat;
  flat.slot_angle_rad = {0.0, 0.3};
  const auto fb = gaps_world_boxes(flat);
  EXPECT_FALSE(inside_any(fb, Vec3(3, 0.64, 1.5)));
  EXPECT_TRUE(inside_any(fb, Vec3(3, 0.66, 1.5)));
  EXPECT_TRUE(inside_any(fb, Vec3(3, 0.0, 1.9)));
  GapsWorldParams with_floor;
  with_floor.floor.enabled = true;
  EXPECT_EQ(gaps_world(with_floor).size(), 156u);
}

TEST(Worlds, RoomIsAClosedEmptyShell) {
  const auto boxes = room_world_boxes();
  const auto m = room_world();
  EXPECT_EQ(boxes.size(), 6u);
  EXPECT_EQ(m.size(), 72u);
  expect_no_degenerate(m);
  // Inner x in [-1, 11], |y| <= 4, z in [0, 4]; walls 0.2 thick outside that.
  expect_bounds(m, Vec3(-1.2, -4.2, -0.2), Vec3(11.2, 4.2, 4.2));
  for (double x = -0.99; x < 11; x += 0.25)
    for (double y = -3.99; y < 4; y += 0.25)
      for (double z = 0.01; z < 4; z += 0.25) ASSERT_FALSE(inside_any(boxes, Vec3(x, y, z)));
  // Solid just outside the inner space in every direction, including edges and corners.
  for (const Vec3& q : {Vec3(5, 0, -0.1), Vec3(5, 0, 4.1), Vec3(-1.1, 0, 2), Vec3(11.1, 0, 2), Vec3(5, -4.1, 2),
                        Vec3(5, 4.1, 2), Vec3(-1.1, -4.1, 2), Vec3(11.1, 4.1, 2), Vec3(-1.1, 4.1, -0.1),
                        Vec3(11.1, -4.1, 4.1)})
    EXPECT_TRUE(inside_any(boxes, q)) << q.transpose();
}

TEST(Worlds, DefaultWorldForcesADetourWithWideGaps) {
  const DefaultWorldParams p;
  const auto boxes = default_world_boxes(p);
  const auto m = default_world(p);
  EXPECT_EQ(boxes.size(), 9u);  // 6 room slabs + 3 pillars
  EXPECT_EQ(m.size(), 108u);
  expect_bounds(m, Vec3(-1.2, -5.2, -0.2), Vec3(13.2, 5.2, 4.2));
  const Vec3 start(1, 0, 1.5), goal(12, 0, 1.5);
  EXPECT_FALSE(inside_any(boxes, start, 0.5));
  EXPECT_FALSE(inside_any(boxes, goal, 0.5));
  EXPECT_TRUE(segment_blocked(boxes, start, goal));  // the straight line hits pillar 0
  // Gaps >= 1.6 m between pillars, and between pillars and the inner walls.
  const double inner_lo_x = -1.0, inner_hi_x = 13.0, inner_y = 5.0;
  for (std::size_t i = 0; i < p.pillars.size(); ++i) {
    const auto& a = p.pillars[i];
    for (std::size_t j = i + 1; j < p.pillars.size(); ++j) EXPECT_GE(aabb_gap(a, p.pillars[j]), 1.6);
    const Vec3 lo = a.center_W - 0.5 * a.size, hi = a.center_W + 0.5 * a.size;
    EXPECT_GE(lo.x() - inner_lo_x, 1.6);
    EXPECT_GE(inner_hi_x - hi.x(), 1.6);
    EXPECT_GE(lo.y() + inner_y, 1.6);
    EXPECT_GE(inner_y - hi.y(), 1.6);
    EXPECT_NEAR(lo.z(), 0.0, 1e-12);  // floor to ceiling
    EXPECT_NEAR(hi.z(), 4.0, 1e-12);
  }
  // One detour that exists: around pillar 0 at y = +1.2, pillar 1 passed on its +y side,
  // pillar 2 on its -y side.
  EXPECT_FALSE(segment_blocked(boxes, start, Vec3(4, 1.2, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(4, 1.2, 1.5), Vec3(7, 0.3, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(7, 0.3, 1.5), Vec3(10, -0.4, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(10, -0.4, 1.5), goal));
}

TEST(Worlds, KindsByName) {
  ASSERT_EQ(world_kinds().size(), 5u);
  for (const auto& k : world_kinds()) EXPECT_FALSE(world_boxes(k).empty()) << k;
  EXPECT_EQ(to_mesh(world_boxes("gaps")).size(), 144u);
  try {
    world_boxes("nonsense");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("nonsense"));
    EXPECT_THAT(e.what(), HasSubstr("gaps"));
  }
}

// ---- Suite kinds (scenarios/safety, scenarios/escape; docs/safety-suites.md) ---------------

TEST(SuiteWorlds, FloorIsOneSlab) {
  const auto m = to_mesh(floor_world_boxes());
  EXPECT_EQ(m.size(), 12u);
  expect_bounds(m, Vec3(-1, -4, -0.1), Vec3(12, 4, 0));
  FloorWorldParams p;
  p.floor.enabled = false;
  EXPECT_THROW(floor_world_boxes(p), std::invalid_argument);
}

TEST(SuiteWorlds, DoorwayOpeningIsFree) {
  const DoorwayWorldParams p;
  const auto boxes = doorway_world_boxes(p);
  const auto m = to_mesh(boxes);
  EXPECT_EQ(boxes.size(), 4u);  // two wall parts, lintel, floor
  EXPECT_EQ(m.size(), 48u);
  expect_no_degenerate(m);
  expect_bounds(m, Vec3(-1, -4, -0.1), Vec3(12, 4, 3.2));
  // The door: |y| < 0.9, z in (0, 2.5) is free through the whole wall thickness.
  for (double y = -0.89; y <= 0.89; y += 0.05)
    for (double z = 0.01; z < 2.5; z += 0.05) ASSERT_FALSE(segment_blocked(boxes, Vec3(4.8, y, z), Vec3(5.2, y, z)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  // Solid just beside and above the door, and elsewhere in the wall.
  EXPECT_TRUE(inside_any(boxes, Vec3(5, 0.91, 1.5)));
  EXPECT_TRUE(inside_any(boxes, Vec3(5, -0.91, 1.5)));
  EXPECT_TRUE(inside_any(boxes, Vec3(5, 0, 2.51)));
  EXPECT_TRUE(inside_any(boxes, Vec3(5, 3.4, 3.1)));
  EXPECT_FALSE(inside_any(boxes, Vec3(5, 0, 3.21)));  // over the wall
  // A door to the side: the straight path is blocked, the door is free.
  DoorwayWorldParams side;
  side.door_offset_m = 2.0;
  const auto sb = doorway_world_boxes(side);
  EXPECT_TRUE(segment_blocked(sb, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  EXPECT_FALSE(segment_blocked(sb, Vec3(0, 2.0, 1.5), Vec3(10, 2.0, 1.5)));
  EXPECT_TRUE(inside_any(sb, Vec3(5, 2.91, 1.5)));
  EXPECT_TRUE(inside_any(sb, Vec3(5, 1.09, 1.5)));
  side.door_offset_m = 3.0;  // 3 + 0.9 > 3.5
  try {
    doorway_world_boxes(side);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("door_offset_m = 3"));
  }
}

TEST(SuiteWorlds, CorridorStraightAndTurning) {
  const auto boxes = corridor_world_boxes();
  const auto m = to_mesh(boxes);
  EXPECT_EQ(boxes.size(), 4u);
  EXPECT_EQ(m.size(), 48u);
  expect_bounds(m, Vec3(-1, -1.6, -0.2), Vec3(11, 1.6, 2.8));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(-0.9, 0, 1.5), Vec3(10.9, 0, 1.5)));
  for (const Vec3& q : {Vec3(5, 0, -0.01), Vec3(5, 0, 2.61), Vec3(5, 1.41, 1.5), Vec3(5, -1.41, 1.5)})
    EXPECT_TRUE(inside_any(boxes, q)) << q.transpose();
  // Inner cross-section free.
  for (double y = -1.39; y < 1.4; y += 0.1)
    for (double z = 0.01; z < 2.6; z += 0.1) ASSERT_FALSE(inside_any(boxes, Vec3(5, y, z)));

  CorridorWorldParams p;
  p.end_x_m = 8.0;
  p.turn_length_m = 6.0;
  const auto tb = corridor_world_boxes(p);
  const auto tm = to_mesh(tb);
  EXPECT_EQ(tb.size(), 8u);
  EXPECT_EQ(tm.size(), 96u);
  expect_no_degenerate(tm);
  expect_bounds(tm, Vec3(-1, -1.6, -0.2), Vec3(9.6, 6, 2.8));
  // Centre line: along x to the corner, then along +y: free; straight on is blocked.
  EXPECT_FALSE(segment_blocked(tb, Vec3(0, 0, 1.5), Vec3(8, 0, 1.5)));
  EXPECT_FALSE(segment_blocked(tb, Vec3(8, 0, 1.5), Vec3(8, 5.9, 1.5)));
  EXPECT_TRUE(segment_blocked(tb, Vec3(0, 0, 1.5), Vec3(11, 0, 1.5)));
  EXPECT_TRUE(segment_blocked(tb, Vec3(6, 0, 1.5), Vec3(6, 3, 1.5)));    // inner wall of leg 1
  EXPECT_TRUE(inside_any(tb, Vec3(8, 3, 2.65)));                         // ceiling of leg 2
  EXPECT_TRUE(inside_any(tb, Vec3(8, 3, -0.05)));                        // floor of leg 2
  for (double x = 6.61; x < 9.4; x += 0.1)                               // corner square free
    for (double y = -1.39; y < 1.4; y += 0.1) ASSERT_FALSE(inside_any(tb, Vec3(x, y, 1.3)));
  p.end_x_m = 0.0;
  EXPECT_THROW(corridor_world_boxes(p), std::invalid_argument);
}

TEST(SuiteWorlds, PolesAreSeededAndReproducible) {
  const PolesWorldParams p;
  const auto boxes = poles_world_boxes(p);
  ASSERT_EQ(boxes.size(), 17u);  // 4 x 4 poles + floor
  EXPECT_EQ(to_mesh(boxes).size(), 204u);
  const auto again = poles_world_boxes(p);
  for (std::size_t i = 0; i < boxes.size(); ++i) EXPECT_EQ(boxes[i].center_W, again[i].center_W);
  PolesWorldParams other = p;
  other.seed = 8;
  EXPECT_NE(poles_world_boxes(other)[0].center_W, boxes[0].center_W);
  for (int i = 0; i < 16; ++i) {
    const Vec3 nominal(3.0 + (i / 4) * 1.7, ((i % 4) - 1.5) * 2.1, 1.75);
    const Vec3 d = boxes[i].center_W - nominal;
    EXPECT_LE(std::abs(d.x()), 0.15);
    EXPECT_LE(std::abs(d.y()), 0.15);
    EXPECT_EQ(d.z(), 0.0);
    EXPECT_EQ(boxes[i].size, Vec3(0.2, 0.2, 3.5));
  }
  // The path runs between the two middle columns, >= 1.05 - 0.15 - 0.1 = 0.8 m from any face.
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  for (const auto& b : boxes)
    if (b.size.z() > 1.0) {
      EXPECT_GE(std::abs(b.center_W.y()) - 0.1, 0.8 - 1e-12);
    }
  // Five columns, no jitter, the middle one at y = 0.15: the path grazes its face (0.05 m).
  PolesWorldParams graze;
  graze.cols = 5;
  graze.jitter_m = 0.0;
  graze.y_offset_m = 0.15;
  const auto gb = poles_world_boxes(graze);
  EXPECT_FALSE(segment_blocked(gb, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  EXPECT_TRUE(segment_blocked(gb, Vec3(0, 0.06, 1.5), Vec3(10, 0.06, 1.5)));
  graze.jitter_m = 1.0;
  EXPECT_THROW(poles_world_boxes(graze), std::invalid_argument);
}

TEST(SuiteWorlds, UTrapIsOpenOnlyTowardsTheStart) {
  const auto boxes = u_trap_world_boxes();
  const auto m = to_mesh(boxes);
  EXPECT_EQ(boxes.size(), 4u);
  EXPECT_EQ(m.size(), 48u);
  expect_bounds(m, Vec3(-1, -4, -0.1), Vec3(12, 4, 3));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(5.49, 0, 1.5)));  // into the U
  // Inside the U, the only free way out at path height is back along -x.
  EXPECT_TRUE(segment_blocked(boxes, Vec3(4.5, 0, 1.5), Vec3(4.5, 3, 1.5)));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(4.5, 0, 1.5), Vec3(4.5, -3, 1.5)));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(4.5, 0, 1.5), Vec3(7, 0, 1.5)));
  EXPECT_FALSE(inside_any(boxes, Vec3(3.29, 1.4, 1.5)));  // arms start at x = 3.3
}

TEST(SuiteWorlds, ClosedRoomEnclosesItsGoal) {
  const auto boxes = closed_room_world_boxes();
  const auto m = to_mesh(boxes);
  EXPECT_EQ(boxes.size(), 7u);
  EXPECT_EQ(m.size(), 84u);
  expect_bounds(m, Vec3(-1, -4, -0.2), Vec3(12, 4, 3.0));
  const Vec3 goal(8.3, 0, 1.5);
  EXPECT_FALSE(inside_any(boxes, goal, 0.6));
  // Every straight way out of the room is blocked.
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1),
                        Vec3(1, 1, 1).normalized(), Vec3(-1, 1, -1).normalized()})
    EXPECT_TRUE(segment_blocked(boxes, goal, goal + 3.0 * d)) << d.transpose();
}

TEST(SuiteWorlds, WallAroundHasOneWayPast) {
  const WallAroundWorldParams p;
  const auto boxes = wall_around_world_boxes(p);
  const auto m = to_mesh(boxes);
  EXPECT_EQ(boxes.size(), 3u);
  EXPECT_EQ(m.size(), 36u);
  expect_bounds(m, Vec3(-1, -4, -0.1), Vec3(12, 4, 2.9));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(10, 0, 1.5)));
  EXPECT_TRUE(segment_blocked(boxes, Vec3(5, 0, 0.5), Vec3(5, 0, 3.5)));     // not over it (ceiling)
  EXPECT_TRUE(segment_blocked(boxes, Vec3(0, -1.5, 1.5), Vec3(10, -1.5, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 2.9, 1.5), Vec3(10, 2.9, 1.5)));  // around its +y end
  EXPECT_FALSE(segment_blocked(boxes, Vec3(0, 0, 1.5), Vec3(4, 2.9, 1.5)));
  EXPECT_FALSE(segment_blocked(boxes, Vec3(6, 2.9, 1.5), Vec3(10, 0, 1.5)));
}

TEST(SuiteWorlds, KindsByName) {
  ASSERT_EQ(suite_world_kinds().size(), 7u);
  ASSERT_EQ(all_world_kinds().size(), world_kinds().size() + 7u);
  for (const auto& k : suite_world_kinds()) {
    const auto b = world_boxes(k);
    EXPECT_FALSE(b.empty()) << k;
    EXPECT_LE(to_mesh(b).size(), 400u) << k;  // small STLs
  }
  try {
    world_boxes("corridors");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("wall_around"));
  }
}
}  // namespace OMNIDWA_UNITY_ID
