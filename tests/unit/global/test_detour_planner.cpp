#include <gtest/gtest.h>

#include "omnidwa/global/detour_planner.hpp"
#include "omnidwa/global/pose_validity.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

namespace omnidwa::global {
// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// A pocket: a channel along x in [-1, 1] whose walls (static map, y = +-w) leave the level
// vehicle at yaw 0 2 cm of bare clearance (less than r_inf), closed at x = 1 by an unknown wall
// (O_u). The vehicle flew in from x = -2.5 and stalled at x = 0.4 on a path along the x axis.
// Out of the pocket every pose is inside the inflation for more than the held and ramped
// margins allow, so no search from the stalled pose finds a way; back along the flown poses,
// the first pose clear of every margin is outside the channel, and from there the way round
// the channel is free.
struct Pocket {
  VehicleModel v = test::omnicopter();
  double w = 0.0;
  std::vector<Vec3> walls, front;
  GlobalPath path = test::straight_path(-3.0, 4.0);
  std::vector<Pose> trail;
  Pose stalled{Vec3(0.4, 0, 1.5), Quat::Identity()};
  Pocket() {
    double half_y = 0;  // the level vehicle's half-width along y at yaw 0 (bare spheres)
    for (const auto& s : v.spheres) half_y = std::max(half_y, std::abs(s.center_B.y()) + s.radius_m);
    w = half_y + 0.02;
    for (double x = -1.0; x <= 1.0 + 1e-9; x += 0.05)
      for (double z = -2.0; z <= 4.0 + 1e-9; z += 0.05) walls.push_back(Vec3(x, w, z)), walls.push_back(Vec3(x, -w, z));
    for (double y = -w; y <= w + 1e-9; y += 0.05)
      for (double z = -2.0; z <= 4.0 + 1e-9; z += 0.05) front.push_back(Vec3(1.0, y, z));
    for (double x = -2.5; x < 0.4 - 1e-9; x += 0.1) trail.push_back({Vec3(x, 0, 1.5), Quat::Identity()});
  }
};

// The stall's request in the pocket (no trail: the tests add it).
RecoveryRequest pocket_request(const Pocket& k, const DistanceQuery& stat, const DistanceQuery& unk, const RecoveryParams& P) {
  RecoveryRequest rq;
  rq.T_W_B = k.stalled;
  rq.path = &k.path;
  rq.stalled_at_m = 3.4;
  rq.static_map = &stat;
  rq.unknown = &unk;
  rq.params = &P;
  return rq;
}

TEST(DetourPlanner, RetreatsAlongTheFlownPosesOutOfAPocket) {
  const Pocket k;
  const KdTreeMap stat(k.walls), unk(k.front);
  RecoveryParams P;
  RecoveryRequest rq = pocket_request(k, stat, unk, P);

  DetourPlanner no_trail(k.v);
  const RecoveryResult direct = no_trail.plan_detour(rq);
  EXPECT_FALSE(direct.ok);
  EXPECT_NE(direct.reason.find("no_path"), std::string::npos) << direct.reason;

  rq.trail = &k.trail;
  P.retreat_max_m = 0.0;  // off: the trail is not used
  DetourPlanner off(k.v);
  EXPECT_FALSE(off.plan_detour(rq).ok);

  P.retreat_max_m = 1.0;  // the first clear trail pose is ~2 m back: out of reach
  DetourPlanner short_retreat(k.v);
  const RecoveryResult too_short = short_retreat.plan_detour(rq);
  EXPECT_FALSE(too_short.ok);
  EXPECT_NE(too_short.reason.find("no pose of the flown trail within 1.00 m"), std::string::npos) << too_short.reason;

  P.retreat_max_m = 3.0;
  DetourPlanner dp(k.v);
  const RecoveryResult r = dp.plan_detour(rq);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.reason.rfind("retreat ", 0), 0u) << r.reason;
  ASSERT_GE(r.detour.size(), 3u);
  EXPECT_TRUE(r.detour.front().p_W.isApprox(k.stalled.p_W));
  // Back out of the channel first (x < -1 with |y| < w), then round it to the rejoin point.
  std::size_t out_at = r.detour.size();
  for (std::size_t i = 0; i < r.detour.size() && out_at == r.detour.size(); ++i)
    if (r.detour[i].p_W.x() < -1.0) out_at = i;
  ASSERT_LT(out_at, r.detour.size());
  for (std::size_t i = 0; i < out_at; ++i) EXPECT_LT(std::abs(r.detour[i].p_W.y()), 1e-9) << "along the trail, " << i;
  EXPECT_GE(r.rejoin_arc_m, rq.stalled_at_m + P.rejoin_ahead_m - 1e-9);
  EXPECT_TRUE(r.detour.back().p_W.isApprox(k.path.at_arc_length(r.rejoin_arc_m).p_W, 1e-6));
  EXPECT_GT(r.detour.back().p_W.x(), 1.0);
  // Every motion is free with the bare spheres against both maps; the part after the trail is
  // also clear of r_inf (the searched path ramps from a clear start).
  VehicleModel bare = k.v;
  bare.inflation_m = 0.0;
  const PoseValidity leave(bare, &stat, &unk, 0.0), inflated(k.v, &stat, &unk, 0.0);
  for (std::size_t i = 1; i < r.detour.size(); ++i) {
    const Pose a{r.detour[i - 1].p_W, r.detour[i - 1].q_W_B}, b{r.detour[i].p_W, r.detour[i].q_W_B};
    ASSERT_TRUE(leave.motion_valid(a, b, 0.01)) << "segment " << i;
    if (i > out_at + 1) ASSERT_TRUE(inflated.valid(b)) << "waypoint " << i;
  }
  // Deterministic: the same request gives the same detour.
  DetourPlanner again(k.v);
  const RecoveryResult r2 = again.plan_detour(rq);
  ASSERT_TRUE(r2.ok);
  ASSERT_EQ(r2.detour.size(), r.detour.size());
  for (std::size_t i = 0; i < r.detour.size(); ++i) ASSERT_EQ(r2.detour[i].p_W, r.detour[i].p_W) << i;
}

// A trail that an obstacle seen since now blocks is not retreated along.
TEST(DetourPlanner, RetreatStopsWhereTheTrailIsNoLongerFree) {
  const Pocket k;
  std::vector<Vec3> behind = k.front;
  for (double y = -k.w; y <= k.w + 1e-9; y += 0.05)
    for (double z = -2.0; z <= 4.0 + 1e-9; z += 0.05) behind.push_back(Vec3(-0.5, y, z));  // across the channel
  const KdTreeMap stat(k.walls), unk(behind);
  const RecoveryParams P;
  RecoveryRequest rq = pocket_request(k, stat, unk, P);
  rq.trail = &k.trail;
  DetourPlanner dp(k.v);
  const RecoveryResult r = dp.plan_detour(rq);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("the flown trail is no longer free"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace OMNIDWA_UNITY_ID
}  // namespace omnidwa::global
