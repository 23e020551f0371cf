// The keep-up guard against hand calculations of its floor, and in a closed loop: a proposal
// that always brakes falls behind a steady leader without the guard and stays near the band
// with it.
#include <gtest/gtest.h>

#include <cmath>

#include "lib/control/keep_up_guard.h"
#include "lib/loop/closed_loop_step.h"

namespace ecodrive {
namespace {

KeepUpGuardConfig On() {
  KeepUpGuardConfig c;
  c.enabled = true;  // T_max 2.5 s, s0 3 m, catch-up 1 m/s over 23 m, response 2 s
  return c;
}

TEST(KeepUpGuard, NoFloorWithinTheBandOrWhenOff) {
  const KeepUpGuard guard(On(), 2.0);
  // v_c = 10: s_max = 3 + 25 = 28 m.
  EXPECT_EQ(guard.Apply(-3.0, 28.0, 10.0, 15.0), -3.0);
  EXPECT_EQ(guard.Apply(-1.25, 10.0, 10.0, 15.0), -1.25);
  const KeepUpGuard off(KeepUpGuardConfig(), 2.0);
  EXPECT_EQ(off.Apply(-3.0, 500.0, 10.0, 15.0), -3.0);
}

TEST(KeepUpGuard, FloorBeyondTheBandByHand) {
  const KeepUpGuard guard(On(), 2.0);
  // s = 39.5 m at v_c = 10: 11.5 m beyond s_max = 28, half the ramp: v_ref = v_p + 0.5.
  // v_p = 10: floor (10.5 − 10)/2 = 0.25.
  EXPECT_DOUBLE_EQ(guard.Floor(39.5, 10.0, 10.0), 0.25);
  EXPECT_DOUBLE_EQ(guard.Apply(-2.0, 39.5, 10.0, 10.0), 0.25);
  EXPECT_DOUBLE_EQ(guard.Apply(1.0, 39.5, 10.0, 10.0), 1.0);  // a larger proposal stands
  // Far beyond (full ramp), slower leader: floor (8 + 1 − 10)/2 = −0.5.
  EXPECT_DOUBLE_EQ(guard.Floor(200.0, 10.0, 8.0), -0.5);
  // A leader far faster: the floor stops at u_max.
  EXPECT_DOUBLE_EQ(guard.Floor(200.0, 10.0, 30.0), 2.0);
  // Standstill: s_max = 3 m; s = 4 m: v_ref = 0 + 1/23, floor 1/46.
  EXPECT_DOUBLE_EQ(guard.Floor(4.0, 0.0, 0.0), 1.0 / 46.0);
}

// A steady 15 m/s leader; the caller proposes −1 m/s² every step.
double FinalGap(bool guard_on, double* max_excess) {
  auto pool = std::make_shared<LeaderPool>();
  pool->profiles.push_back(LeaderProfile::FromSpeeds(0, "test", 0.5, std::vector<double>(400, 15.0)));
  ExperimentConfig cfg;
  cfg.world.episode_steps = 300;
  cfg.controllers.policy_keep_up = On();
  cfg.controllers.policy_keep_up.enabled = guard_on;
  WorldOptions wo;
  wo.num_envs = 1;
  wo.seed = 3;
  VecWorld world(cfg.world, pool, wo);
  ClosedLoopStep step(cfg, 1, /*certify=*/false);
  const std::uint8_t active = 1;
  const double u_L = -1.0;
  *max_excess = -1e9;
  double gap = 0.0;
  for (int k = 0; k < 250; ++k) {
    step.Step(world, &u_L, &active, InactiveLanes::kStepWithZero, nullptr);
    const StepInfo& info = step.batch().info[0];
    const PhysicalState p = world.State(0);
    gap = info.gap_pc;
    if (k > 100) *max_excess = std::max(*max_excess, gap - (3.0 + 2.5 * p.v_c));
    if (guard_on) EXPECT_GE(step.record(0).u_L, u_L);  // the record holds the guarded proposal
  }
  return gap;
}

TEST(KeepUpGuard, KeepsABrakingProposalNearTheBandInTheClosedLoop) {
  double excess_off = 0.0, excess_on = 0.0;
  const double gap_off = FinalGap(false, &excess_off);
  const double gap_on = FinalGap(true, &excess_on);
  // Without the guard the CAV stops and the 15 m/s leader drives away (> 1 km in 125 s).
  EXPECT_GT(gap_off, 1000.0);
  // With it, beyond s_max the floor is ≥ (v_p − v_c)/2 > −1 until the CAV is 2 m/s faster than
  // the leader, so it closes back to s_max: the gap stays within the ramp distance of s_max.
  EXPECT_LT(excess_on, 23.0 + 1.0);
  EXPECT_LT(gap_on, 3.0 + 2.5 * 15.0 + 24.0);
}

}  // namespace
}  // namespace ecodrive
