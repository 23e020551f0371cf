#include <gtest/gtest.h>

#include <cmath>

#include "lib/world/idm_calibration.h"
#include "lib/world/vehicle.h"

namespace ecodrive {
namespace {

// A recorded pair made by the same open-loop IDM rollout with a known T.
CarFollowingPair SyntheticPair(double T, int id) {
  const IdmModel idm;
  CarFollowingPair p;
  p.event_id = id;
  const double dt = 0.1;
  double x_lead = 25.0, v_lead = 12.0;
  VehicleState f{0.0, 11.0};
  for (int k = 0; k < 300; ++k) {
    p.t_s.push_back(dt * k);
    p.gap_m.push_back(x_lead - f.s);
    p.v_follower.push_back(f.v);
    p.v_leader.push_back(v_lead);
    const double a = EffectiveAcceleration(f.v, idm.Acceleration(T, f.v, x_lead - f.s, f.v - v_lead), dt);
    f = StepVehicle(f, a, dt);
    const double v_next = std::max(0.0, 12.0 + 4.0 * std::sin(0.05 * (k + 1)));
    x_lead += 0.5 * (v_lead + v_next) * dt;
    v_lead = v_next;
  }
  return p;
}

TEST(IdmCalibration, RecoversTheTimeHeadwayOfAnIdmFollower) {
  const IdmModel idm;
  std::vector<CarFollowingPair> pairs;
  for (double T : {0.8, 1.4, 2.6, 4.0}) pairs.push_back(SyntheticPair(T, static_cast<int>(pairs.size())));
  IdmCalibrationOptions o;
  const auto results = CalibrateIdmCases(pairs, idm, o);
  ASSERT_EQ(results.size(), 4u);
  const double truth[] = {0.8, 1.4, 2.6, 4.0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(results[static_cast<std::size_t>(i)].time_headway, truth[i], 1e-3);
    EXPECT_LT(results[static_cast<std::size_t>(i)].fit_rmse, 1e-2);
    EXPECT_EQ(results[static_cast<std::size_t>(i)].event_id, i);
    EXPECT_EQ(results[static_cast<std::size_t>(i)].n_samples, 299);
  }
  EXPECT_TRUE(results[1].in_range);
  EXPECT_FALSE(results[3].in_range);
  EXPECT_NEAR(IdmSpacingRmse(pairs[1], idm, 1.4), 0.0, 1e-9);
  EXPECT_GT(IdmSpacingRmse(pairs[1], idm, 2.0), 0.5);
}

}  // namespace
}  // namespace ecodrive
