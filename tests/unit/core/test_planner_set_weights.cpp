// Planner::set_weights (issue 18: dynamic_reconfigure of the weights): the same commands as a
// planner built with those weights, and a bad set is refused whole.
#include <gtest/gtest.h>

#include "omnidwa/collision.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa/supervisor.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
GlobalPath straight() {
  std::vector<Waypoint> w;
  for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0, 1.5), Quat::Identity()});
  return GlobalPath(w);
}
}  // namespace

TEST(PlannerSetWeights, SameCommandsAsAPlannerBuiltWithThoseWeights) {
  const GlobalPath path = straight();
  BruteForceMap map({Vec3(2.0, 0.6, 1.5), Vec3(2.0, -0.9, 1.2)});
  BruteForceMap unknown({Vec3(1.5, 0.5, 1.5)});
  CostWeights standard{5, 60, 1, 30, 2, 0}, agile{10, 0, 5, 1, 20, 3};
  PlannerConfig built;
  built.standard = standard;
  built.agile = agile;
  Planner a(test::omnicopter(), PlannerConfig{}), b(test::omnicopter(), built), base(test::omnicopter(), PlannerConfig{});
  ASSERT_TRUE(a.set_weights(standard, agile).empty());
  EXPECT_EQ(a.config().standard.path, 60.0);
  EXPECT_EQ(a.config().agile.clear, 20.0);
  Rng r1(3), r2(3), r3(3);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  bool differs_from_default = false;
  const BruteForceMap* unknown_sets[] = {nullptr, &unknown};  // Standard, then Agile
  for (const BruteForceMap* u : unknown_sets) {
    const auto ra = a.plan(s, path, {&map, u}, r1);
    const auto rb = b.plan(s, path, {&map, u}, r2);
    const auto rc = base.plan(s, path, {&map, u}, r3);
    ASSERT_EQ(ra.status, PlanStatus::Ok);
    EXPECT_EQ(ra.mode, u ? PlannerMode::Agile : PlannerMode::Standard);
    for (int d = 0; d < 6; ++d) EXPECT_EQ(ra.command.to_array()[d], rb.command.to_array()[d]);
    EXPECT_EQ(ra.best_total, rb.best_total);
    differs_from_default = differs_from_default || ra.best_total != rc.best_total;
  }
  EXPECT_TRUE(differs_from_default);  // the new weights are the ones used
}

TEST(PlannerSetWeights, InvalidSetIsRefusedWholeAndNamesTheField) {
  Planner p(test::omnicopter(), PlannerConfig{});
  CostWeights bad_standard{1, 2, 3, 4, 5, 6}, bad_agile = CostWeights::agile_default();
  bad_standard.head = -1.0;
  bad_agile.face = std::numeric_limits<double>::quiet_NaN();
  const auto problems = p.set_weights(bad_standard, bad_agile);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("planner.weights.standard.head"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("planner.weights.agile.face"), std::string::npos) << problems[1];
  EXPECT_EQ(p.config().standard.goal, CostWeights::standard_baseline().goal);  // nothing changed
  EXPECT_EQ(p.config().agile.face, CostWeights::agile_default().face);
  // Through the supervisor too.
  Supervisor sup(test::omnicopter(), PlannerConfig{}, EvasionParams{});
  EXPECT_FALSE(sup.set_weights(bad_standard, bad_agile).empty());
  EXPECT_TRUE(sup.set_weights(CostWeights{1, 1, 1, 1, 1, 1}, CostWeights::agile_default()).empty());
  EXPECT_EQ(sup.planner().config().standard.look, 1.0);
}
}  // namespace OMNIDWA_UNITY_ID
