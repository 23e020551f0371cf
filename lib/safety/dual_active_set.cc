#include "lib/safety/dual_active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/safety/staged_rows.h"

namespace ecodrive {
namespace {

constexpr double kPivotTol = 1e-9;  // a new row is dependent if its Schur complement < this·M_jj
constexpr double kReappendPivotTol = 1e-14;  // the same after a dependent step's swap

enum class AppendResult { kAppended, kDependent, kFull };

// The Cholesky factor L (lower, k×k in the top-left corner of ws->L) of M_PP for the
// working set P, kept up to date by O(k²) row appends and deletions instead of O(k³)
// refactorisations.
class WorkingFactor {
 public:
  WorkingFactor(const CondensedQp& qp, DualActiveSetWorkspace* ws) : qp_(qp), ws_(ws) {
    if (ws_->L.rows() < qp.n + 1) ws_->L.resize(qp.n + 1, qp.n + 1);
    if (ws_->w.size() < qp.n + 1) ws_->w.resize(qp.n + 1);
    ws_->k = 0;
  }
  int k() const { return ws_->k; }
  int row(int a) const { return ws_->rows[a]; }

  // Appends row j. If j is linearly dependent on P (Schur complement ≤ kPivotTol·M_jj)
  // nothing changes and d = M_PP⁻¹ M_Pj is returned (if d is given).
  AppendResult Append(int j, Eigen::VectorXd* d, double pivot_tol = kPivotTol) {
    const int k = ws_->k;
    if (k >= ws_->L.rows()) return AppendResult::kFull;
    Eigen::VectorXd& l = ws_->tmp;
    l.resize(k);
    for (int a = 0; a < k; ++a) l(a) = qp_.M(ws_->rows[a], j);
    const auto L = ws_->L.topLeftCorner(k, k).triangularView<Eigen::Lower>();
    L.solveInPlace(l);
    const double s2 = qp_.M(j, j) - l.squaredNorm();
    if (!(s2 > pivot_tol * qp_.M(j, j))) {
      if (d) *d = L.transpose().solve(l);
      return AppendResult::kDependent;
    }
    ws_->L.row(k).head(k) = l.transpose();
    ws_->L(k, k) = std::sqrt(s2);
    ws_->w(k) = (ws_->s0(j) - l.dot(ws_->w.head(k))) / ws_->L(k, k);
    if (static_cast<int>(ws_->rows.size()) <= k) ws_->rows.resize(k + 1);
    ws_->rows[k] = j;
    ws_->k = k + 1;
    return AppendResult::kAppended;
  }

  // Deletes position a: drop row a, then Givens rotations on column pairs (c, c+1) restore
  // the lower-triangular form (L Qᵀ Q Lᵀ = L Lᵀ).
  void Remove(int a) {
    const int k = ws_->k;
    Eigen::MatrixXd& L = ws_->L;
    for (int i = a; i + 1 < k; ++i) {
      L.row(i).head(k) = L.row(i + 1).head(k);
      ws_->rows[i] = ws_->rows[i + 1];
    }
    for (int c = a; c + 1 < k; ++c) {
      const double x = L(c, c), y = L(c, c + 1);
      const double r = std::hypot(x, y);
      const double cs = x / r, sn = y / r;
      for (int i = c; i + 1 < k; ++i) {
        const double u = L(i, c), v = L(i, c + 1);
        L(i, c) = cs * u + sn * v;
        L(i, c + 1) = -sn * u + cs * v;
      }
      // L ← L G keeps L w = s0_P with w ← Gᵀ w.
      const double u = ws_->w(c), v = ws_->w(c + 1);
      ws_->w(c) = cs * u + sn * v;
      ws_->w(c + 1) = -sn * u + cs * v;
    }
    ws_->k = k - 1;
  }

  // μ = M_PP⁻¹ s0_P = L⁻ᵀ w: one back substitution, w = L⁻¹ s0_P being kept up to date by
  // Append (one new entry) and Remove (the same Givens rotations as L).
  void Solve(Eigen::VectorXd* mu) const {
    const int k = ws_->k;
    *mu = ws_->w.head(k);
    ws_->L.topLeftCorner(k, k).triangularView<Eigen::Lower>().transpose().solveInPlace(*mu);
  }

  // Slacks h_b − G z(λ) (= M_{:,P} λ − s0) of every row, with z(λ) = z_u − H⁻¹G_Pᵀλ:
  // O(n·k + m) through the stage recursion instead of O(m·k) through M.
  void Slacks(const Eigen::VectorXd& lam, Eigen::VectorXd* slack) const {
    ws_->z = ws_->zu;
    for (int a = 0; a < ws_->k; ++a) ws_->z.noalias() -= qp_.HinvGt.col(ws_->rows[a]) * lam(a);
    ConstraintProduct(qp_, ws_->z, &ws_->xs, slack);
    *slack = ws_->hb - *slack;
  }

 private:
  const CondensedQp& qp_;
  DualActiveSetWorkspace* ws_;
};

}  // namespace

Eigen::VectorXd BackoffMargins(const CondensedQp& qp, const Eigen::VectorXd& h, double backoff) {
  if (qp.G_row_l1.size() == qp.m) return backoff * (h.cwiseAbs() + qp.G_row_l1);
  return backoff * (h.cwiseAbs() + qp.G.cwiseAbs().rowwise().sum());
}

KktResiduals ComputeKkt(const CondensedQp& qp, const QpInstance& inst, const Eigen::VectorXd& beta,
                        const Eigen::VectorXd& z, const Eigen::VectorXd& lambda) {
  KktResiduals r;
  Eigen::VectorXd xs, gz;
  ConstraintProduct(qp, z, &xs, &gz);
  const Eigen::VectorXd slack = inst.h - gz;  // original h
  r.primal = std::max(0.0, -slack.minCoeff());
  const Eigen::VectorXd slack_b = slack - beta;     // h_b − G z
  r.primal_backed_off = std::max(0.0, (-slack_b - 0.5 * beta).maxCoeff());
  r.dual = std::max(0.0, -lambda.minCoeff());
  // Gᵀλ from the rows with λ ≠ 0 only (the others contribute exact zeros).
  Eigen::VectorXd grad = qp.H * z + inst.f;
  for (int i = 0; i < lambda.size(); ++i)
    if (lambda(i) != 0.0) grad += qp.G.row(i).transpose() * lambda(i);
  r.stationarity = grad.cwiseAbs().maxCoeff();
  r.complementarity = (lambda.array() * slack_b.array()).abs().maxCoeff();
  r.lambda_max = lambda.cwiseAbs().maxCoeff();
  r.z_max = z.cwiseAbs().maxCoeff();
  return r;
}

bool KktHolds(const KktResiduals& r, const Eigen::VectorXd& f, double z_bound, const KktTolerances& tol) {
  const double scale = 1.0 + std::max(f.cwiseAbs().maxCoeff(), r.lambda_max);
  return r.primal <= 0.0 && r.primal_backed_off <= 0.0 && r.z_max <= z_bound && r.dual <= tol.dual &&
         r.stationarity <= tol.stationarity * scale && r.complementarity <= tol.complementarity * (1.0 + r.lambda_max);
}

bool VerifyFarkas(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const Eigen::VectorXd& delta, double R) {
  const Eigen::Index m = G.rows(), n = G.cols();
  if (delta.size() != m || h.size() != m || !(R > 0) || !delta.allFinite() || !h.allFinite()) return false;
  const Eigen::VectorXd d = delta.cwiseMax(0.0);
  if (!(d.maxCoeff() > 0)) return false;
  const double u = 0.5 * std::numeric_limits<double>::epsilon();
  const double k = static_cast<double>(m + n + 2);
  const double gamma = 2.0 * k * u / (1.0 - k * u);
  const double s = h.dot(d);
  const double s_err = h.cwiseAbs().dot(d);
  const Eigen::VectorXd r = G.transpose() * d;
  const double r_err = (G.cwiseAbs().transpose() * d).sum();
  const double bound = s + gamma * s_err + R * (r.cwiseAbs().sum() + gamma * r_err);
  return std::isfinite(bound) && bound < 0.0;
}

void SolveDualActiveSet(const CondensedQp& qp, const QpInstance& inst, const std::vector<int>& guess,
                        const DualActiveSetOptions& opt, DualActiveSetWorkspace* ws, DualActiveSetResult* out) {
  const int m = qp.m;
  out->solved = false;
  out->infeasible = false;
  out->iteration_cap = false;
  out->iterations = 0;
  ws->beta = BackoffMargins(qp, inst.h, opt.backoff);
  ws->zu = qp.H_llt.solve(-inst.f);
  ws->hb = inst.h - ws->beta;
  ConstraintProduct(qp, ws->zu, &ws->xs, &ws->s0);
  ws->s0 -= ws->hb;  // s0 = G z_u − h_b > 0: row violated by the unconstrained optimum
  // A row counts as satisfied when its slack against h_b is ≥ −β_r/2: it then holds against
  // h with a margin of β_r/2, far above the rounding of G z.
  const auto violation = [&](int r, double slack) { return slack + 0.5 * ws->beta(r); };
  const auto budget_left = [&] { return out->iterations < opt.max_iterations; };
  WorkingFactor F(qp, ws);
  Eigen::VectorXd& lam = ws->lambda_p;  // multipliers of the working set, in F's order

  // Moves λ (dual feasible, F's order) towards the working-set minimiser μ = M_PP⁻¹ s0_P,
  // dropping the blocking row at each step; true when λ = μ > 0 (working-set optimal).
  const auto descend = [&]() {
    while (F.k() > 0 && budget_left()) {
      F.Solve(&ws->mu);
      if (ws->mu.minCoeff() > 0) {
        lam = ws->mu;
        return true;
      }
      double alpha = 1.0;
      int drop = -1;
      for (int a = 0; a < F.k(); ++a) {
        if (ws->mu(a) <= 0) {
          const double t = lam(a) / (lam(a) - ws->mu(a));
          if (t < alpha) {
            alpha = t;
            drop = a;
          }
        }
      }
      if (drop < 0) return false;
      lam += alpha * (ws->mu - lam);
      // Drop the blocking row and any other that reached 0 or rounded below (highest position first).
      for (int a = F.k() - 1; a >= 0; --a) {
        if (a == drop || lam(a) <= 0.0) {
          F.Remove(a);
          for (int b = a; b + 1 < lam.size(); ++b) lam(b) = lam(b + 1);
          lam.conservativeResize(lam.size() - 1);
        }
      }
      ++out->iterations;
    }
    return F.k() == 0;
  };

  // Warm start: the independent rows of the guess, then the row with the most negative
  // equality-constrained multiplier is dropped, one at a time (O(k²) each), until all are
  // positive: λ = μ > 0 is then working-set optimal and dual feasible. Dropping every
  // negative row at once would discard most of a nearly right guess (measured: 42 → 17 rows,
  // then ~25 outer iterations to add them back).
  for (int r : guess) {
    if (r < 0 || r >= m) continue;
    bool dup = false;
    for (int a = 0; a < F.k() && !dup; ++a) dup = F.row(a) == r;
    if (!dup) F.Append(r, nullptr);  // dependent rows are skipped
  }
  lam.resize(0);
  while (F.k() > 0 && budget_left()) {
    F.Solve(&ws->mu);
    Eigen::Index worst;
    if (ws->mu.minCoeff(&worst) > 0) {
      lam = ws->mu;
      break;
    }
    F.Remove(static_cast<int>(worst));
    ++out->iterations;
  }
  if (lam.size() != F.k()) lam = Eigen::VectorXd::Zero(F.k());

  // Dual active set. Full slacks cost O(m·k); after each step only the most violated rows
  // of the last full pass (candidates) are re-evaluated (O(k) each), and any row still
  // violated is added (every violated row gives a strict decrease of q). Optimality is only
  // concluded from a full pass.
  constexpr int kCandidates = 8;
  bool ok = false;
  bool full = true;
  Eigen::VectorXd d;
  std::vector<int>& cand = ws->order;
  cand.clear();
  while (budget_left()) {
    int j = -1;
    if (!full) {
      double worst = 0.0;
      for (int r : cand) {
        bool in = false;
        for (int a = 0; a < F.k() && !in; ++a) in = F.row(a) == r;
        if (in) continue;
        double sl = -ws->s0(r);
        for (int a = 0; a < F.k(); ++a) sl += qp.M(F.row(a), r) * lam(a);  // column r: contiguous
        const double v = violation(r, sl);
        if (v < worst) {
          worst = v;
          j = r;
        }
      }
      if (j < 0) {
        full = true;
        continue;
      }
    } else {
      F.Slacks(lam, &ws->slack);
      for (int a = 0; a < F.k(); ++a) ws->slack(F.row(a)) = std::numeric_limits<double>::infinity();
      cand.clear();
      for (int r = 0; r < m; ++r)
        if (violation(r, ws->slack(r)) < 0) cand.push_back(r);
      if (cand.empty()) {
        ok = true;
        break;
      }
      const auto by_violation = [&](int a, int b) { return violation(a, ws->slack(a)) < violation(b, ws->slack(b)); };
      if (static_cast<int>(cand.size()) > kCandidates) {
        std::nth_element(cand.begin(), cand.begin() + kCandidates, cand.end(), by_violation);
        cand.resize(kCandidates);
      }
      j = *std::min_element(cand.begin(), cand.end(), by_violation);
      full = false;
    }
    ++out->iterations;
    d.resize(0);
    const AppendResult app = F.Append(j, &d);
    if (app == AppendResult::kFull) break;
    if (app == AppendResult::kDependent) {
      // Row j is linearly dependent on the working set (in the H⁻¹ metric): λ can move along
      // (−d, 1), d = M_PP⁻¹M_Pj, without changing z while q decreases (slope = slack_j < 0):
      // move until a multiplier of the working set reaches 0 and swap it out
      // (Goldfarb–Idnani's dependent step).
      double t = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (int a = 0; a < F.k(); ++a) {
        if (d(a) > 1e-12 && lam(a) / d(a) < t) {
          t = lam(a) / d(a);
          drop = a;
        }
      }
      if (drop < 0) {
        // δ = (−d on P, 1 on j) ≥ 0 with M δ = 0 (Gᵀδ = 0), along which q decreases without
        // bound: a Farkas direction, trusted only once verified against the original h.
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(m);
        delta(j) = 1.0;
        for (int a = 0; a < F.k(); ++a) delta(F.row(a)) = -d(a);
        out->infeasible = VerifyFarkas(qp.G, inst.h, delta, opt.z_bound);
        break;
      }
      lam -= t * d;
      F.Remove(drop);
      for (int a = drop; a + 1 < lam.size(); ++a) lam(a) = std::max(lam(a + 1), 0.0);
      lam.conservativeResize(F.k());
      for (int a = 0; a < drop; ++a) lam(a) = std::max(lam(a), 0.0);
      // In exact arithmetic j is independent of P once the blocking row is gone; accept any
      // positive pivot (the result is verified anyway).
      if (F.Append(j, nullptr, kReappendPivotTol) != AppendResult::kAppended) break;
      lam.conservativeResize(F.k());
      lam(F.k() - 1) = t;
      ++out->iterations;
    } else {
      lam.conservativeResize(F.k());
      lam(F.k() - 1) = 0.0;
    }
    if (!descend()) break;
  }
  if (!ok) {
    out->iteration_cap = !out->infeasible && !budget_left();
    return;
  }
  out->z = ws->zu;
  out->lambda = Eigen::VectorXd::Zero(m);
  out->active.assign(ws->rows.begin(), ws->rows.begin() + F.k());
  for (int a = 0; a < F.k(); ++a) {
    out->z.noalias() -= qp.HinvGt.col(F.row(a)) * lam(a);
    out->lambda(F.row(a)) = lam(a);
  }
  std::sort(out->active.begin(), out->active.end());
  out->kkt = ComputeKkt(qp, inst, ws->beta, out->z, out->lambda);
  out->solved = KktHolds(out->kkt, inst.f, opt.z_bound, opt.kkt);
}

}  // namespace ecodrive
