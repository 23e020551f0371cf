#include "lib/safety/dual_active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ecodrive {
namespace {

constexpr double kSlackTol = 1e-10;  // stop when every slack ≥ −kSlackTol
constexpr double kPivotTol = 1e-9;   // a new row is dependent if its Schur complement < this·M_jj

// The Cholesky factor L (lower, k×k in the top-left corner of ws->L) of M_PP for the
// working set P, kept up to date by O(k²) row appends and deletions instead of O(k³)
// refactorisations.
class WorkingFactor {
 public:
  WorkingFactor(const CondensedQp& qp, DualActiveSetWorkspace* ws) : qp_(qp), ws_(ws) {
    if (ws_->L.rows() < qp.n + 1) ws_->L.resize(qp.n + 1, qp.n + 1);
    ws_->k = 0;
  }
  int k() const { return ws_->k; }

  // Factorises M_PP from scratch; false if it is not (numerically) positive definite.
  bool Reset(const std::vector<int>& P) {
    ws_->k = 0;
    for (int r : P) {
      if (!Append(r, nullptr)) return false;
    }
    return true;
  }

  // Appends row j to the factor. If j is linearly dependent on P (Schur complement
  // ≤ kPivotTol·M_jj) nothing changes, d = M_PP⁻¹ M_Pj is returned and the result is false.
  bool Append(int j, Eigen::VectorXd* d) {
    const int k = ws_->k;
    if (k >= ws_->L.rows()) return false;
    Eigen::VectorXd& l = ws_->tmp;
    l.resize(k);
    for (int a = 0; a < k; ++a) l(a) = qp_.M(ws_->rows[a], j);
    const auto L = ws_->L.topLeftCorner(k, k).triangularView<Eigen::Lower>();
    L.solveInPlace(l);
    const double s2 = qp_.M(j, j) - l.squaredNorm();
    if (!(s2 > kPivotTol * qp_.M(j, j))) {
      if (d) *d = L.transpose().solve(l);
      return false;
    }
    ws_->L.row(k).head(k) = l.transpose();
    ws_->L(k, k) = std::sqrt(s2);
    if (static_cast<int>(ws_->rows.size()) <= k) ws_->rows.resize(k + 1);
    ws_->rows[k] = j;
    ws_->k = k + 1;
    return true;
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
    }
    ws_->k = k - 1;
  }

  // μ = M_PP⁻¹ s0_P.
  void Solve(const Eigen::VectorXd& s0, Eigen::VectorXd* mu) const {
    const int k = ws_->k;
    mu->resize(k);
    for (int a = 0; a < k; ++a) (*mu)(a) = s0(ws_->rows[a]);
    const auto L = ws_->L.topLeftCorner(k, k).triangularView<Eigen::Lower>();
    L.solveInPlace(*mu);
    L.transpose().solveInPlace(*mu);
  }

 private:
  const CondensedQp& qp_;
  DualActiveSetWorkspace* ws_;
};

}  // namespace

KktResiduals ComputeKkt(const CondensedQp& qp, const QpInstance& inst, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& lambda) {
  KktResiduals r;
  const Eigen::VectorXd slack = inst.h - qp.G * z;
  r.primal = std::max(0.0, -slack.minCoeff());
  r.dual = std::max(0.0, -lambda.minCoeff());
  r.stationarity = (qp.H * z + inst.f + qp.G.transpose() * lambda).cwiseAbs().maxCoeff();
  r.complementarity = (lambda.array() * slack.array()).abs().maxCoeff();
  r.lambda_max = lambda.cwiseAbs().maxCoeff();
  return r;
}

bool KktHolds(const KktResiduals& r, const Eigen::VectorXd& f, const KktTolerances& tol) {
  const double scale = 1.0 + std::max(f.cwiseAbs().maxCoeff(), r.lambda_max);
  return r.primal <= tol.primal && r.dual <= tol.dual && r.stationarity <= tol.stationarity * scale &&
         r.complementarity <= tol.complementarity * (1.0 + r.lambda_max);
}

void SolveDualActiveSet(const CondensedQp& qp, const QpInstance& inst, const std::vector<int>& guess,
                        int max_iterations, DualActiveSetWorkspace* ws, DualActiveSetResult* out) {
  const int m = qp.m;
  out->solved = false;
  out->infeasible = false;
  out->iterations = 0;
  ws->zu = qp.H_llt.solve(-inst.f);
  ws->s0.noalias() = qp.G * ws->zu;
  ws->s0 -= inst.h;  // s0 > 0: row violated by the unconstrained optimum
  WorkingFactor F(qp, ws);
  Eigen::VectorXd& lam = ws->lambda_p;  // multipliers of the working set, in F's order
  // Warm start: λ = 0 is dual feasible for every working set; take the independent rows of
  // the guess and shrink them until their equality-constrained multipliers are positive.
  std::vector<int> uniq;
  for (int r : guess) {
    if (r >= 0 && r < m && std::find(uniq.begin(), uniq.end(), r) == uniq.end()) uniq.push_back(r);
  }
  for (int r : uniq) F.Append(r, nullptr);  // dependent rows are skipped
  lam.resize(0);
  while (F.k() > 0) {
    F.Solve(ws->s0, &ws->mu);
    if (ws->mu.minCoeff() > 0) {
      lam = ws->mu;
      break;
    }
    for (int a = F.k() - 1; a >= 0; --a)
      if (ws->mu(a) <= 0) F.Remove(a);
    ++out->iterations;
  }
  if (F.k() == 0) lam.resize(0);

  bool ok = false;
  Eigen::VectorXd d;
  for (int it = 0; it < max_iterations; ++it) {
    // Slacks of z(λ): h − G z = M λ − s0.
    ws->slack = -ws->s0;
    for (int a = 0; a < F.k(); ++a) ws->slack += qp.M.col(ws->rows[a]) * lam(a);
    for (int a = 0; a < F.k(); ++a) ws->slack(ws->rows[a]) = std::numeric_limits<double>::infinity();
    Eigen::Index jj;
    const double worst = ws->slack.minCoeff(&jj);
    if (worst >= -kSlackTol) {
      ok = true;
      break;
    }
    const int j = static_cast<int>(jj);
    ++out->iterations;
    if (!F.Append(j, &d)) {
      // Row j is linearly dependent on the working set (in the H⁻¹ metric): λ can move along
      // (−d, 1), d = M_PP⁻¹M_Pj, without changing z while q decreases (slope = slack_j < 0):
      // move until a multiplier of the working set reaches 0 and swap it out
      // (Goldfarb–Idnani's dependent step).
      if (d.size() != F.k()) break;  // factor full
      double t = std::numeric_limits<double>::infinity();
      int drop = -1;
      for (int a = 0; a < F.k(); ++a) {
        if (d(a) > 1e-12 && lam(a) / d(a) < t) {
          t = lam(a) / d(a);
          drop = a;
        }
      }
      if (drop < 0) {
        // δ = (−d on P, 1 on j) ≥ 0 with M δ = 0, i.e. Gᵀδ = 0, along which q decreases
        // without bound: if hᵀδ < 0 it is a Farkas certificate (0 = δᵀG z ≤ δᵀh < 0 for
        // any feasible z). Verified directly on G and h before it is trusted.
        Eigen::VectorXd Gtd = qp.G.row(j).transpose();
        double htd = inst.h(j), norm = 1.0;
        for (int a = 0; a < F.k(); ++a) {
          Gtd -= d(a) * qp.G.row(ws->rows[a]).transpose();
          htd -= d(a) * inst.h(ws->rows[a]);
          norm += std::abs(d(a));
        }
        out->infeasible = htd < -1e-7 * norm && Gtd.cwiseAbs().maxCoeff() <= 1e-9 * norm;
        break;
      }
      lam -= t * d;
      F.Remove(drop);
      for (int a = drop; a + 1 < lam.size(); ++a) lam(a) = std::max(lam(a + 1), 0.0);
      lam.conservativeResize(F.k());
      for (int a = 0; a < drop; ++a) lam(a) = std::max(lam(a), 0.0);
      if (!F.Append(j, nullptr)) break;
      lam.conservativeResize(F.k());
      lam(F.k() - 1) = t;
      ++out->iterations;
    } else {
      lam.conservativeResize(F.k());
      lam(F.k() - 1) = 0.0;
    }
    // Inner loop: move λ towards the working-set minimiser, dropping rows that hit 0.
    bool inner_ok = false;
    for (int inner = 0; inner <= F.k() + 1; ++inner) {
      if (F.k() == 0) break;
      F.Solve(ws->s0, &ws->mu);
      if (ws->mu.minCoeff() > 0) {
        lam = ws->mu;
        inner_ok = true;
        break;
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
      if (drop < 0) break;
      lam += alpha * (ws->mu - lam);
      // Drop the blocking row and any other that reached 0 (highest position first).
      for (int a = F.k() - 1; a >= 0; --a) {
        if (a == drop || lam(a) <= 1e-300) {
          F.Remove(a);
          for (int b = a; b + 1 < lam.size(); ++b) lam(b) = lam(b + 1);
          lam.conservativeResize(lam.size() - 1);
        }
      }
      ++out->iterations;
    }
    if (!inner_ok) break;
  }
  if (!ok) return;
  out->z = ws->zu;
  out->lambda = Eigen::VectorXd::Zero(m);
  out->active.assign(ws->rows.begin(), ws->rows.begin() + F.k());
  for (int a = 0; a < F.k(); ++a) {
    out->z.noalias() -= qp.HinvGt.col(ws->rows[a]) * lam(a);
    out->lambda(ws->rows[a]) = lam(a);
  }
  std::sort(out->active.begin(), out->active.end());
  out->kkt = ComputeKkt(qp, inst, out->z, out->lambda);
  out->solved = KktHolds(out->kkt, inst.f);
}

}  // namespace ecodrive
