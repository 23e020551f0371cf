#include <gtest/gtest.h>

#include <cmath>

#include "lib/world/energy.h"
#include "lib/world/idm.h"
#include "lib/world/reward.h"

namespace ecodrive {
namespace {

TEST(EnergyModel, PolynomialByHand) {
  const EnergyModel m;
  EXPECT_NEAR(m.Power(0.0, 0.0), 110.3, 1e-9);
  // v = 10, a = 1: (110.3 + 4229 − 2.79 + 355.7) + (1213 + 24840 + 137.4) + (2911 + 251.9).
  EXPECT_NEAR(m.Power(10.0, 1.0), 4692.21 + 26190.4 + 3162.9, 1e-6);
  // v = 5, a = −2: 2268.565 − 2·13667.35 + 4·3036.95 (regeneration: negative).
  EXPECT_NEAR(m.Power(5.0, -2.0), 2268.565 - 27334.7 + 12147.8, 1e-6);
  EnergyConfig c;
  c.p31 = 2.0;
  c.p22 = -1.0;
  // Extra terms 2 v³ a − v² a² at v = 2, a = 3: 48 − 36.
  EXPECT_NEAR(EnergyModel(c).Power(2.0, 3.0) - m.Power(2.0, 3.0), 12.0, 1e-9);
}

TEST(EnergyModel, KineticEnergyByHandAndAsTheIntegralOfTheAccelerationTerms) {
  const EnergyModel m;
  // v = 10: 1213·10 + 2484·100/2 + 1.374·1000/3.
  EXPECT_NEAR(m.KineticEnergy(10.0), 12130.0 + 124200.0 + 458.0, 1e-9);
  EXPECT_EQ(m.KineticEnergy(0.0), 0.0);
  EnergyConfig c;
  c.p31 = 2.0;
  EXPECT_NEAR(EnergyModel(c).KineticEnergy(2.0) - m.KineticEnergy(2.0), 2.0 * 16.0 / 4.0, 1e-9);
  // Only the terms linear in a: E of a fine acceleration 5 → 15 m/s (and back) is the change of K.
  EnergyConfig linear;
  linear.p00 = linear.p10 = linear.p20 = linear.p30 = linear.p02 = linear.p12 = linear.p22 = linear.p32 = 0.0;
  linear.p31 = 0.5;
  const EnergyModel lm(linear);
  for (double a : {1.0, -1.0}) {
    const double tau = 1e-4, v0 = a > 0 ? 5.0 : 15.0;
    double e = 0.0, v = v0;
    for (int k = 0; k < 100000; ++k, v += a * tau) e += lm.Power(v + 0.5 * a * tau, a) * tau;  // midpoint rule
    EXPECT_NEAR(e, lm.KineticEnergy(v0 + 10.0 * a) - lm.KineticEnergy(v0), 1e-6 * std::abs(e)) << a;
  }
}

TEST(EnergyAccount, KilojoulePerKilometre) {
  EnergyAccount acc;
  EXPECT_TRUE(std::isnan(acc.KjPerKm()));
  acc.Add(2000.0, 0.5, 5.0);   // 1000 J over 5 m
  acc.Add(-400.0, 0.5, 5.0);   // −200 J regenerated
  EXPECT_DOUBLE_EQ(acc.energy_J, 800.0);
  EXPECT_DOUBLE_EQ(acc.KjPerKm(), 80.0);  // 800 J / 10 m = 80 J/m = 80 kJ/km
}

TEST(Idm, EquilibriumGapClosedForm) {
  const IdmModel idm;  // a0 = 4, δ = 4, v_d = 25, s0 = 2, b0 = 5
  // s_e = (s0 + T v)/√(1 − (v/v_d)^4) = 14/√(1 − 0.0256) at v = 10, T = 1.2.
  const double s_e = 14.0 / std::sqrt(0.9744);
  EXPECT_NEAR(idm.EquilibriumGap(1.2, 10.0), s_e, 1e-12);
  EXPECT_NEAR(idm.Acceleration(1.2, 10.0, s_e, 0.0), 0.0, 1e-12);
  EXPECT_GT(idm.Acceleration(1.2, 10.0, s_e + 1.0, 0.0), 0.0);
  EXPECT_LT(idm.Acceleration(1.2, 10.0, s_e - 1.0, 0.0), 0.0);
}

TEST(Idm, HandValuesClippingAndGuard) {
  const IdmModel idm;
  // v = 10, s = 30, Δv = 2: s* = 2 + 12 + 20/(2√20) = 14 + √5; a = 4(1 − 0.0256 − (s*/30)²).
  const double s_star = 14.0 + std::sqrt(5.0);
  EXPECT_NEAR(idm.Acceleration(1.2, 10.0, 30.0, 2.0), 4.0 * (1.0 - 0.0256 - std::pow(s_star / 30.0, 2)), 1e-12);
  // Leader pulling away fast: T v + vΔv/(2√(a0b0)) < 0 → s* = s0.
  EXPECT_NEAR(idm.Acceleration(1.0, 10.0, 20.0, -10.0), 4.0 * (1.0 - 0.0256 - 0.01), 1e-12);
  // Free road from standstill: a → a0.
  EXPECT_NEAR(idm.Acceleration(1.0, 0.0, 1e9, 0.0), 4.0, 1e-9);
  // Guard: s ≤ 0 is evaluated at gap_guard (finite, strongly negative).
  const double at_guard = idm.Acceleration(1.0, 5.0, 0.1, 0.0);
  EXPECT_DOUBLE_EQ(idm.Acceleration(1.0, 5.0, -3.0, 0.0), at_guard);
  EXPECT_TRUE(std::isfinite(at_guard));
  EXPECT_LT(at_guard, -1000.0);
}

TEST(Reward, EnergyTermClips) {
  EXPECT_DOUBLE_EQ(EnergyReward(1.0 / 30000.0, 12000.0, 0.5), -0.2);
  EXPECT_DOUBLE_EQ(EnergyReward(1.0 / 30000.0, 1e6, 0.5), -1.0);
  EXPECT_DOUBLE_EQ(EnergyReward(1.0 / 30000.0, -1e6, 0.5), 1.0);
  // A wider clip: 180 kW for 0.5 s at α = 1/30000 is −3 exactly; beyond the clip it saturates.
  EXPECT_DOUBLE_EQ(EnergyReward(1.0 / 30000.0, 180000.0, 0.5, 10.0), -3.0);
  EXPECT_DOUBLE_EQ(EnergyReward(1.0 / 30000.0, -1e6, 0.5, 10.0), 10.0);
  EXPECT_DOUBLE_EQ(EnergyReward(1.0 / 30000.0, 12000.0, 0.5, 10.0), -0.2);
}

TEST(Reward, EfficiencyBranches) {
  const RewardConfig c;  // α_t = 1/25, TG threshold 2.5 s
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 30.0, 10.0), -30.0 / 25.0);  // TG = 3 ≥ 2.5
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 25.0, 10.0), -1.0);          // TG = 2.5 exactly
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 20.0, 10.0), 0.0);           // TG = 2
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 5.0, 0.0), -0.2);            // stopped: TG = ∞
}

TEST(Reward, EfficiencyHingeIsTheGapBeyondTheReferenceGap) {
  RewardConfig c;
  c.efficiency = EfficiencyTerm::kHinge;
  c.alpha_t = 1.0 / 50.0;
  c.time_gap_threshold = 1.2;
  c.hinge_standstill_gap = 3.0;
  // Reference gap at 10 m/s: 3 + 1.2 * 10 = 15 m.
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 20.0, 10.0), -5.0 / 50.0);  // 5 m beyond it
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 15.0, 10.0), 0.0);          // at it
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 8.0, 10.0), 0.0);           // closer: no term
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 7.0, 0.0), -4.0 / 50.0);    // stopped: 4 m beyond 3 m
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 7.0, -0.5), -4.0 / 50.0);   // a negative speed counts as 0
  // Continuous at the reference gap, unlike the cliff: 1 mm beyond costs α_t · 1 mm.
  EXPECT_NEAR(EfficiencyReward(c, 15.001, 10.0), -0.001 / 50.0, 1e-15);
  // The quadratic term: 5 m beyond at α_t2 = 0.002 adds 0.002 · 25.
  c.alpha_t2 = 0.002;
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 20.0, 10.0), -5.0 / 50.0 - 0.05);
  EXPECT_DOUBLE_EQ(EfficiencyReward(c, 14.0, 10.0), 0.0);
}

TEST(Reward, SafetyBranchesAndTtcNearZero) {
  const RewardConfig c;  // threshold 4 s, floor 0.01 s
  EXPECT_DOUBLE_EQ(SafetyReward(c, 10.0, 10.0, 8.0), 0.0);            // opening
  EXPECT_DOUBLE_EQ(SafetyReward(c, 10.0, 8.0, 8.0), 0.0);             // equal speeds
  EXPECT_DOUBLE_EQ(SafetyReward(c, 10.0, 8.0, 10.0), 0.0);  // TTC = 5 > 4
  EXPECT_NEAR(SafetyReward(c, 4.0, 8.0, 10.0), std::log(0.5), 1e-12);  // TTC = 2
  EXPECT_NEAR(SafetyReward(c, 8.0, 8.0, 10.0), 0.0, 1e-12);            // TTC = 4: log 1
  // TTC → 0: clamped at the floor, finite.
  EXPECT_NEAR(SafetyReward(c, 1e-9, 8.0, 10.0), std::log(0.01 / 4.0), 1e-12);
  EXPECT_NEAR(SafetyReward(c, 0.0, 8.0, 10.0), std::log(0.01 / 4.0), 1e-12);
  EXPECT_NEAR(SafetyReward(c, -1.0, 10.0, 8.0), std::log(0.01 / 4.0), 1e-12);  // collided
  EXPECT_DOUBLE_EQ(TimeToCollision(c, 4.0, 8.0, 10.0), 2.0);
}

TEST(Reward, TermsSum) {
  RewardTerms t{-0.1, -0.2, -0.3, -0.4};
  EXPECT_DOUBLE_EQ(t.Total(), -1.0);
}

}  // namespace
}  // namespace ecodrive
