// Brake-savable start states against hand calculations.
#include <gtest/gtest.h>

#include "lib/config/config_loader.h"
#include "lib/falsify/start_state.h"

namespace ecodrive {
namespace {

ExperimentConfig Defaults() {
  ExperimentConfig c = LoadExperimentConfig("");
  c.world.dynamics.collision_gap = 0.0;
  c.mpc.brake_savable_margin = 0.5;
  c.mpc.disturbance_bound = 0.3;
  c.world.disturbance.measurement_bound_s = 0.1;
  c.world.disturbance.measurement_bound_v = 0.2;
  return c;
}

TEST(StartState, BothStandingNeedsTheMarginPlusBothLowerings) {
  // Nobody moves: savable iff gap − b_s − c_w > collision_gap + margin, i.e. gap > 0.9 m.
  EXPECT_NEAR(SmallestSavableGap(Defaults(), 0.0, 0.0), 0.9, 1e-8);
}

TEST(StartState, MovingCavBehindAStoppedLeaderNeedsItsBrakingDistance) {
  // v_c = 6 m/s at u_min = −3 behind a standing leader: braking from the next step covers
  // 6·τ (the step at u_b = −3 is the braking itself: the first step moves 3 − 0.375 m) and
  // then 1.875 + 1.125 + 0.375 m, 6 m = v²/(2·3) in all; plus margin and lowerings: 6.9 m.
  EXPECT_NEAR(SmallestSavableGap(Defaults(), 6.0, 0.0), 6.9, 1e-8);
}

TEST(StartState, DrawnStatesAreSavableAndNearTheBoundaryAtThetaZero) {
  const ExperimentConfig c = Defaults();
  for (double vc : {0.0, 0.3, 0.7, 1.0})
    for (double vp : {0.0, 12.0, 35.0}) {
      const StartState s = DrawSavableStart(c, 0.0, vc, vp);
      EXPECT_TRUE(SavableForEveryMeasurement(c, s.gap, s.v_c, s.v_p));
      EXPECT_FALSE(SavableForEveryMeasurement(c, s.gap - 1e-5, s.v_c, s.v_p));
      EXPECT_DOUBLE_EQ(s.v_c, 35.0 * vc);
      const StartState far = DrawSavableStart(c, 1.0, vc, vp);
      EXPECT_NEAR(far.gap - s.gap, c.falsify.start_gap_range, 1e-9);
    }
}

}  // namespace
}  // namespace ecodrive
