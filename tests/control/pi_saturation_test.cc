// The PI controller with saturation (Stern et al. 2018) against hand calculations of its
// command-speed update and of the 38 s mean of the CAV's own speed.
#include <gtest/gtest.h>

#include "lib/control/controller_registry.h"
#include "lib/control/pi_saturation.h"

namespace ecodrive {
namespace {

// Large gap, leader 1 m/s faster: Δx_s = max(2, 4) = 4 m, α = 1, β = 1/2, and
// v_target = U + (18.5 − 7)/23 = U + 0.5: v_cmd = (U + 0.5)/2 + v_cmd_prev/2.
TEST(PiSaturation, LargeGapBlendsTheTargetWithThePreviousCommand) {
  EXPECT_NEAR(PiSaturationCommandSpeed(18.5, 5.0, 6.0, 5.0, 5.0), 5.25, 1e-12);
  EXPECT_NEAR(PiSaturationCommandSpeed(18.5, 5.0, 6.0, 5.0, 3.0), 4.25, 1e-12);
  // Beyond g_u the catch-up term saturates at v_catch = 1: v_cmd = (U + 1)/2 + v_cmd_prev/2.
  EXPECT_NEAR(PiSaturationCommandSpeed(40.0, 5.0, 6.0, 5.0, 5.0), 5.5, 1e-12);
  EXPECT_NEAR(PiSaturationCommandSpeed(100.0, 5.0, 6.0, 5.0, 5.0), 5.5, 1e-12);
}

// Gap 5 m closing at 1 m/s: Δx_s = 4, α = 1/2, β = 3/4, v_target = U (gap below g_l):
// v_cmd = 3/4 (U/2 + 4/2) + 1/4 v_cmd_prev = 0.75 · 4.5 + 1.25 = 4.625.
TEST(PiSaturation, NearTheSafetyDistanceItBlendsTowardsTheLeader) {
  EXPECT_NEAR(PiSaturationCommandSpeed(5.0, 5.0, 4.0, 5.0, 5.0), 4.625, 1e-12);
  // Leader 3 m/s faster: Δx_s = 6 m > gap, α = 0, β = 1: exactly the leader's speed.
  EXPECT_NEAR(PiSaturationCommandSpeed(5.0, 2.0, 5.0, 5.0, 9.0), 5.0, 1e-12);
  // At Δx_s + γ: α = 1 (gap 6 m, Δx_s 4 m).
  EXPECT_NEAR(PiSaturationCommandSpeed(6.0, 5.0, 4.0, 5.0, 5.0), 0.5 * 5.0 + 0.5 * 5.0, 1e-12);
}

ControllerInput Input(double gap, double v_c, double v_lead) {
  ControllerInput in;
  in.state.s_c = 100.0;
  in.state.s_p = 100.0 + gap;
  in.state.v_c = v_c;
  in.state.v_p = v_lead;
  return in;
}

// First step: U = v_c = 5 and v_cmd_prev = v_c: v_cmd = 5.25 (as above), u = 0.25/τ.
TEST(PiSaturation, FirstStepStartsFromTheOwnSpeed) {
  ExperimentConfig c;
  const auto pi = MakeController("pi_saturation", c);
  EXPECT_NEAR(pi->Act(Input(18.5, 5.0, 6.0)).u, 0.25 / c.world.dynamics.tau, 1e-12);
}

// Own speeds 1, 2, …, 100 m/s: at τ = 0.5 s the history holds the last 76 (38 s): 25 … 100,
// whose mean is 62.5. A reset forgets them.
TEST(PiSaturation, MeanSpeedCoversTheLast38Seconds) {
  ExperimentConfig c;
  c.world.dynamics.tau = 0.5;
  PiSaturation pi(c);
  for (int k = 1; k <= 100; ++k) pi.Act(Input(50.0, k, k));
  EXPECT_NEAR(pi.MeanSpeed(), 62.5, 1e-9);
  pi.ResetMemory();
  pi.Act(Input(50.0, 3.0, 3.0));
  EXPECT_NEAR(pi.MeanSpeed(), 3.0, 1e-12);
}

// The command is kept between steps and reached by an acceleration clipped to U.
TEST(PiSaturation, AccelerationIsClippedToTheInputSet) {
  ExperimentConfig c;
  PiSaturation pi(c);
  // Gap 4.5 m behind a stopped leader at 10 m/s: Δx_s = 4, α = 1/4, β = 7/8,
  // v_cmd = 7/8 (10/4 + 0) + 1/8 · 10 = 3.4375: u = −6.5625/τ, clipped to u_min.
  EXPECT_EQ(pi.Act(Input(4.5, 10.0, 0.0)).u, c.mpc.u_min);
  EXPECT_NEAR(pi.CommandSpeed(), 3.4375, 1e-12);
  // Next step at 9 m/s behind a 20 m/s leader, gap 4.5 m: Δx_s = 22, α = 0, β = 1:
  // v_cmd = 20 m/s, u = 11/τ, clipped to u_max.
  EXPECT_EQ(pi.Act(Input(4.5, 9.0, 20.0)).u, c.mpc.u_max);
  EXPECT_NEAR(pi.CommandSpeed(), 20.0, 1e-12);
}

}  // namespace
}  // namespace ecodrive
