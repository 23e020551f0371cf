// The falsifier's profile families against hand calculations and against their bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lib/falsify/leader_families.h"

namespace ecodrive {
namespace {

LeaderBounds Bounds(double decel = 4.5, double accel = 2.5) {
  LeaderBounds b;
  b.decel_max = decel;
  b.accel_max = accel;
  b.speed_max = 35.0;
  b.hard_stop_speed_min = 20.0;
  b.tau = 0.5;
  b.duration = 30.0;
  return b;
}

TEST(LeaderFamilies, HardStopFromTopSpeedAtTheFullBound) {
  // θ = (1, 0, 1): from 35 m/s, no cruise, braking at 4.5 m/s² (2.25 m/s per step): 15 steps
  // reach 1.25 m/s, the 16th stops (−2.5 m/s², the clip at standstill), then it stands.
  const LeaderProfile p = MakeFamilyProfile("hard_stop", {1.0, 0.0, 1.0}, 0.0, Bounds());
  ASSERT_EQ(p.size(), 61);
  for (int k = 0; k <= 15; ++k) EXPECT_NEAR(p.Speed(k), 35.0 - 2.25 * k, 1e-12) << k;
  for (int k = 16; k < p.size(); ++k) EXPECT_EQ(p.Speed(k), 0.0) << k;
  EXPECT_NEAR(p.Accel(15), -2.5, 1e-12);
}

TEST(LeaderFamilies, HardStopCruisesThenBrakesAtHalfTheBound) {
  // θ = (0, 0.5, 0): 20 m/s, cruise round(7.5 s / τ) = 15 steps, then 2.25 m/s² (1.125 per step).
  const LeaderProfile p = MakeFamilyProfile("hard_stop", {0.0, 0.5, 0.0}, 0.0, Bounds());
  for (int k = 0; k <= 15; ++k) EXPECT_DOUBLE_EQ(p.Speed(k), 20.0) << k;
  EXPECT_NEAR(p.Speed(16), 18.875, 1e-12);
  EXPECT_NEAR(p.Speed(20), 20.0 - 5 * 1.125, 1e-12);
}

TEST(LeaderFamilies, StopAndGoPhasesByHand) {
  // Cycle 1: no cruise, brake at 4.5 from 9 m/s (4 steps to 0), stand round(1 s/τ) = 2 steps,
  // accelerate at 2.5 to 5 m/s (4 steps). Cycles 2, 3: cruise 10 s at 5 m/s, brake at
  // 0.3·4.5 = 1.35 m/s² ... (only the first 20 steps are checked).
  std::vector<double> theta(15, 0.0);
  theta[1] = 1.0;           // decel 4.5
  theta[2] = 0.2;           // stand 1 s
  theta[3] = 1.0;           // accel 2.5
  theta[4] = 5.0 / 35.0;    // to 5 m/s
  theta[5] = 1.0;           // cycle 2 cruises 10 s
  const LeaderProfile p = MakeFamilyProfile("stop_and_go", theta, 9.0, Bounds());
  const double expected[] = {9.0, 6.75, 4.5, 2.25, 0.0, 0.0, 0.0, 1.25, 2.5, 3.75, 5.0};
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(p.Speed(k), expected[k], 1e-12) << k;
  for (int k = 11; k <= 30; ++k) EXPECT_NEAR(p.Speed(k), 5.0, 1e-12) << k;
}

TEST(LeaderFamilies, OscillationTracksASlowSine) {
  // Mean 17.5 m/s, amplitude 1 m/s, period 30 s, phase 0: the largest slope 2π/30 ≈ 0.21 m/s²
  // is inside the bounds, so the speed is the sine itself.
  const LeaderProfile p = MakeFamilyProfile("oscillation", {0.5, 1.0 / 15.0, 1.0, 0.0}, 0.0, Bounds());
  for (int k = 0; k < p.size(); ++k)
    EXPECT_NEAR(p.Speed(k), 17.5 + std::sin(2.0 * M_PI * 0.5 * k / 30.0), 1e-9) << k;
}

TEST(LeaderFamilies, OscillationBeyondTheBoundsIsClipped) {
  // Amplitude 15 m/s, period 2 s: the sine asks for ~47 m/s²; the profile brakes at exactly
  // 4.5 and accelerates at exactly 2.5 at its extremes.
  const LeaderProfile p = MakeFamilyProfile("oscillation", {0.5, 1.0, 0.0, 0.25}, 0.0, Bounds());
  double lo = 0.0, hi = 0.0;
  for (double a : p.accel) {
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  EXPECT_NEAR(lo, -4.5, 1e-9);
  EXPECT_NEAR(hi, 2.5, 1e-9);
}

TEST(LeaderFamilies, RandomPiecewiseSegmentsByHand) {
  // Segment 1: a = −4.5 + 7·0.5 = −1 m/s² for 0.5 + 7.5·0.2 = 2 s (4 steps); every other
  // segment a = 0 (θ = 4.5/7).
  std::vector<double> theta(24, 0.0);
  for (int j = 0; j < 12; ++j) theta[2 * j] = 4.5 / 7.0;
  theta[0] = 0.5;
  theta[1] = 0.2;
  const LeaderProfile p = MakeFamilyProfile("random_piecewise", theta, 10.0, Bounds());
  const double expected[] = {10.0, 9.5, 9.0, 8.5, 8.0};
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(p.Speed(k), expected[k], 1e-12) << k;
  for (int k = 5; k < p.size(); ++k) EXPECT_NEAR(p.Speed(k), 8.0, 1e-12) << k;
}

TEST(LeaderFamilies, EveryFamilyStaysInsideItsBoundsExactly) {
  // 400 random θ per family and two bound pairs: every acceleration of the profile (as the
  // world computes it, (v(k+1) − v(k))/τ) and every speed inside the bounds, no tolerance.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& bounds : {Bounds(4.5, 2.5), Bounds(5.0, 1.0)}) {
    for (const char* family : {"stop_and_go", "oscillation", "hard_stop", "random_piecewise"}) {
      double lo = 0.0, hi = 0.0;
      for (int i = 0; i < 400; ++i) {
        std::vector<double> theta(static_cast<std::size_t>(FamilyParameterCount(family)));
        for (double& t : theta) t = u(rng);
        const LeaderProfile p = MakeFamilyProfile(family, theta, 35.0 * u(rng), bounds);
        ASSERT_EQ(p.size(), 61);
        for (int k = 0; k < p.size(); ++k) {
          ASSERT_GE(p.Speed(k), 0.0) << family;
          ASSERT_LE(p.Speed(k), 35.0) << family;
          ASSERT_GE(p.Accel(k), -bounds.decel_max) << family << " k " << k;
          ASSERT_LE(p.Accel(k), bounds.accel_max) << family << " k " << k;
          lo = std::min(lo, p.Accel(k));
          hi = std::max(hi, p.Accel(k));
        }
        if (std::string(family) == "hard_stop") {
          ASSERT_GE(p.Speed(0), 20.0);
        }
      }
      // The search reaches (nearly) the bounds themselves, not only their inside.
      EXPECT_LT(lo, -bounds.decel_max + 0.05) << family;
      if (std::string(family) != "hard_stop") {
        EXPECT_GT(hi, bounds.accel_max - 0.05) << family;
      }
    }
  }
}

TEST(LeaderFamilies, BadInputIsRefused) {
  EXPECT_THROW(FamilyParameterCount("cut_in"), std::invalid_argument);
  EXPECT_THROW(MakeFamilyProfile("hard_stop", {0.5}, 0.0, Bounds()), std::invalid_argument);
}

}  // namespace
}  // namespace ecodrive
