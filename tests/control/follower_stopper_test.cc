// FollowerStopper (Stern et al. 2018) against hand calculations of its command-speed regions.
#include <gtest/gtest.h>

#include "lib/control/controller_registry.h"
#include "lib/control/follower_stopper.h"

namespace ecodrive {
namespace {

// Closing at 2 m/s (v_c = 12, v_lead = 10): (Δv⁻)² = 4, so Δx₁ = 4.5 + 4/3 = 35/6 m,
// Δx₂ = 5.25 + 2 = 7.25 m, Δx₃ = 6 + 4 = 10 m; v = min(max(10, 0), U = 15) = 10 m/s.
TEST(FollowerStopper, CommandSpeedInEachRegionWhileClosing) {
  auto cmd = [](double gap) { return FollowerStopperCommandSpeed(gap, 12.0, 10.0, 15.0); };
  EXPECT_EQ(cmd(3.0), 0.0);
  EXPECT_EQ(cmd(35.0 / 6.0), 0.0);                 // Δx = Δx₁: still stopped
  EXPECT_NEAR(cmd(6.5), 80.0 / 17.0, 1e-12);       // 10 (2/3) / (17/12)
  EXPECT_NEAR(cmd(7.25), 10.0, 1e-12);             // Δx₂: the leader's speed
  EXPECT_NEAR(cmd(8.625), 12.5, 1e-12);            // 10 + 5 (1.375 / 2.75)
  EXPECT_NEAR(cmd(10.0), 15.0, 1e-12);             // Δx₃: U
  EXPECT_EQ(cmd(50.0), 15.0);
}

// Opening (v_lead ≥ v_c): Δv⁻ = 0 and the band is 4.5 / 5.25 / 6 m; v is capped at U and
// never negative.
TEST(FollowerStopper, CommandSpeedWhileOpeningCapsTheLeaderSpeed) {
  EXPECT_NEAR(FollowerStopperCommandSpeed(5.0, 8.0, 20.0, 15.0), 15.0 * 0.5 / 0.75, 1e-12);  // v = U
  EXPECT_NEAR(FollowerStopperCommandSpeed(5.625, 8.0, 9.0, 15.0), 9.0 + 6.0 * 0.375 / 0.75, 1e-12);
  EXPECT_EQ(FollowerStopperCommandSpeed(5.0, 0.0, -1.0, 15.0), 0.0);  // v = max(v_lead, 0) = 0
}

// The acceleration reaches the command speed in one step, clipped to [u_min, u_max].
TEST(FollowerStopper, AccelerationReachesTheCommandSpeedInOneStepWithinU) {
  ExperimentConfig c;
  c.controllers.follower_stopper.command_speed = 15.0;
  const auto fs = MakeController("follower_stopper", c);
  ControllerInput in;
  in.state.s_c = 100.0;
  in.state.v_c = 12.0;
  in.state.v_p = 10.0;
  in.state.s_p = 108.625;  // v_cmd = 12.5
  EXPECT_NEAR(fs->Act(in).u, 0.5 / c.world.dynamics.tau, 1e-12);
  in.state.s_p = 103.0;  // v_cmd = 0: −12/τ = −24, clipped
  EXPECT_EQ(fs->Act(in).u, c.mpc.u_min);
  in.state.v_c = 0.0;
  in.state.v_p = 20.0;
  in.state.s_p = 150.0;  // v_cmd = U = 15: +30, clipped
  EXPECT_EQ(fs->Act(in).u, c.mpc.u_max);
}

}  // namespace
}  // namespace ecodrive
