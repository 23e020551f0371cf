#pragma once
// Test helper: the car-following error dynamics simulated directly (own A, B_c, B from
// SPEC §2, not the world room), behind scripted leaders, with disturbances in W.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lib/safety/tube_monitor.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive::testing_sim {

/// Leader accelerations a_p(k) from phases (target acceleration, duration s), with the
/// leader's speed clamped at 0 (a vehicle never reverses).
inline std::vector<double> LeaderAccelerations(double v0, double tau, int steps,
                                               const std::vector<std::pair<double, double>>& phases,
                                               bool repeat) {
  std::vector<double> a;
  double v = v0;
  std::size_t p = 0;
  double left = phases.empty() ? 1e9 : phases[0].second;
  while (static_cast<int>(a.size()) < steps) {
    double acc = phases.empty() ? 0.0 : phases[p].first;
    if (v + tau * acc < 0) acc = -v / tau;
    a.push_back(acc);
    v += tau * acc;
    left -= tau;
    if (left <= 1e-9 && !phases.empty()) {
      p = repeat ? (p + 1) % phases.size() : std::min(p + 1, phases.size() - 1);
      left = phases[p].second;
    }
  }
  return a;
}

/// Cruise, hard braking at −3 m/s² to a stop, standstill, re-acceleration.
inline std::vector<double> HardBraking(double tau, int steps) {
  return LeaderAccelerations(15.0, tau, steps, {{0.0, 10}, {-3.0, 6}, {0.0, 10}, {2.0, 8}, {0.0, 1e9}}, false);
}
/// Repeated 0 → 8 m/s → 0 cycles.
inline std::vector<double> StopAndGo(double tau, int steps) {
  return LeaderAccelerations(6.0, tau, steps, {{-2.5, 4}, {0.0, 4}, {1.5, 5.5}, {0.0, 3}}, true);
}

enum class Disturbance { kRandom, kVertex, kWorstConstant };

inline Eigen::Vector2d DrawW(Disturbance d, double c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-c, c);
  std::bernoulli_distribution coin(0.5);
  switch (d) {
    case Disturbance::kRandom: return {U(rng), U(rng)};
    case Disturbance::kVertex: return {coin(rng) ? c : -c, coin(rng) ? c : -c};
    case Disturbance::kWorstConstant: return {-c, -c};  // always closing the gap
  }
  return Eigen::Vector2d::Zero();
}

struct RunStats {
  int steps = 0, certified = 0, fast = 0;
  double min_gap = 1e300;
};

/// One closed loop of `steps` steps; `rl` adds a random (adversarial) RL action each step.
inline RunStats RunLoop(const TubeMpc& mpc, const DynamicsConfig& dyn, const std::vector<double>& ap, double v_p0,
                 int steps, Disturbance dist, bool rl, std::uint64_t seed) {
  const TubeSets& s = mpc.sets();
  const int N = mpc.horizon();
  // Own matrices (SPEC §2), independent of the library's ErrorDynamics.
  const double tau = dyn.tau, h = dyn.headway, d0 = dyn.standstill_distance;
  Eigen::Matrix2d A;
  A << 1, tau, 0, 1;
  const Eigen::Vector2d B(0.5 * tau * tau, tau);
  const Eigen::Vector2d Bc(-0.5 * tau * tau - h * tau, -tau);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> UL(-3.0, 3.0);
  const double c = MpcConfig{}.disturbance_bound;
  TubeMpcState state;
  TubeMpcWorkspace ws;
  TubeMonitor monitor(s);
  // Start: gap 20 m, v_c = v_p(0) − 1.6416 (SPEC §7).
  double v_p = v_p0;
  double v_c = v_p - 1.6416;
  Eigen::Vector2d x(20.0 - h * v_c - d0, v_p - v_c);
  RunStats st;
  for (int k = 0; k < steps; ++k) {
    // The leader: the scripted acceleration, except that it never reverses — w2 acts on its
    // speed v_p = v_c + x2 (SPEC §3 noise enters the PV's state), so at a standstill it
    // creeps by at most c/τ to stay at v_p ≥ 0. Its current acceleration is predicted
    // exactly; later ones follow the script (the QP re-plans each step).
    Eigen::Vector2d w = testing_sim::DrawW(dist, c, rng);
    const double a_true = std::max(ap[k], -(v_p + w(1)) / tau);
    v_p += tau * a_true + w(1);
    CertifyRequest req;
    req.x = x;
    if (rl) req.u_rl = UL(rng); else req.u_rl.reset();
    req.predicted_ap.resize(N);
    for (int i = 0; i < N; ++i) req.predicted_ap(i) = k + i < static_cast<int>(ap.size()) ? ap[k + i] : 0.0;
    req.predicted_ap(0) = a_true;
    const CertifyResult r = mpc.Certify(req, state, ws);
    EXPECT_NE(r.status, CertificationStatus::kInfeasible) << "step " << k;
    EXPECT_NE(r.status, CertificationStatus::kInvalidInput) << "step " << k;
    if (r.status == CertificationStatus::kCertified) {
      ++st.certified;
      st.fast += r.fast_path;
      // The plan's own constraints hold exactly (no tolerance): the solver accepts only
      // points with G z ≤ h in floating point, backed off by a margin far above the rounding
      // of re-evaluating them here in another order.
      for (int i = 0; i < N; ++i) {
        EXPECT_LE(s.Xbar.MaxViolation(r.plan.xbar.row(i).transpose()), 0.0);
        EXPECT_LE(r.plan.ubar(i), s.Ubar(1));
        EXPECT_GE(r.plan.ubar(i), s.Ubar(0));
      }
      EXPECT_LE(s.Xf.MaxViolation(r.plan.xbar.row(N).transpose()), 0.0);
      EXPECT_LE(s.Z.MaxViolation(x - r.xbar0), 0.0);
      // Dynamics of the plan.
      for (int i = 0; i < N; ++i) {
        const Eigen::Vector2d nx = A * r.plan.xbar.row(i).transpose() + Bc * r.plan.ubar(i) + B * req.predicted_ap(i);
        EXPECT_LE((nx - r.plan.xbar.row(i + 1).transpose()).cwiseAbs().maxCoeff(), 1e-8);
      }
    }
    const double u = r.u_safe;
    EXPECT_LE(std::abs(u), 3.0 + 1e-12);
    const Eigen::Vector2d xn = A * x + Bc * u + B * a_true + w;
    const TubeMonitorStep m = monitor.Record(x, u, req.predicted_ap(0), xn);
    EXPECT_TRUE(m.inside);
    EXPECT_NEAR((m.w - w).cwiseAbs().maxCoeff(), 0.0, 1e-12);
    x = xn;
    v_c += tau * u;
    EXPECT_GE(x(0), -2.0 - 1e-9) << "x1 left X at step " << k;
    EXPECT_LE(std::abs(x(1)), 5.0 + 1e-9) << "x2 left X at step " << k;
    const double gap = x(0) + h * v_c + d0;
    st.min_gap = std::min(st.min_gap, gap);
    ++st.steps;
  }
  EXPECT_EQ(monitor.violations(), 0);
  return st;
}

}  // namespace ecodrive::testing_sim
