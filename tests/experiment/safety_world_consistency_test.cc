// The safety room rebuilds the car-following matrices itself (it must not depend on the
// world room); this checks that both rooms agree, and that the tube monitor measures the
// same realised disturbance as the world's model.
#include <gtest/gtest.h>

#include "lib/safety/error_dynamics.h"
#include "lib/safety/tube_monitor.h"
#include "lib/safety/tube_sets.h"
#include "lib/world/car_following.h"

namespace ecodrive {
namespace {

TEST(SafetyWorldConsistency, ErrorDynamicsMatchTheWorldModel) {
  for (const double tau : {0.1, 0.5, 1.0}) {
    for (const double h : {0.0, 0.5, 1.7}) {
      DynamicsConfig c;
      c.tau = tau;
      c.headway = h;
      const ErrorDynamics s = MakeErrorDynamics(c);
      const CarFollowingModel w(c);
      EXPECT_LE((s.A - w.A).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LE((s.B - w.B).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LE((s.Bc - w.Bc).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(SafetyWorldConsistency, MonitorAndWorldAgreeOnTheRealisedDisturbance) {
  const DynamicsConfig c;
  const TubeSets sets = ComputeTubeSets(MpcConfig{}, c);
  const CarFollowingModel w(c);
  TubeMonitor m(sets);
  const Eigen::Vector2d x(2.0, -0.7), w_true(0.12, -0.25);
  const double u = -1.1, ap = 0.4;
  const Eigen::Vector2d x_next = w.Actual(x, u, ap, w_true);
  const TubeMonitorStep st = m.Record(x, u, ap, x_next);
  EXPECT_LE((st.w - w.RealisedDisturbance(x, u, ap, x_next)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((st.w - w_true).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_TRUE(st.inside);
}

}  // namespace
}  // namespace ecodrive
