#include <gtest/gtest.h>

#include "lib/world/car_following.h"
#include "lib/world/vehicle.h"

namespace ecodrive {
namespace {

TEST(CarFollowingModel, MatricesByHand) {
  DynamicsConfig c;  // τ = 0.5, h = 0.5
  c.standstill_distance = 3.0;
  const CarFollowingModel m(c);
  EXPECT_DOUBLE_EQ(m.A(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(m.A(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(m.A(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(m.A(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(m.B(0), 0.125);
  EXPECT_DOUBLE_EQ(m.B(1), 0.5);
  EXPECT_DOUBLE_EQ(m.H(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(m.H(0, 1), -0.5);
  EXPECT_DOUBLE_EQ(m.H(1, 1), -1.0);
  // B_c = H B = [−τ²/2 − hτ, −τ] = [−0.375, −0.5].
  EXPECT_DOUBLE_EQ(m.Bc(0), -0.375);
  EXPECT_DOUBLE_EQ(m.Bc(1), -0.5);
  // x1 = s_pc − h v_c − d0 = 20 − 0.5·8 − 3 = 13; x2 = 10 − 8 = 2.
  const Eigen::Vector2d x = m.State(120.0, 10.0, 100.0, 8.0);
  EXPECT_DOUBLE_EQ(x(0), 13.0);
  EXPECT_DOUBLE_EQ(x(1), 2.0);
}

TEST(CarFollowingModel, TransitionMatchesTheTwoVehicles) {
  DynamicsConfig c;
  c.tau = 0.4;
  c.headway = 0.7;
  c.standstill_distance = 2.5;
  const CarFollowingModel m(c);
  const VehicleState p{50.0, 12.0}, cav{30.0, 9.0};
  const double a_p = -1.3, u = 0.8;
  const VehicleState p1 = StepVehicle(p, a_p, c.tau), c1 = StepVehicle(cav, u, c.tau);
  const Eigen::Vector2d x1 = m.State(p1.s, p1.v, c1.s, c1.v);
  const Eigen::Vector2d pred = m.Nominal(m.State(p.s, p.v, cav.s, cav.v), u, a_p);
  EXPECT_NEAR(x1(0), pred(0), 1e-12);
  EXPECT_NEAR(x1(1), pred(1), 1e-12);
  const Eigen::Vector2d w(0.1, -0.2);
  EXPECT_NEAR((m.Actual(m.State(p.s, p.v, cav.s, cav.v), u, a_p, w) - pred - w).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.RealisedDisturbance(m.State(p.s, p.v, cav.s, cav.v), u, a_p, x1)).norm(), 0.0, 1e-12);
}

TEST(Vehicle, DoubleIntegratorAndStopClamp) {
  // s' = s + τ v + τ²/2 a, v' = v + τ a.
  const VehicleState x = StepVehicle({10.0, 4.0}, 2.0, 0.5);
  EXPECT_DOUBLE_EQ(x.s, 10.0 + 2.0 + 0.25);
  EXPECT_DOUBLE_EQ(x.v, 5.0);
  // v = 1, a = −5, τ = 0.5 would reverse: the vehicle brakes at −2 and stops after 0.25 m.
  const double a = EffectiveAcceleration(1.0, -5.0, 0.5);
  EXPECT_DOUBLE_EQ(a, -2.0);
  const VehicleState y = StepVehicle({0.0, 1.0}, a, 0.5);
  EXPECT_DOUBLE_EQ(y.v, 0.0);
  EXPECT_DOUBLE_EQ(y.s, 0.25);
  EXPECT_DOUBLE_EQ(EffectiveAcceleration(1.0, -1.0, 0.5), -1.0);  // inactive
  EXPECT_DOUBLE_EQ(EffectiveAcceleration(0.0, -3.0, 0.5), 0.0);   // stays stopped
}

}  // namespace
}  // namespace ecodrive
