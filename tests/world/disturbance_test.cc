#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lib/world/car_following.h"
#include "lib/world/disturbance.h"
#include "lib/world/leader_loaders.h"
#include "lib/world/random.h"
#include "lib/world/vec_world.h"

namespace ecodrive {
namespace {

// Variance of N(0, σ²) truncated to [−b, b]: σ²(1 − 2βφ(β)/(2Φ(β) − 1)), β = b/σ.
double TruncatedVariance(double sigma, double b) {
  const double beta = b / sigma;
  const double phi = std::exp(-0.5 * beta * beta) / std::sqrt(2.0 * M_PI);
  const double mass = std::erf(beta / std::sqrt(2.0));
  return sigma * sigma * (1.0 - 2.0 * beta * phi / mass);
}

TEST(TruncatedNormal, BoundsAndMomentsBothProposals) {
  std::mt19937_64 rng(7);
  for (const auto& [sigma, bound] : {std::pair{0.1, 0.2}, std::pair{0.1, 0.05}}) {
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double x = TruncatedNormal(rng, sigma, bound);
      ASSERT_LE(std::abs(x), bound);
      sum += x;
      sum2 += x * x;
    }
    const double var = TruncatedVariance(sigma, bound);
    EXPECT_NEAR(sum / n, 0.0, 4.0 * std::sqrt(var / n));
    EXPECT_NEAR(sum2 / n, var, 0.02 * var) << "sigma " << sigma << " bound " << bound;
  }
  EXPECT_EQ(TruncatedNormal(rng, 0.0, 0.2), 0.0);
}

TEST(Disturbance, WorstCaseVertexEnumerationWithinCw) {
  const DisturbanceConfig d;
  const CarFollowingModel m;
  // w = A Δ_p + B (a_p − ā_p): the box of (Δs, Δv, δ) has 8 vertices; |w| is maximised there.
  double w1 = 0.0, w2 = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2d delta((i & 1 ? 1 : -1) * d.measurement_bound_s, (i & 2 ? 1 : -1) * d.measurement_bound_v);
    const double err = (i & 4 ? 1 : -1) * d.prediction_bound;
    const Eigen::Vector2d w = m.A * delta + m.B * err;
    w1 = std::max(w1, std::abs(w(0)));
    w2 = std::max(w2, std::abs(w(1)));
  }
  // Hand values: 0.1 + 0.5·0.2 + 0.125·0.2 = 0.225 and 0.2 + 0.5·0.2 = 0.3.
  EXPECT_NEAR(w1, 0.225, 1e-12);
  EXPECT_NEAR(w2, 0.3, 1e-12);
  const Eigen::Vector2d bound = DisturbanceBound(d, 0.5);
  EXPECT_NEAR(bound(0), w1, 1e-12);
  EXPECT_NEAR(bound(1), w2, 1e-12);
  EXPECT_LE(w1, 0.3 + 1e-12);
  EXPECT_LE(w2, 0.3 + 1e-12);
}

TEST(Disturbance, RealisedWOfTheSimulatorWithinBound) {
  WorldConfig c;
  c.disturbance.predictor = PvPredictor::kNoisyTruth;  // the bound is the paper preview's (SPEC §3)
  c.leader.synthetic.stop_probability = 0.0;  // the stop clamp is the documented exception
  c.leader.synthetic.initial_speed = 12.0;
  auto pool = std::make_shared<LeaderPool>(LoadLeaderPool(c.leader, "", c.dynamics.tau, 3));
  WorldOptions o;
  o.num_envs = 4;
  o.seed = 11;
  VecWorld world(c, pool, o);
  const Eigen::Vector2d bound = DisturbanceBound(c.disturbance, c.dynamics.tau);
  StepBatch batch;
  std::vector<double> u(4), pred(4);
  double max_w1 = 0.0, max_w2 = 0.0;
  int samples = 0;
  for (int step = 0; step < 1500; ++step) {
    for (int e = 0; e < 4; ++e) {
      world.PredictLeaderAcceleration(e, 1, &pred[static_cast<std::size_t>(e)]);
      // A stabilising linear feedback keeps the CAV moving (no stop clamp).
      const Eigen::Vector2d x = world.CarFollowingState(e);
      u[static_cast<std::size_t>(e)] = 0.6406 * x(0) + 1.0192 * x(1);
    }
    const std::vector<PhysicalState> before = {world.State(0), world.State(1), world.State(2), world.State(3)};
    world.Step(u.data(), &batch);
    for (int e = 0; e < 4; ++e) {
      const StepInfo& info = batch.info[static_cast<std::size_t>(e)];
      if (before[static_cast<std::size_t>(e)].v_p < 0.5 || before[static_cast<std::size_t>(e)].v_c < 3.0) continue;
      const Eigen::Vector2d w = world.model().RealisedDisturbance(info.x_before, info.u_applied,
                                                                 pred[static_cast<std::size_t>(e)], info.x_after);
      max_w1 = std::max(max_w1, std::abs(w(0)));
      max_w2 = std::max(max_w2, std::abs(w(1)));
      ++samples;
    }
  }
  EXPECT_GT(samples, 4000);
  EXPECT_LE(max_w1, bound(0) + 1e-9);
  EXPECT_LE(max_w2, bound(1) + 1e-9);
  EXPECT_LE(std::max(max_w1, max_w2), 0.3 + 1e-9);
  EXPECT_GT(max_w2, 0.6 * bound(1));  // the noise is really there
}

TEST(Disturbance, PredictorsAndDeterminism) {
  const LeaderProfile p = LeaderProfile::FromSpeeds(1, "t", 0.5, {10.0, 11.0, 11.5, 11.5});
  DisturbanceConfig d;
  d.predictor = PvPredictor::kNoisyTruth;
  double a[6], b[6];
  PredictPvAcceleration(p, 0, 6, d, 42, a);
  PredictPvAcceleration(p, 0, 6, d, 42, b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a[i], b[i]);
  EXPECT_NEAR(a[0], 2.0, 0.2 + 1e-12);
  EXPECT_NEAR(a[1], 1.0, 0.2 + 1e-12);
  EXPECT_NEAR(a[2], 0.0, 0.2 + 1e-12);
  EXPECT_EQ(a[3], 0.0);  // beyond the end: 0
  EXPECT_EQ(a[5], 0.0);
  d.predictor = PvPredictor::kTruth;
  PredictPvAcceleration(p, 1, 3, d, 42, a);
  EXPECT_DOUBLE_EQ(a[0], 1.0);
  EXPECT_DOUBLE_EQ(a[1], 0.0);
  d.predictor = PvPredictor::kConstantAccel;
  PredictPvAcceleration(p, 0, 4, d, 42, a);
  EXPECT_DOUBLE_EQ(a[0], 2.0);
  EXPECT_DOUBLE_EQ(a[2], 2.0);
  EXPECT_DOUBLE_EQ(a[3], 0.0);
  d.predictor = PvPredictor::kConstantSpeed;
  PredictPvAcceleration(p, 0, 2, d, 42, a);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
}

TEST(Disturbance, PvTransitionAsThePaperWritesIt) {
  // x_p(k+1) = A (x_p + Δ_p) + B a_p: s' = s + Δs + τ (v + Δv) + τ²/2 a, v' = v + Δv + τ a.
  const VehicleState x = StepPv({100.0, 10.0}, 1.0, PvNoise{0.05, -0.1}, 0.5);
  EXPECT_DOUBLE_EQ(x.s, 100.05 + 0.5 * 9.9 + 0.125);
  EXPECT_DOUBLE_EQ(x.v, 9.9 + 0.5);
  const VehicleState stop = StepPv({0.0, 0.1}, -3.0, PvNoise{0.0, -0.2}, 0.5);
  EXPECT_DOUBLE_EQ(stop.v, 0.0);
  EXPECT_DOUBLE_EQ(stop.s, 0.0);
}

}  // namespace
}  // namespace ecodrive
