#pragma once
// Shared planner-test assertion: two plans decide exactly alike (bit for bit).
#include <gtest/gtest.h>

#include "omnidwa/planner.hpp"

namespace omnidwa::test {

//! Fails (ASSERT) unless a and b have the same status, best index, command, J and raw costs.
inline void expect_same_decision(const PlanResult& a, const PlanResult& b, int n) {
  ASSERT_EQ(a.status, b.status) << "case " << n;
  ASSERT_EQ(a.best_index, b.best_index) << "case " << n;
  const auto xa = a.command.to_array(), xb = b.command.to_array();
  for (int d = 0; d < 6; ++d) ASSERT_EQ(xa[d], xb[d]) << "case " << n << " axis " << d;  // bit for bit
  ASSERT_EQ(a.best_total, b.best_total) << "case " << n;
  for (int t = 0; t < kCostTermCount; ++t) ASSERT_EQ(a.best_costs[t], b.best_costs[t]) << "case " << n << " term " << t;
}

}  // namespace omnidwa::test
