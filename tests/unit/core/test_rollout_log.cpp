// Planner::log_rollouts (rollout_log.hpp): the chosen rollout, the K best others and up to K
// rejected ones, for every evaluation (plain, one-pass, best-first); logging never changes a
// decision.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_planner.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

using namespace omnidwa;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

enum class Eval { Plain, OnePass, BestFirst, RecordAll };

PlannerConfig config_for(Eval e) {
  PlannerConfig c;
  c.sampler.samples = 1500;
  c.agile = {40, 20, 30, 10, 1, 10};
  c.prune_by_cost_bound = e != Eval::Plain;
  c.best_first = e == Eval::BestFirst;
  c.record_all_rollouts = e == Eval::RecordAll;
  c.tilt_max_standard_rad = 0.6;  // some tilt rejections too
  c.tilt_max_agile_rad = 0.6;
  return c;
}

// Clutter around the start and along +x, and a small O_u cluster ahead (Agile weights).
struct Scene {
  GlobalPath path;
  std::vector<Vec3> pts, unk;
  std::unique_ptr<KdTreeMap> stat, unknown;
  Scene() {
    std::vector<Waypoint> w;
    for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0.3 * std::sin(0.1 * i), 1.5), Quat::Identity()});
    path = GlobalPath(w);
    std::mt19937_64 g(3);
    for (int i = 0; i < 2500; ++i) {
      const Vec3 p = test::random_vec(g, -3.0, 3.0) + Vec3(0, 0, 1.5);
      const double r = (p - Vec3(0, 0, 1.5)).norm();
      if (r > 0.75 && r < 2.5) pts.push_back(p);
    }
    for (int i = 0; i < 30; ++i) unk.push_back(Vec3(1.2, 0.6, 1.5) + test::random_vec(g, 0, 0.3));
    stat = std::make_unique<KdTreeMap>(pts);
    unknown = std::make_unique<KdTreeMap>(unk);
  }
  Obstacles obstacles() const { return {stat.get(), unknown.get()}; }
};

VehicleState start() {
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.5, 0.1, 0);
  return s;
}

bool before(const LoggedRollout& a, const LoggedRollout& b) {
  return a.total < b.total || (a.total == b.total && a.sample < b.sample);
}

// The shape every log must have: chosen first (the result's), then best ascending, then
// rejected; poses per rollout; reasons consistent with the result's counts.
void expect_well_formed(const RolloutLog& log, const PlanResult& r, std::size_t k, const PlannerConfig& c) {
  ASSERT_EQ(log.poses_per_rollout, static_cast<std::size_t>(c.poses_per_rollout));
  ASSERT_EQ(log.poses.size(), log.rollouts.size() * log.poses_per_rollout);
  ASSERT_FALSE(log.rollouts.empty());
  ASSERT_EQ(r.status, PlanStatus::Ok);
  const LoggedRollout& ch = log.rollouts[0];
  EXPECT_EQ(ch.kind, LoggedRolloutKind::Chosen);
  EXPECT_EQ(static_cast<int>(ch.sample), r.best_index);
  EXPECT_EQ(ch.total, r.best_total);
  for (int t = 0; t < kCostTermCount; ++t) {
    EXPECT_EQ(ch.costs[t], r.best_costs[t]) << t;
    EXPECT_EQ(ch.weighted[t], r.best_weighted[t]) << t;
  }
  for (std::size_t p = 0; p < log.poses_per_rollout; ++p) {
    EXPECT_EQ(log.poses[p].p_W, r.best_rollout[p].p_W);
    EXPECT_EQ(log.poses[p].q_W_B.coeffs(), r.best_rollout[p].q_W_B.coeffs());
  }
  std::size_t best = 0, rejected = 0;
  for (std::size_t j = 1; j < log.rollouts.size(); ++j) {
    const LoggedRollout& e = log.rollouts[j];
    if (e.kind == LoggedRolloutKind::Best) {
      ASSERT_EQ(rejected, 0u) << "best after rejected";
      EXPECT_EQ(e.rejection, RolloutRejection::None);
      EXPECT_GE(e.total, ch.total);
      if (best > 0) EXPECT_TRUE(before(log.rollouts[j - 1], e)) << j;
      double J = 0.0;
      for (int t = 0; t < kCostTermCount; ++t) J += std::isnan(e.costs[t]) ? 0.0 : e.weighted[t];
      EXPECT_NEAR(J, e.total, 1e-9 * (1 + std::abs(J)));
      ++best;
    } else {
      ASSERT_EQ(e.kind, LoggedRolloutKind::Rejected);
      EXPECT_NE(e.rejection, RolloutRejection::None);
      EXPECT_TRUE(std::isnan(e.total));
      const bool hit = e.rejection == RolloutRejection::StaticMap || e.rejection == RolloutRejection::Unknown;
      EXPECT_EQ(e.first_collision_pose >= 0, hit);
      EXPECT_LT(e.first_collision_pose, c.poses_per_rollout);
      ++rejected;
    }
  }
  EXPECT_LE(best, k);
  const std::size_t R = r.counts.rejected_static + r.counts.rejected_unknown + r.counts.rejected_tilt + r.counts.rejected_unobserved;
  EXPECT_EQ(rejected, std::min(k, R));
  // The listed samples are distinct.
  std::vector<std::uint32_t> ids;
  for (const auto& e : log.rollouts) ids.push_back(e.sample);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
}

}  // namespace

// Logging after every cycle changes no decision, for every evaluation (the same seeds, the
// same worlds, five consecutive cycles so the previous best feeds back).
TEST(RolloutLog, LoggingNeverChangesTheDecision) {
  const Scene sc;
  for (Eval e : {Eval::Plain, Eval::OnePass, Eval::BestFirst}) {
    const PlannerConfig c = config_for(e);
    Planner quiet(test::omnicopter(), c), logged(test::omnicopter(), c);
    Rng ra(11), rb(11);
    VehicleState s = start();
    RolloutLog log;
    for (int cycle = 0; cycle < 5; ++cycle) {
      const PlanResult a = quiet.plan(s, sc.path, sc.obstacles(), ra);
      const PlanResult b = logged.plan(s, sc.path, sc.obstacles(), rb);
      logged.log_rollouts(6, log);
      test::expect_same_decision(a, b, cycle);
      expect_well_formed(log, b, 6, c);
      s.T_W_B.p_W.x() += 0.05;
      s.twist_B = a.command;
    }
  }
}

// Without pruning, the K best others are exactly the K lowest (J, sample) of all valid
// samples; the rejected ones carry the planner's own reasons and first colliding poses.
TEST(RolloutLog, PlainListsTheKLowestOfAllValidSamples) {
  const Scene sc;
  const PlannerConfig c = config_for(Eval::RecordAll);
  Planner planner(test::omnicopter(), c);
  Rng rng(4);
  const PlanResult r = planner.plan(start(), sc.path, sc.obstacles(), rng);
  const std::size_t k = 7;
  RolloutLog log;
  planner.log_rollouts(k, log);
  expect_well_formed(log, r, k, c);
  const RolloutRecord all = planner.last_rollouts();
  std::vector<std::uint32_t> valid;
  for (std::uint32_t i = 0; i < all.total.size(); ++i)
    if (std::isfinite(all.total[i]) && static_cast<int>(i) != r.best_index) valid.push_back(i);
  std::sort(valid.begin(), valid.end(), [&](auto a, auto b) { return all.total[a] < all.total[b] || (all.total[a] == all.total[b] && a < b); });
  ASSERT_GE(valid.size(), k);
  for (std::size_t j = 0; j < k; ++j) {
    const LoggedRollout& e = log.rollouts[1 + j];
    ASSERT_EQ(e.kind, LoggedRolloutKind::Best);
    EXPECT_EQ(e.sample, valid[j]) << j;
    EXPECT_EQ(e.total, all.total[valid[j]]);
    for (int t = 0; t < kCostTermCount; ++t) EXPECT_EQ(e.costs[t], all.costs[t][valid[j]]) << "every term is scored";
    for (std::size_t p = 0; p < log.poses_per_rollout; ++p)
      EXPECT_EQ(log.poses[(1 + j) * log.poses_per_rollout + p].p_W, all.rollouts->position(e.sample, p));
  }
  std::size_t reasons[5] = {};
  for (const auto& e : log.rollouts) {
    if (e.kind != LoggedRolloutKind::Rejected) continue;
    ++reasons[static_cast<int>(e.rejection)];
    const int hs = all.first_collision_static[e.sample], hu = all.first_collision_unknown[e.sample];
    switch (e.rejection) {
      case RolloutRejection::StaticMap: EXPECT_EQ(e.first_collision_pose, hs); break;
      case RolloutRejection::Unknown: EXPECT_EQ(hs, -1); EXPECT_EQ(e.first_collision_pose, hu); break;
      case RolloutRejection::Tilt: EXPECT_EQ(all.rejected_constraint[e.sample], 1); break;
      default: ADD_FAILURE() << "unexpected reason " << to_string(e.rejection);
    }
  }
  EXPECT_GT(reasons[static_cast<int>(RolloutRejection::StaticMap)] + reasons[static_cast<int>(RolloutRejection::Tilt)], 0u);
}

// Under pruning, every listed rollout was scored in full: its J and costs are the plain
// evaluation's for that sample, bit for bit, and its rejection reason is the plain one's.
TEST(RolloutLog, PruningListsOnlyFullyScoredRolloutsWithThePlainValues) {
  const Scene sc;
  for (Eval e : {Eval::OnePass, Eval::BestFirst}) {
    Planner ref(test::omnicopter(), config_for(Eval::RecordAll)), fast(test::omnicopter(), config_for(e));
    Rng ra(8), rb(8);
    const PlanResult a = ref.plan(start(), sc.path, sc.obstacles(), ra);
    const PlanResult b = fast.plan(start(), sc.path, sc.obstacles(), rb);
    test::expect_same_decision(a, b, static_cast<int>(e));
    RolloutLog log;
    fast.log_rollouts(10, log);
    expect_well_formed(log, b, 10, config_for(e));
    const RolloutRecord all = ref.last_rollouts();
    const auto w = config_for(e).agile.as_array();
    for (const auto& x : log.rollouts) {
      if (x.kind == LoggedRolloutKind::Rejected) {
        const int hs = all.first_collision_static[x.sample], hu = all.first_collision_unknown[x.sample];
        const RolloutRejection plain = all.rejected_constraint[x.sample] == 1 ? RolloutRejection::Tilt
                                       : hs >= 0                             ? RolloutRejection::StaticMap
                                       : hu >= 0                             ? RolloutRejection::Unknown
                                                                             : RolloutRejection::None;
        EXPECT_EQ(x.rejection, plain) << x.sample;
        continue;
      }
      EXPECT_EQ(x.total, all.total[x.sample]) << x.sample;
      for (int t = 0; t < kCostTermCount; ++t)
        if (w[t] != 0.0) EXPECT_EQ(x.costs[t], all.costs[t][x.sample]) << x.sample << " term " << t;
    }
  }
}

// No rollouts when the cycle evaluated none; the buffers are reused.
TEST(RolloutLog, EmptyWithoutAnEvaluationAndBuffersReused) {
  const Scene sc;
  Planner planner(test::omnicopter(), config_for(Eval::BestFirst));
  Rng rng(2);
  RolloutLog log;
  planner.log_rollouts(5, log);  // before any cycle
  EXPECT_TRUE(log.rollouts.empty());
  const PlanResult r = planner.plan(start(), sc.path, sc.obstacles(), rng);
  ASSERT_EQ(r.status, PlanStatus::Ok);
  planner.log_rollouts(5, log);
  ASSERT_FALSE(log.rollouts.empty());
  const void* data = log.rollouts.data();
  planner.log_rollouts(5, log);
  EXPECT_EQ(static_cast<const void*>(log.rollouts.data()), data);
  VehicleState bad = start();
  bad.T_W_B.p_W.x() = std::nan("");
  EXPECT_EQ(planner.plan(bad, sc.path, sc.obstacles(), rng).status, PlanStatus::InvalidInput);
  planner.log_rollouts(5, log);
  EXPECT_TRUE(log.rollouts.empty());
  EXPECT_STREQ(to_string(RolloutRejection::StaticMap), "static");
  EXPECT_STREQ(to_string(LoggedRolloutKind::Rejected), "rejected");
}
}  // namespace OMNIDWA_UNITY_ID
