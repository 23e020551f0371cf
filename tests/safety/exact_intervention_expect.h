#pragma once
// The checks on the counts of exact_reference::RunExactCheck (printed for the record).
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/safety/exact_intervention_reference.h"

namespace ecodrive::exact_reference {

/// Every state counted and certified, at least half with a row on ū₀ active and a quarter
/// where the weighted QP alone misses u_L, |u_s − u_L| ≤ 1e-9 inside the range and ≤ 1e-6
/// (the LP's accuracy) to its end beyond it, every certified plan inside G z ≤ h.
inline void ExpectExact(const ExactCheckCounts& c, int certifiable, int outside, int horizon) {
  std::printf("N = %d: %d states, %d with a row on u0 active in the weighted QP (upper row %d, speed limit binding "
              "%d), %d where it missed u_L; %d exact, max |u_s - u_L| %.3g; %d beyond the range, max |u_s - end| "
              "%.3g; %d braking without a QP\n",
              horizon, c.states, c.first_input_row, c.upper_row_active, c.speed_limited, c.weighted_missed, c.exact,
              c.max_error, c.outside, c.max_outside_error, c.skipped_braking);
  ASSERT_EQ(c.states, certifiable);
  ASSERT_EQ(c.outside, outside);
  EXPECT_EQ(c.not_certified, 0);
  EXPECT_EQ(c.plan_violations, 0);
  EXPECT_EQ(c.weighted_unsolved, 0);
  EXPECT_EQ(c.exact, c.states);
  EXPECT_GE(c.first_input_row, c.states / 2);
  EXPECT_GE(c.weighted_missed, c.states / 4);
  EXPECT_LE(c.max_error, 1e-9);
  EXPECT_LE(c.max_outside_error, 1e-6);
}

}  // namespace ecodrive::exact_reference
