#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "lib/world/idm.h"
#include "lib/world/random.h"
#include "lib/world/time_headway_estimator.h"
#include "lib/world/vehicle.h"

namespace ecodrive {
namespace {

struct Sample {
  double v, gap, v_lead, v_next;
};

// A follower driven by the IDM (time headway T(k)) behind a leader with a wavy speed;
// noise_bound > 0 multiplies the IDM acceleration by (1 + Δ), Δ ~ N(0, 0.1²) truncated.
std::vector<Sample> FollowerData(int n, double T_first, double T_second, double noise_bound, unsigned seed,
                                 double v_lead0 = 12.0, double v_follower0 = 11.0, double gap0 = 30.0) {
  const IdmModel idm;
  const double tau = 0.5;
  std::mt19937_64 rng(seed);
  VehicleState lead{gap0, v_lead0}, f{0.0, v_follower0};
  std::vector<Sample> out;
  for (int k = 0; k < n; ++k) {
    const double T = k < n / 2 ? T_first : T_second;
    const double a_lead = 1.2 * std::cos(0.07 * k) + 0.5 * std::sin(0.23 * k);
    const double factor = noise_bound > 0.0 ? 1.0 + TruncatedNormal(rng, 0.1, noise_bound) : 1.0;
    const double a = EffectiveAcceleration(f.v, factor * idm.Acceleration(T, f.v, lead.s - f.s, f.v - lead.v), tau);
    const VehicleState f1 = StepVehicle(f, a, tau);
    out.push_back({f.v, lead.s - f.s, lead.v, f1.v});
    f = f1;
    lead = StepVehicle(lead, EffectiveAcceleration(lead.v, a_lead, tau), tau);
  }
  return out;
}

// Brute force: argmin over a fine grid of Σ (a_obs − f_IDM(T))² with the full IDM.
double GridLeastSquares(const std::vector<Sample>& data, double lo, double hi) {
  const IdmModel idm;
  double best_T = lo, best = INFINITY;
  for (double T = lo; T <= hi + 1e-12; T += 1e-4) {
    double sum = 0.0;
    for (const auto& s : data) {
      const double r = (s.v_next - s.v) / 0.5 - idm.Acceleration(T, s.v, s.gap, s.v - s.v_lead);
      sum += r * r;
    }
    if (sum < best) { best = sum; best_T = T; }
  }
  return best_T;
}

double Estimate(const std::vector<Sample>& data, const EstimatorConfig& config) {
  const TimeHeadwayEstimator est(config, IdmConfig(), 0.5);
  TimeHeadwayEstimatorState st;
  est.Reset(&st);
  for (const auto& s : data) est.Update(&st, s.v, s.gap, s.v_lead, s.v_next);
  return st.estimate;
}

TEST(TimeHeadwayEstimator, RecoversKnownTFromNoiseFreeIdmData) {
  for (double T : {0.7, 1.2, 1.9, 2.8}) {
    EXPECT_NEAR(Estimate(FollowerData(300, T, T, 0.0, 1), EstimatorConfig()), T, 1e-6) << T;
  }
}

TEST(TimeHeadwayEstimator, StaysCloseUnderHdvNoiseAndMatchesGridReference) {
  for (double T : {0.8, 1.5, 2.5}) {
    const auto data = FollowerData(300, T, T, 0.05, 5);
    const double estimate = Estimate(data, EstimatorConfig());
    EXPECT_NEAR(estimate, T, 0.1) << T;
    EXPECT_NEAR(estimate, GridLeastSquares(data, 0.5, 3.0), 2e-4) << T;
  }
}

TEST(TimeHeadwayEstimator, ClippedSamplesOfAFastLeaderStayConsistentWithGridReference) {
  // The leader starts 14 m/s faster: T v + v Δv / (2√(a0 b0)) < 0, i.e. the max(0, ·) of s*
  // is active, for T below T_c = 14 / 8.94 ≈ 1.57 s in the first samples.
  for (double T : {0.9, 2.2}) {
    const auto data = FollowerData(120, T, T, 0.0, 1, 20.0, 6.0, 60.0);
    int clipped = 0;
    for (const auto& s : data) clipped += (s.v_lead - s.v) * IdmModel().inv_2sqrt_ab() > 0.5;
    EXPECT_GT(clipped, 3);
    const double estimate = Estimate(data, EstimatorConfig());
    EXPECT_NEAR(estimate, T, 1e-6) << T;
    EXPECT_NEAR(estimate, GridLeastSquares(data, 0.5, 3.0), 2e-4) << T;
  }
}

TEST(TimeHeadwayEstimator, BoundsInitialValueAndMinSamples) {
  EstimatorConfig c;  // [0.5, 3], T̂0 = 1, min_samples = 3
  EXPECT_DOUBLE_EQ(Estimate(FollowerData(200, 4.0, 4.0, 0.0, 1), c), 3.0);
  EXPECT_DOUBLE_EQ(Estimate(FollowerData(200, 0.3, 0.3, 0.0, 1), c), 0.5);
  EXPECT_DOUBLE_EQ(Estimate(FollowerData(2, 2.0, 2.0, 0.0, 1), c), 1.0);
  EXPECT_NEAR(Estimate(FollowerData(6, 2.0, 2.0, 0.0, 1), c), 2.0, 1e-6);
}

TEST(TimeHeadwayEstimator, FiniteWindowForgetsOldSamples) {
  const auto data = FollowerData(400, 1.0, 2.0, 0.0, 1);  // T changes at k = 200
  EstimatorConfig windowed;
  windowed.window = 60;
  EXPECT_NEAR(Estimate(data, windowed), 2.0, 1e-6);
  const double whole = Estimate(data, EstimatorConfig());
  EXPECT_GT(whole, 1.05);
  EXPECT_LT(whole, 1.95);
}

TEST(TimeHeadwayEstimator, SaveLoadRoundTrip) {
  EstimatorConfig c;
  c.window = 10;
  const TimeHeadwayEstimator est(c, IdmConfig(), 0.5);
  TimeHeadwayEstimatorState a, b;
  est.Reset(&a);
  const auto data = FollowerData(50, 1.3, 1.3, 0.05, 2);
  for (int i = 0; i < 25; ++i) est.Update(&a, data[i].v, data[i].gap, data[i].v_lead, data[i].v_next);
  std::stringstream s;
  a.Save(s);
  b.Load(s);
  for (int i = 25; i < 50; ++i) {
    est.Update(&a, data[i].v, data[i].gap, data[i].v_lead, data[i].v_next);
    est.Update(&b, data[i].v, data[i].gap, data[i].v_lead, data[i].v_next);
  }
  EXPECT_EQ(a.estimate, b.estimate);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(a.q[j], b.q[j]);
}

TEST(RealCubicRoots, ThreeOneAndDegenerate) {
  double r[3];
  ASSERT_EQ(RealCubicRoots(1.0, -6.0, 11.0, -6.0, r), 3);  // (x−1)(x−2)(x−3)
  std::sort(r, r + 3);
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  EXPECT_NEAR(r[1], 2.0, 1e-12);
  EXPECT_NEAR(r[2], 3.0, 1e-12);
  ASSERT_EQ(RealCubicRoots(2.0, 0.0, 2.0, -4.0, r), 1);  // 2(x − 1)(x² + x + 2)
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  ASSERT_EQ(RealCubicRoots(0.0, 1.0, -3.0, 2.0, r), 2);  // (x−1)(x−2)
  std::sort(r, r + 2);
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  EXPECT_NEAR(r[1], 2.0, 1e-12);
  ASSERT_EQ(RealCubicRoots(0.0, 0.0, 2.0, -1.0, r), 1);
  EXPECT_NEAR(r[0], 0.5, 1e-15);
}

}  // namespace
}  // namespace ecodrive
