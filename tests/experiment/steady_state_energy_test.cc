// The steady-state window and tally against hand calculations.
#include <gtest/gtest.h>

#include <cmath>

#include "lib/evaluate/steady_state_energy.h"

namespace ecodrive {
namespace {

TEST(FirstSteadyStep, IsTheCeilingOfTheTransientInSteps) {
  EXPECT_EQ(FirstSteadyStep(10.0, 0.5), 20);  // exact up to rounding: not 21
  EXPECT_EQ(FirstSteadyStep(1.2, 0.5), 3);
  EXPECT_EQ(FirstSteadyStep(0.0, 0.5), 0);
  EXPECT_EQ(FirstSteadyStep(0.3, 0.1), 3);   // 0.3 / 0.1 = 2.9999999999999996
}

TEST(SteadyStateTally, CountsTransitionsFromTheFirstSteadyStepOverTheDistanceFromThere) {
  // Four transitions at τ = 0.5 s, steady from k0 = 2.
  SteadyStateTally t(2, 0.5);
  const double s_c[] = {0, 10, 20, 31}, s_h[] = {0, 9, 19, 30};
  const double P_c[] = {1000, 2000, 3000, 4000}, P_h[] = {500, 500, 1500, 2500}, gap[] = {5, 6, 7, 9};
  for (int k = 0; k < 4; ++k) t.Add(k, s_c[k], s_h[k], P_c[k], P_h[k], gap[k]);
  t.End(43, 41);
  // CAV: (3000 + 4000) W x 0.5 s = 3500 J over 43 − 20 = 23 m; HDV: 2000 J over 41 − 19 = 22 m.
  EXPECT_NEAR(t.cav_kj_per_km(), 3500.0 / 23.0, 1e-12);
  EXPECT_NEAR(t.hdv_kj_per_km(), 2000.0 / 22.0, 1e-12);
  EXPECT_NEAR(t.holistic_kj_per_km(), 3500.0 / 23.0 + 2000.0 / 22.0, 1e-12);
  EXPECT_NEAR(t.mean_gap_pc(), (7.0 + 9.0) / 2.0, 1e-12);
}

TEST(SteadyStateTally, IsUndefinedWithoutSteadyTransitionsOrDistance) {
  SteadyStateTally short_episode(5, 0.5);
  for (int k = 0; k < 5; ++k) short_episode.Add(k, k, k, 1000, 1000, 10);
  short_episode.End(5, 5);
  EXPECT_TRUE(std::isnan(short_episode.holistic_kj_per_km()));
  EXPECT_TRUE(std::isnan(short_episode.mean_gap_pc()));

  SteadyStateTally standing(0, 0.5);  // stopped throughout: energy but no distance
  standing.Add(0, 3, 0, 100, 100, 4);
  standing.End(3, 0);
  EXPECT_TRUE(std::isnan(standing.cav_kj_per_km()));
  EXPECT_TRUE(std::isnan(standing.hdv_kj_per_km()));
  EXPECT_NEAR(standing.mean_gap_pc(), 4.0, 1e-12);
}

}  // namespace
}  // namespace ecodrive
