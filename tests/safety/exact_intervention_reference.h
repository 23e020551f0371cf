#pragma once
// The exact minimal intervention checked against an independent LP on random states (used by
// exact_intervention_test.cc, exact_intervention_slow_test.cc and
// benchmarks/exact_intervention_experiment.cc; no GoogleTest here).
//
// The LP finds the range of applied inputs u_s = ū₀ + K(x − x̄₀) over the feasible plans. Its
// rows are written here from the formulation (lib/safety/README.md) and the sets of TubeSets:
// x̄_{i+1} = A x̄_i + B_c ū_i + B ā_i, x̄_i ∈ X̄ (i < N), x̄_N ∈ X_f, ū_i ∈ Ū, x − x̄₀ ∈ Z,
// u_s ≥ −v_c/τ (stop row), u_s ≤ u_up (the applied-input upper row: min of the savable bound
// and the speed limit's). Neither the condensed QP builder nor Ipopt's sparse form of the
// certifier is used, and it is solved by Ipopt with a zero Hessian, not by the dual active set.
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "lib/safety/dual_active_set.h"
#include "lib/safety/exact_intervention.h"
#include "lib/safety/ipopt_qp_solver.h"
#include "lib/safety/tube_mpc.h"
#include "lib/safety/tube_qp.h"

namespace ecodrive::exact_reference {

/// The configuration these checks certify with: `base` (default: the default MpcConfig, i.e.
/// the default formulation with the savable row and the speed-limit row) with the
/// min_intervention objective and horizon N.
inline MpcConfig MinInterventionConfig(int horizon, MpcConfig base = MpcConfig()) {
  base.objective = MpcObjective::kMinIntervention;
  base.horizon = horizon;
  return base;
}

/// [lo, hi]: the applied inputs of the feasible plans (feasible = false: no plan).
struct AppliedInputRange {
  bool feasible = false;
  double lo = 0.0, hi = 0.0;
};

/// min / max of u_s over the plans (rows in the file comment), by Ipopt with H = 0.
/// Variables y = [x̄_0 … x̄_N, ū_0 … ū_{N−1}].
class AppliedInputLp {
 public:
  AppliedInputLp(const TubeSets& sets, int N, bool stop_row, bool upper_row)
      : sets_(sets), N_(N), n_(3 * N + 2), solver_(LpOptions()) {
    const Eigen::Matrix2d& A = sets.dynamics.A;
    const Eigen::Vector2d& Bc = sets.dynamics.Bc;
    const int u0 = 2 * (N + 1);
    int r = 0;
    auto add = [&](int row, int col, double v) {
      if (v != 0.0) G_.emplace_back(row, col, v);
    };
    auto bounds = [&](double lo, double hi) {
      lower_.push_back(lo);
      upper_.push_back(hi);
    };
    // Dynamics (equalities, right-hand side B ā_i per request).
    for (int i = 0; i < N; ++i)
      for (int a = 0; a < 2; ++a, ++r) {
        add(r, 2 * (i + 1) + a, 1.0);
        for (int b = 0; b < 2; ++b) add(r, 2 * i + b, -A(a, b));
        add(r, u0 + i, -Bc(a));
        bounds(0.0, 0.0);
      }
    const double inf = std::numeric_limits<double>::infinity();
    auto polytope = [&](const Polyhedron2d& P, int var, double sign) {
      for (int k = 0; k < P.NumConstraints(); ++k, ++r) {
        for (int b = 0; b < 2; ++b) add(r, var + b, sign * P.A()(k, b));
        bounds(-inf, P.b()(k));
      }
    };
    for (int i = 0; i < N; ++i) polytope(sets.Xbar, 2 * i, 1.0);
    polytope(sets.Xf, 2 * N, 1.0);
    tube_row_ = r;
    polytope(sets.Z, 0, -1.0);  // F_Z(x − x̄₀) ≤ g_Z: −F_Z x̄₀ ≤ g_Z − F_Z x
    // ū₀ − K x̄₀ (= u_s − K x) between the stop row's and the upper row's bounds.
    applied_row_ = r;
    add(r, u0, 1.0);
    for (int b = 0; b < 2; ++b) add(r, b, -sets.lqr.K(b));
    bounds(-inf, inf);
    ++r;
    stop_row_ = stop_row;
    upper_row_ = upper_row;
    m_ = r;
    lb_ = Eigen::VectorXd::Constant(n_, -inf);
    ub_ = Eigen::VectorXd::Constant(n_, inf);
    lb_.tail(N).setConstant(sets.Ubar(0));
    ub_.tail(N).setConstant(sets.Ubar(1));
  }

  /// ap: the previews the QP uses; v_c the CAV speed (stop row); u_up the upper row's bound.
  AppliedInputRange Range(const Eigen::Vector2d& x, const Eigen::VectorXd& ap, double v_c, double u_up) {
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::VectorXd lo = Eigen::Map<const Eigen::VectorXd>(lower_.data(), m_);
    Eigen::VectorXd hi = Eigen::Map<const Eigen::VectorXd>(upper_.data(), m_);
    for (int i = 0; i < N_; ++i) lo.segment<2>(2 * i) = hi.segment<2>(2 * i) = sets_.dynamics.B * ap(i);
    hi.segment(tube_row_, sets_.Z.NumConstraints()) -= sets_.Z.A() * x;
    const double kx = sets_.lqr.K.dot(x);
    lo(applied_row_) = stop_row_ ? -v_c / sets_.dynamics.tau - kx : -inf;
    hi(applied_row_) = upper_row_ ? u_up - kx : inf;
    const int u0 = 2 * (N_ + 1);
    AppliedInputRange range;
    double extreme[2];
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;  // min, then max of ū₀ − K x̄₀
      Eigen::VectorXd f = Eigen::VectorXd::Zero(n_);
      f.head<2>() = -sign * sets_.lqr.K.transpose();
      f(u0) = sign;
      SparseQp lp;
      lp.n = n_;
      lp.m = m_;
      lp.H_lower = &no_hessian_;
      lp.G = &G_;
      lp.f = &f;
      lp.g_lower = &lo;
      lp.g_upper = &hi;
      lp.lb = &lb_;
      lp.ub = &ub_;
      const IpoptQpResult res = solver_.Solve(lp, nullptr);
      if (res.outcome != IpoptQpResult::Outcome::kSolved) return range;
      extreme[side] = res.y(u0) - sets_.lqr.K.dot(res.y.head<2>()) + kx;
    }
    range.feasible = true;
    range.lo = extreme[0];
    range.hi = extreme[1];
    return range;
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
  const TubeSets& sets_;
  int N_, n_, m_ = 0;
  int tube_row_ = 0, applied_row_ = 0;
  bool stop_row_ = false, upper_row_ = false;
  std::vector<Eigen::Triplet<double>> G_, no_hessian_;
  std::vector<double> lower_, upper_;
  Eigen::VectorXd lb_, ub_;
  IpoptQpSolver solver_;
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
/// stage-1 state rows, the stop and the upper (savable / speed-limit) rows.
inline bool RowOnFirstInput(const CondensedQp& qp, int r) {
  switch (qp.row_kind[r]) {
    case QpRowKind::kInput: return qp.row_stage[r] == 0;
    case QpRowKind::kState: return qp.row_stage[r] == 1;
    case QpRowKind::kStop:
    case QpRowKind::kSavable: return true;
    default: return false;
  }
}

/// One random state whose u_L lies inside the LP's range and was not applied within 1e-9.
struct ExactMiss {
  Eigen::Vector2d x;
  double v_c = 0.0, u_l = 0.0, u_s = 0.0, lo = 0.0, hi = 0.0, u_up = 0.0;
  CertificationStatus status = CertificationStatus::kInvalidInput;
  ExactInterventionStep step = ExactInterventionStep::kAlreadyExact;  ///< of a cold replay
};

struct ExactCheckCounts {
  int states = 0;             ///< states with u_L inside [lo + 1e-6, hi − 1e-6]
  int first_input_row = 0;    ///< … whose weighted QP optimum has a row on ū₀ active (λ > 0)
  int upper_row_active = 0;   ///< … of which the upper row (savable / speed limit) is active
  int speed_limited = 0;      ///< … states with a speed limit binding the upper row (u_up < u_sav)
  int weighted_missed = 0;    ///< … whose weighted QP optimum applies u₁ with |u₁ − u_L| > 1e-9
  int weighted_unsolved = 0;  ///< … whose weighted QP was not verified in the replay
  int exact = 0;              ///< … certified with |u_s − u_L| ≤ 1e-9
  int not_certified = 0;      ///< … not certified (any other status)
  int plan_violations = 0;    ///< certified plans that break G z ≤ h beyond rounding
  double max_error = 0.0;     ///< max |u_s − u_L| over the certified ones
  int outside = 0;            ///< states with u_L outside [lo, hi] (in U)
  double max_outside_error = 0.0;  ///< max |u_s − (the end of [lo, hi] closest to u_L)|
  int skipped_braking = 0;    ///< draws where u_up ≤ u_b (the step brakes without a QP)
  std::vector<ExactMiss> misses;  ///< the states counted in states − exact
};

/// Random states x ∈ X̄ ⊕ Z, speeds, previews and (30 %) speed limits near v_c;
/// `certifiable` of them with u_L inside the LP's range (half of them within 2 % of its
/// ends), `outside` with u_L beyond it. Certified as a new episode (no previous plan).
inline ExactCheckCounts RunExactCheck(const TubeMpc& mpc, int certifiable, int outside, unsigned seed) {
  const int N = mpc.horizon();
  const double tau = mpc.dynamics().tau;
  const TubeSets& sets = mpc.sets();
  const MpcConfig& config = mpc.config();
  const bool upper_row = config.brake_savable || config.respect_speed_limit;
  const CondensedQp& qp = mpc.qp(true);
  AppliedInputLp lp(sets, N, config.stop_aware, upper_row);
  TubeMpcWorkspace ws;
  DualActiveSetWorkspace das;
  DualActiveSetResult weighted;
  DualActiveSetOptions options;
  options.max_iterations = config.active_set_max_iterations > 0 ? config.active_set_max_iterations : 6 * (N + 2);
  QpInstance inst;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U01(0.0, 1.0);
  ExactCheckCounts c;
  int tries = 0;
  while ((c.states < certifiable || c.outside < outside) && ++tries < 50 * (certifiable + outside) + 100) {
    CertifyRequest req;
    req.x = Eigen::Vector2d(-2.0 + 22.0 * U01(rng), -4.0 + 8.0 * U01(rng));
    if (!mpc.InTightenedTubeRegion(req.x)) continue;
    const double v_c = U01(rng) < 0.3 ? 3.0 * U01(rng) : 3.0 + 27.0 * U01(rng);
    req.v_c = v_c;
    if (config.respect_speed_limit && U01(rng) < 0.3) req.v_limit = std::max(0.0, v_c + 1.6 * (2.0 * U01(rng) - 1.0));
    req.predicted_ap = Eigen::VectorXd(N);
    const int change = static_cast<int>(N * U01(rng));
    const double a1 = -1.5 + 3.0 * U01(rng), a2 = -1.5 + 3.0 * U01(rng);
    for (int i = 0; i < N; ++i) req.predicted_ap(i) = i < change ? a1 : a2;
    const Eigen::VectorXd ap = StandstillClipped(req.predicted_ap, v_c + req.x(1), tau);
    // u_up is an input of the QP (the savable bound and the speed limit's): read it from a
    // certification of the pure RMPC.
    double u_up = kSavableRowInactiveBound, u_sav = kSavableRowInactiveBound;
    if (upper_row) {
      TubeMpcState probe_state;
      CertifyRequest probe = req;
      probe.u_rl.reset();
      const CertifyResult p = mpc.Certify(probe, probe_state, ws);
      u_up = p.u_upper;
      if (config.brake_savable) u_sav = p.u_savable;
      if (config.backup == BackupPolicy::kBrake && u_up <= std::max(sets.U(0), -v_c / tau)) {
        ++c.skipped_braking;  // braking without a QP: no choice to be exact about
        continue;
      }
    }
    const AppliedInputRange range = lp.Range(req.x, ap, v_c, u_up);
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
    const double error = std::abs(r.u_safe - expected);
    MakeQpInstance(qp, req.x, ap, u_l, v_c, u_up, &inst);
    if (r.status == CertificationStatus::kCertified) {
      Eigen::VectorXd z(qp.n);
      z << r.xbar0, r.plan.ubar;
      if ((inst.h - qp.G * z).minCoeff() < -1e-12 * (1.0 + inst.h.cwiseAbs().maxCoeff())) ++c.plan_violations;
    }
    if (!want_inside) {
      ++c.outside;
      if (r.status == CertificationStatus::kCertified) c.max_outside_error = std::max(c.max_outside_error, error);
      else ++c.not_certified;
      continue;
    }
    ++c.states;
    if (req.v_limit && u_up < u_sav) ++c.speed_limited;
    // The weighted QP alone, replayed as Certify solves it for a new episode (cold start),
    // and the step MakeInterventionExact takes from it.
    SolveDualActiveSet(qp, inst, {}, options, &das, &weighted);
    ExactInterventionStep step = ExactInterventionStep::kAlreadyExact;
    if (weighted.solved) {
      const double u1 = weighted.z(2) + sets.lqr.K.dot(req.x - weighted.z.head<2>());
      if (std::abs(u1 - u_l) > 1e-9) ++c.weighted_missed;
      bool on_first = false, upper = false;
      for (int row : weighted.active) {
        on_first |= RowOnFirstInput(qp, row) && weighted.lambda(row) > 0.0;
        upper |= qp.row_kind[row] == QpRowKind::kSavable && weighted.lambda(row) > 0.0;
      }
      c.first_input_row += on_first ? 1 : 0;
      c.upper_row_active += upper ? 1 : 0;
      Eigen::VectorXd z = weighted.z;
      step = MakeInterventionExact(qp, &inst, u_l - mpc.K().dot(req.x), weighted.active, options, &das, &z).step;
    } else {
      ++c.weighted_unsolved;
    }
    if (r.status != CertificationStatus::kCertified) {
      ++c.not_certified;
    } else {
      c.max_error = std::max(c.max_error, error);
      if (error <= 1e-9) {
        ++c.exact;
        continue;
      }
    }
    ExactMiss miss;
    miss.x = req.x;
    miss.v_c = v_c;
    miss.u_l = u_l;
    miss.u_s = r.u_safe;
    miss.lo = range.lo;
    miss.hi = range.hi;
    miss.u_up = u_up;
    miss.status = r.status;
    miss.step = step;
    c.misses.push_back(miss);
  }
  return c;
}

}  // namespace ecodrive::exact_reference
