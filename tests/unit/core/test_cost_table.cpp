// The cost-term table (kCostTerms, cost_weights.hpp) is the one declaration of a term: these
// checks show by construction that every per-term array of core is sized from it, every name
// comes from it, every exact form and bound is looked up through it, and that the planner's
// order of summation (eq. 2 in CostTermId order, split around eq. 1) follows from its columns.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <type_traits>

#include "omnidwa/cost_bounds.hpp"
#include "omnidwa/cost_terms.hpp"
#include "omnidwa/obstacle_map.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_support.hpp"

using namespace omnidwa;
using namespace omnidwa::test;

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {

// Every per-term array of core's public types has kCostTermCount entries: a new row of the
// table resizes them all.
static_assert(kCostTerms.size() == kCostTermCount);
static_assert(std::tuple_size_v<decltype(PlanResult{}.best_costs)> == kCostTermCount);
static_assert(std::tuple_size_v<decltype(PlanResult{}.best_weighted)> == kCostTermCount);
static_assert(std::extent_v<decltype(RolloutRecord::costs)> == kCostTermCount);
static_assert(std::tuple_size_v<decltype(LowerBoundContext{}.w)> == kCostTermCount);
static_assert(std::tuple_size_v<decltype(CostWeights{}.as_array())> == kCostTermCount);

// for_each_cost_term visits every row once, in CostTermId order, at compile time.
static_assert([] {
  std::size_t next = 0;
  bool ordered = true;
  for_each_cost_term([&](auto t) {
    ordered = ordered && t() == next && cost_term_index(kCostTerms[t].id) == next;
    ++next;
  });
  return ordered && next == kCostTermCount;
}());

// The planner sums J in two parts around eq. 1 (first the EndPose and Rollout terms, then the
// EndPoseUnknown ones); that is CostTermId order only if the EndPoseUnknown rows come last.
constexpr bool unknown_rows_last() {
  bool seen = false;
  for (const auto& t : kCostTerms) {
    if (t.input == CostTermInput::EndPoseUnknown) seen = true;
    else if (seen) return false;
  }
  return true;
}
static_assert(unknown_rows_last());

// A term bounded by itself at the end pose (bound EndPose) must be computable from the end pose
// alone (input EndPose): the one-pass partial sum uses its exact value before the rollout exists.
static_assert([] {
  for (const auto& t : kCostTerms)
    if (t.bound == CostTermBound::EndPose && t.input != CostTermInput::EndPose) return false;
  return true;
}());

}  // namespace

TEST(CostTable, NamesKeysAndWeightsComeFromTheTable) {
  std::set<std::string> names;
  CostWeights w;
  for (std::size_t t = 0; t < kCostTerms.size(); ++t) {
    const CostTermInfo& row = kCostTerms[t];
    EXPECT_EQ(cost_term_index(row.id), t);
    EXPECT_STREQ(to_string(row.id), row.name);
    EXPECT_EQ(find_cost_term(row.name), &row);
    EXPECT_TRUE(names.insert(row.name).second) << "duplicate name " << row.name;
    EXPECT_NE(std::string(row.equation), "");
    EXPECT_NE(std::string(row.meaning), "");
    EXPECT_GE(row.rounding_below_zero, 0.0);
    // operator[] and as_array read the row's member pointer.
    w.*row.weight = 100.0 + static_cast<double>(t);
    EXPECT_EQ(w[row.id], 100.0 + static_cast<double>(t));
    EXPECT_EQ(w.as_array()[t], 100.0 + static_cast<double>(t));
  }
  EXPECT_EQ(find_cost_term("no_such_term"), nullptr);
  // validate() names the offending weight by the row's key.
  for (const auto& row : kCostTerms) {
    CostWeights bad;
    bad.*row.weight = -1.0;
    const auto p = bad.validate("standard");
    ASSERT_EQ(p.size(), 1u) << row.name;
    EXPECT_NE(p[0].find(std::string("standard.") + row.name), std::string::npos) << p[0];
  }
}

TEST(CostTable, EveryRowHasAnExactFormAndATermObject) {
  // make_cost_terms() makes one term per row, in the table's order, and each term's score is
  // cost_term(id, ...) bit for bit: the exact forms are declared once, in cost_terms.cpp.
  const auto terms = make_cost_terms();
  ASSERT_EQ(terms.size(), kCostTerms.size());
  for (std::size_t t = 0; t < terms.size(); ++t) EXPECT_EQ(terms[t]->id(), kCostTerms[t].id);

  std::mt19937_64 rng(12);
  GlobalPath path({{Vec3(0, 0, 0), Quat::Identity()}, {Vec3(4, 0, 0), Quat::Identity()},
                   {Vec3(4, 3, 1), Quat::Identity()}});
  std::vector<Vec3> pts;
  for (int k = 0; k < 40; ++k) pts.push_back(random_vec(rng, -2.0, 4.0));
  BruteForceMap ou(pts);
  CostContext ctx;
  ctx.p_goal_W = Vec3(2, 0.5, 0);
  ctx.q_goal_W = random_quat(rng);
  ctx.p_look_W = Vec3(3, 1, 0.5);
  ctx.path = &path;
  ctx.path_segment_first = 0;
  ctx.path_segment_last = 2;
  ctx.unknown = &ou;
  const std::size_t n = 50, K = 5;
  RolloutBatch r;
  r.resize(n, K);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < K; ++k) r.set_pose(i, k, {random_vec(rng, -1.0, 5.0), random_quat(rng)});
  std::vector<std::uint32_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = static_cast<std::uint32_t>(i);
  for (const auto& term : terms) {
    std::vector<double> out(n, -7.0);
    term->score(ctx, r, idx, out);
    const CostTermInfo& row = kCostTerms[cost_term_index(term->id())];
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(out[i], cost_term(term->id(), ctx, r, i))) << row.name << " rollout " << i;
      // Never below 0 by more than the row says (the pruning margin relies on it).
      EXPECT_GE(out[i], -row.rounding_below_zero) << row.name << " rollout " << i;
    }
  }
}

TEST(CostTable, FusedUnknownPassIsTheEndPoseUnknownTerms) {
  // The rows of input EndPoseUnknown are computed in one pass over O_u (cost_clear_face): the
  // same values, bit for bit, as their own exact forms.
  std::mt19937_64 rng(5);
  std::vector<Vec3> pts;
  for (int k = 0; k < 30; ++k) pts.push_back(random_vec(rng, -2.0, 2.0));
  BruteForceMap ou(pts);
  CostContext ctx;
  ctx.unknown = &ou;
  RolloutBatch r;
  r.resize(1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose e{random_vec(rng, -3.0, 3.0), random_quat(rng)};
    r.set_pose(0, 0, e);
    double fused[kCostTermCount] = {};
    cost_clear_face(e.p_W, e.q_W_B, ctx, &fused[cost_term_index(CostTermId::Clear)],
                    &fused[cost_term_index(CostTermId::Face)]);
    for (const auto& row : kCostTerms) {
      if (row.input != CostTermInput::EndPoseUnknown) continue;
      EXPECT_TRUE(same_bits(fused[cost_term_index(row.id)], cost_term(row.id, ctx, r, 0))) << row.name;
    }
  }
}

TEST(CostTable, UnknownSetBoundsGoThroughTheTable) {
  // term_lower_bound(id) is the UnknownSet bound of row id (and 0 for the other rows), <= the
  // exact form at the same end pose.
  std::mt19937_64 rng(8);
  std::vector<Vec3> pts;
  for (int k = 0; k < 60; ++k) pts.push_back(random_vec(rng, 1.0, 2.0));
  BruteForceMap ou(pts);
  CostContext ctx;
  ctx.unknown = &ou;
  UnknownCostBounds b;
  b.build(pts, ctx.field_radius_m, ctx.clearance_min_distance_m);
  RolloutBatch r;
  r.resize(1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose e{random_vec(rng, -2.0, 3.0), random_quat(rng)};
    r.set_pose(0, 0, e);
    for (const auto& row : kCostTerms) {
      const double lb = b.term_lower_bound(row.id, e.p_W, e.q_W_B, ctx.camera_axis_B);
      if (row.bound != CostTermBound::UnknownSet) {
        EXPECT_EQ(lb, 0.0) << row.name;
        continue;
      }
      EXPECT_LE(lb, cost_term(row.id, ctx, r, 0) + row.rounding_below_zero) << row.name;
    }
  }
}
}  // namespace OMNIDWA_UNITY_ID
