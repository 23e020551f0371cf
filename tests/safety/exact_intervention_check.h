#pragma once
// Test helper: the exact minimal intervention checked against an independent LP on random
// states. The LP finds the range of applied inputs u_s = ū₀ − K x̄₀ + K x over the feasible
// plans with Ipopt on the sparse (uncondensed) form, with a zero Hessian: a different code
// path and derivation from the condensed QP and its dual active set.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "lib/safety/ipopt_qp_solver.h"
#include "lib/safety/tube_mpc.h"
#include "lib/safety/tube_qp.h"

namespace ecodrive::testing_exact {

/// The filter of these checks: minimal intervention in the default formulation without the
/// applied-input upper row (its rows on ū₀: the stage-0 input bounds, the stage-1 state rows
/// and the stop row). With the brake-savable row, states it leaves only the brake input brake
/// without a QP, which is not what this checks.
inline MpcConfig FilterConfig(int horizon) {
  MpcConfig c;
  c.objective = "min_intervention";
  c.horizon = horizon;
  c.brake_savable = false;
  c.respect_speed_limit = false;
  return c;
}

/// [lo, hi]: the applied inputs of the feasible plans (feasible = false: no plan).
struct AppliedInputRange {
  bool feasible = false;
  double lo = 0.0, hi = 0.0;
};

/// min / max of u_s over the sparse form's constraints (SparseTubeQp: dynamics as equality
/// rows, X̄, X_f, tube, stop and savable rows, Ū as bounds), by Ipopt with H = 0.
class AppliedInputLp {
 public:
  explicit AppliedInputLp(const TubeMpc& mpc)
      : mpc_(mpc),
        sparse_(BuildSparseTubeQp(mpc.sets(), mpc.horizon(), RlObjective(mpc.config()),
                                  AppliedInputRows{mpc.config().stop_aware, mpc.config().brake_savable})),
        solver_(LpOptions()) {}

  /// ap: the previews the QP uses; v_c the CAV speed; u_sav the savable row's bound.
  AppliedInputRange Range(const Eigen::Vector2d& x, const Eigen::VectorXd& ap, double v_c, double u_sav) {
    const int N = mpc_.horizon();
    const Eigen::RowVector2d K = mpc_.K();
    const double tau = mpc_.dynamics().tau;
    upper_ = sparse_.g_upper0;
    lower_ = Eigen::VectorXd::Constant(sparse_.m, -std::numeric_limits<double>::infinity());
    for (int i = 0; i < N; ++i) {  // x̄_{i+1} − A x̄_i − B_c ū_i = B ā_i
      upper_.segment<2>(2 * i) = mpc_.sets().dynamics.B * ap(i);
      lower_.segment<2>(2 * i) = upper_.segment<2>(2 * i);
    }
    // The tube row x ∈ x̄_0 ⊕ Z: F_Z(x − x̄_0) ≤ g_Z, i.e. −F_Z x̄_0 ≤ g_Z − F_Z x.
    upper_.segment(sparse_.tube_offset, sparse_.tube_A.rows()) -= sparse_.tube_A * x;
    // u_s = ū_0 + K(x − x̄_0) ≥ −v_c/τ and ≤ u_sav.
    if (sparse_.stop_row >= 0) upper_(sparse_.stop_row) = v_c / tau + K.dot(x);
    if (sparse_.savable_row >= 0) upper_(sparse_.savable_row) = u_sav - K.dot(x);
    // Objective ±(ū_0 − K x̄_0) on y = [x̄_0 … x̄_N, ū_0 … ū_{N−1}].
    const int u0 = 2 * (N + 1);
    AppliedInputRange r;
    double extreme[2];
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;  // min, then max
      f_ = Eigen::VectorXd::Zero(sparse_.n);
      f_.head<2>() = -sign * K.transpose();
      f_(u0) = sign;
      SparseQp lp;
      lp.n = sparse_.n;
      lp.m = sparse_.m;
      lp.H_lower = &no_hessian_;
      lp.G = &sparse_.G;
      lp.f = &f_;
      lp.g_lower = &lower_;
      lp.g_upper = &upper_;
      lp.lb = &sparse_.lb;
      lp.ub = &sparse_.ub;
      const IpoptQpResult res = solver_.Solve(lp, nullptr);
      if (res.outcome != IpoptQpResult::Outcome::kSolved) return r;
      extreme[side] = res.y(u0) - K.dot(res.y.head<2>()) + K.dot(x);
    }
    r.feasible = true;
    r.lo = extreme[0];
    r.hi = extreme[1];
    return r;
  }

 private:
  static IpoptConfig LpOptions() {
    IpoptConfig c;
    c.tol = 1e-10;
    c.max_iter = 1000;
    c.max_cpu_time = 1e4;
    c.warm_start = false;
    return c;
  }
  const TubeMpc& mpc_;
  SparseTubeQp sparse_;
  IpoptQpSolver solver_;
  std::vector<Eigen::Triplet<double>> no_hessian_;
  Eigen::VectorXd f_, lower_, upper_;
};

/// The previews the QP uses for a fresh state (README, A4): the standstill clip
/// ā_p(i) ≥ −v̂_p(i)/τ along the predicted leader speeds from v_p = v_c + x2.
inline Eigen::VectorXd StandstillClipped(Eigen::VectorXd ap, double v_p, double tau) {
  double v = std::max(0.0, v_p);
  for (int i = 0; i < ap.size(); ++i) {
    ap(i) = std::max(ap(i), -v / tau);
    v = std::max(0.0, v + tau * ap(i));
  }
  return ap;
}

/// Whether row r of the condensed QP involves ū₀ directly: the stage-0 input bounds, the
/// stage-1 state rows, the stop and savable rows.
inline bool RowOnFirstInput(const CondensedQp& qp, int r) {
  switch (qp.row_kind[r]) {
    case QpRowKind::kInput: return qp.row_stage[r] == 0;
    case QpRowKind::kState: return qp.row_stage[r] == 1;
    case QpRowKind::kStop:
    case QpRowKind::kSavable: return true;
    default: return false;
  }
}

struct ExactCheckCounts {
  int states = 0;             ///< states with u_L inside [lo + 1e-6, hi − 1e-6]
  int first_input_row = 0;    ///< … whose weighted QP optimum has a row on ū₀ active (λ > 0)
  int weighted_missed = 0;    ///< … whose weighted QP optimum applies u₁ with |u₁ − u_L| > 1e-9
  double max_error = 0.0;     ///< max |u_s − u_L|
  int outside = 0;            ///< states with u_L outside [lo, hi] (in U)
  double max_outside_error = 0.0;  ///< max |u_s − (the end of [lo, hi] closest to u_L)|
};

/// Random states x ∈ X̄ ⊕ Z, speeds and previews; `certifiable` of them with u_L inside the
/// LP's range (half of them within 2 % of its ends), `outside` with u_L beyond it.
inline ExactCheckCounts RunExactCheck(const TubeMpc& mpc, int certifiable, int outside, unsigned seed) {
  const int N = mpc.horizon();
  const double tau = mpc.dynamics().tau;
  const TubeSets& sets = mpc.sets();
  const CondensedQp& qp = mpc.qp(true);
  AppliedInputLp lp(mpc);
  TubeMpcWorkspace ws;
  DualActiveSetWorkspace das;
  DualActiveSetResult weighted;
  QpInstance inst;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U01(0.0, 1.0);
  ExactCheckCounts c;
  int tries = 0;
  while ((c.states < certifiable || c.outside < outside) && ++tries < 20 * (certifiable + outside) + 100) {
    CertifyRequest req;
    req.x = Eigen::Vector2d(-2.0 + 22.0 * U01(rng), -4.0 + 8.0 * U01(rng));
    if (!mpc.InTightenedTubeRegion(req.x)) continue;
    const double v_c = U01(rng) < 0.3 ? 3.0 * U01(rng) : 3.0 + 27.0 * U01(rng);
    req.v_c = v_c;
    req.predicted_ap = Eigen::VectorXd(N);
    const int change = static_cast<int>(N * U01(rng));
    const double a1 = -1.5 + 3.0 * U01(rng), a2 = -1.5 + 3.0 * U01(rng);
    for (int i = 0; i < N; ++i) req.predicted_ap(i) = i < change ? a1 : a2;
    const Eigen::VectorXd ap = StandstillClipped(req.predicted_ap, v_c + req.x(1), tau);
    // u_sav is an input of the QP (BrakeSavableInputBound): read it from a certification.
    double u_sav = kSavableRowInactiveBound;
    if (mpc.config().brake_savable) {
      req.u_rl = 0.0;
      TubeMpcState probe_state;
      u_sav = mpc.Certify(req, probe_state, ws).u_savable;
    }
    const AppliedInputRange range = lp.Range(req.x, ap, v_c, u_sav);
    if (!range.feasible) continue;
    const bool want_inside = c.states < certifiable && (c.outside >= outside || U01(rng) < 0.8);
    double u_l = 0.0, expected = 0.0;
    if (want_inside) {
      if (range.hi - range.lo < 3e-6) continue;
      const double b = U01(rng);
      const double beta = b < 0.25 ? 0.02 * U01(rng) : b < 0.5 ? 1.0 - 0.02 * U01(rng) : U01(rng);
      u_l = range.lo + 1e-6 + beta * (range.hi - range.lo - 2e-6);
      expected = u_l;
    } else {
      if (c.outside >= outside) continue;
      const double delta = 1e-3 + U01(rng);
      if (range.hi + delta <= sets.U(1)) {
        u_l = range.hi + delta;
        expected = range.hi;
      } else if (range.lo - delta >= sets.U(0)) {
        u_l = range.lo - delta;
        expected = range.lo;
      } else {
        continue;
      }
    }
    req.u_rl = u_l;
    TubeMpcState state;
    const CertifyResult r = mpc.Certify(req, state, ws);
    EXPECT_EQ(r.status, CertificationStatus::kCertified) << r.message << " x = " << req.x.transpose();
    if (r.status != CertificationStatus::kCertified) continue;
    // The certified plan satisfies every row.
    Eigen::VectorXd z(qp.n);
    z << r.xbar0, r.plan.ubar;
    MakeQpInstance(qp, req.x, ap, u_l, v_c, u_sav, &inst);
    EXPECT_GE((inst.h - qp.G * z).minCoeff(), -1e-12 * (1.0 + inst.h.cwiseAbs().maxCoeff()));
    const double error = std::abs(r.u_safe - expected);
    if (want_inside) {
      ++c.states;
      c.max_error = std::max(c.max_error, error);
      // The weighted QP alone (its verified optimum from a cold start).
      SolveDualActiveSet(qp, inst, {}, DualActiveSetOptions{}, &das, &weighted);
      if (weighted.solved) {
        const double u1 = weighted.z(2) + sets.lqr.K.dot(req.x - weighted.z.head<2>());
        if (std::abs(u1 - u_l) > 1e-9) ++c.weighted_missed;
        bool on_first = false;
        for (int row : weighted.active) on_first |= RowOnFirstInput(qp, row) && weighted.lambda(row) > 0.0;
        if (on_first) ++c.first_input_row;
      }
    } else {
      ++c.outside;
      c.max_outside_error = std::max(c.max_outside_error, error);
    }
  }
  return c;
}

/// The checks on the counts of RunExactCheck (printed for the record): every state counted, at
/// least half with a row on ū₀ active and a quarter where the weighted QP alone misses u_L,
/// |u_s − u_L| ≤ 1e-9 inside the range and ≤ 1e-6 (the LP's accuracy) to its end beyond it.
inline void ExpectExact(const ExactCheckCounts& c, int certifiable, int outside, int horizon) {
  std::printf("N = %d: %d states, %d with a row on u0 active in the weighted QP, %d where it missed u_L; "
              "max |u_s - u_L| %.3g; %d beyond the range, max |u_s - end| %.3g\n",
              horizon, c.states, c.first_input_row, c.weighted_missed, c.max_error, c.outside, c.max_outside_error);
  ASSERT_EQ(c.states, certifiable);
  ASSERT_EQ(c.outside, outside);
  EXPECT_GE(c.first_input_row, c.states / 2);
  EXPECT_GE(c.weighted_missed, c.states / 4);
  EXPECT_LE(c.max_error, 1e-9);
  EXPECT_LE(c.max_outside_error, 1e-6);
}

}  // namespace ecodrive::testing_exact
