// The planning cycle does not touch the heap after the first cycle (one thread, reused
// PlanResult). A counting global operator new proves it: this file replaces operator new
// for the whole omnidwa_core_tests executable, counting only while `g_counting` is set.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "omnidwa/distance_field.hpp"
#include "omnidwa/planner.hpp"
#include "omnidwa_test_support.hpp"
#include "omnidwa_test_vehicle.hpp"

// Unique per file in a unity build (tests/CMakeLists.txt): helpers of the same name in two
// files of one test executable do not clash.
namespace OMNIDWA_UNITY_ID {
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace
}  // namespace OMNIDWA_UNITY_ID

// The replacements are global (they may not be declared within a namespace).
void* operator new(std::size_t n) {
  if (OMNIDWA_UNITY_ID::g_counting.load(std::memory_order_relaxed))
    OMNIDWA_UNITY_ID::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace OMNIDWA_UNITY_ID {
using namespace omnidwa;

TEST(PlannerAllocation, NoHeapAllocationPerCycleAfterTheFirst) {
  std::vector<Waypoint> w;
  for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0.3 * std::sin(0.1 * i), 1.5), Quat::Identity()});
  const GlobalPath path(w);
  std::mt19937_64 g(1);
  std::vector<Vec3> pts, unk;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = test::random_vec(g, -3.5, 3.5) + Vec3(0, 0, 1.5);
    if ((p - Vec3(0, 0, 1.5)).norm() > 1.0 && (p - Vec3(0, 0, 1.5)).norm() < 3.9) pts.push_back(p);
  }
  for (int i = 0; i < 40; ++i) unk.push_back(Vec3(1.5, 0.8, 1.5) + test::random_vec(g, 0, 0.3));
  const FieldBackedMap field(pts, Vec3(0, 0, 1.5), {0.05, 4.0});
  const KdTreeMap unknown(unk);
  PlannerConfig c;
  c.sampler.samples = 3000;
  c.collision.bounding_sphere_early_out = true;
  c.agile = {40, 20, 30, 10, 1, 10};  // every term evaluated
  Planner planner(test::omnicopter(), c);
  VehicleState s;
  s.T_W_B.p_W = Vec3(0, 0, 1.5);
  s.twist_B.v_B = Vec3(0.4, 0, 0);
  Rng rng(5);
  PlanResult r;
  planner.plan(s, path, {&field, &unknown}, rng, r);  // first cycle: buffers grow
  ASSERT_EQ(r.status, PlanStatus::Ok);
  g_allocations = 0;
  g_counting = true;
  for (int cycle = 0; cycle < 5; ++cycle) {
    s.T_W_B.p_W.x() += 0.05;
    planner.plan(s, path, {&field, &unknown}, rng, r);
  }
  g_counting = false;
  EXPECT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.mode, PlannerMode::Agile);
  EXPECT_EQ(g_allocations.load(), 0);
  // The counter itself works: a vector allocation is seen.
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(10);
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 1);
  delete v;
}

// log.rollouts: logging the rollouts into a reused RolloutLog allocates nothing after the
// first cycle either (for each evaluation).
TEST(PlannerAllocation, RolloutLogNoHeapAllocationPerCycleAfterTheFirst) {
  std::vector<Waypoint> w;
  for (int i = 0; i <= 60; ++i) w.push_back({Vec3(0.1 * i, 0.0, 1.5), Quat::Identity()});
  const GlobalPath path(w);
  std::mt19937_64 g(2);
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = test::random_vec(g, -3.0, 3.0) + Vec3(0, 0, 1.5);
    if ((p - Vec3(0, 0, 1.5)).norm() > 0.8 && (p - Vec3(0, 0, 1.5)).norm() < 2.5) pts.push_back(p);
  }
  const KdTreeMap stat(pts);
  for (int mode = 0; mode < 3; ++mode) {
    PlannerConfig c;
    c.sampler.samples = 1000;
    c.prune_by_cost_bound = mode > 0;
    c.best_first = mode == 2;
    Planner planner(test::omnicopter(), c);
    VehicleState s;
    s.T_W_B.p_W = Vec3(0, 0, 1.5);
    s.twist_B.v_B = Vec3(0.4, 0, 0);
    Rng rng(5);
    PlanResult r;
    RolloutLog log;
    planner.plan(s, path, {&stat, nullptr}, rng, r);
    planner.log_rollouts(8, log);
    ASSERT_FALSE(log.rollouts.empty());
    g_allocations = 0;
    g_counting = true;
    for (int cycle = 0; cycle < 4; ++cycle) {
      s.T_W_B.p_W.x() += 0.05;
      planner.plan(s, path, {&stat, nullptr}, rng, r);
      planner.log_rollouts(8, log);
    }
    g_counting = false;
    EXPECT_EQ(r.status, PlanStatus::Ok);
    EXPECT_EQ(g_allocations.load(), 0) << "evaluation " << mode;
  }
}
}  // namespace OMNIDWA_UNITY_ID
