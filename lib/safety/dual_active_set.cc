#include "lib/safety/dual_active_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ecodrive {
namespace {

constexpr double kSlackTol = 1e-10;  // stop when every slack ≥ −kSlackTol

// Solves M_PP μ = s0_P by Cholesky; false if M_PP is not (numerically) positive definite,
// i.e. the active rows are linearly dependent through H⁻¹.
bool SolveWorkingSet(const CondensedQp& qp, const std::vector<int>& P, DualActiveSetWorkspace* ws) {
  const int k = static_cast<int>(P.size());
  ws->Mpp.resize(k, k);
  ws->mu.resize(k);
  double dmax = 0.0;
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b < k; ++b) ws->Mpp(a, b) = qp.M(P[a], P[b]);
    ws->mu(a) = ws->s0(P[a]);
    dmax = std::max(dmax, ws->Mpp(a, a));
  }
  if (k == 0) return true;
  ws->Mpp_full = ws->Mpp;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ws->Mpp);
  if (llt.info() != Eigen::Success) return false;
  for (int a = 0; a < k; ++a) {
    const double d = ws->Mpp(a, a);  // in-place: diagonal of L
    if (!(d * d > 1e-13 * dmax)) return false;
  }
  llt.solveInPlace(ws->mu);
  return ws->mu.allFinite();
}

}  // namespace

KktResiduals ComputeKkt(const CondensedQp& qp, const QpInstance& inst, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& lambda) {
  KktResiduals r;
  const Eigen::VectorXd slack = inst.h - qp.G * z;
  r.primal = std::max(0.0, -slack.minCoeff());
  r.dual = std::max(0.0, -lambda.minCoeff());
  r.stationarity = (qp.H * z + inst.f + qp.G.transpose() * lambda).cwiseAbs().maxCoeff();
  r.complementarity = (lambda.array() * slack.array()).abs().maxCoeff();
  return r;
}

bool KktHolds(const KktResiduals& r, const Eigen::VectorXd& f, const KktTolerances& tol) {
  const double scale = 1.0 + f.cwiseAbs().maxCoeff();
  return r.primal <= tol.primal && r.dual <= tol.dual && r.stationarity <= tol.stationarity * scale &&
         r.complementarity <= tol.complementarity;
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
  std::vector<int>& P = ws->active;
  P.clear();
  for (int r : guess) {
    if (r >= 0 && r < m && std::find(P.begin(), P.end(), r) == P.end()) P.push_back(r);
  }
  // Warm start: λ = 0 is dual feasible for every working set; shrink the guess until its
  // equality-constrained multipliers are all positive (or it is empty).
  ws->lambda_p.resize(0);
  while (!P.empty()) {
    if (!SolveWorkingSet(qp, P, ws)) {
      P.clear();
      break;
    }
    if (ws->mu.minCoeff() > 0) {
      ws->lambda_p = ws->mu;
      break;
    }
    std::vector<int> keep;
    for (std::size_t a = 0; a < P.size(); ++a)
      if (ws->mu(a) > 0) keep.push_back(P[a]);
    P.swap(keep);
    ++out->iterations;
  }
  if (P.empty()) ws->lambda_p.resize(0);

  bool ok = false;
  for (int it = 0; it < max_iterations; ++it) {
    // Slacks of z(λ): h − G z = M λ − s0.
    ws->slack = -ws->s0;
    for (std::size_t a = 0; a < P.size(); ++a) ws->slack += qp.M.col(P[a]) * ws->lambda_p(a);
    for (int r : P) ws->slack(r) = std::numeric_limits<double>::infinity();  // not candidates
    Eigen::Index j;
    const double worst = ws->slack.minCoeff(&j);
    if (worst >= -kSlackTol) {
      ok = true;
      break;
    }
    ++out->iterations;
    // Is row j linearly dependent on the working set (in the H⁻¹ metric)? Then the Schur
    // complement M_jj − M_jP M_PP⁻¹ M_Pj vanishes and λ can move along (−d, 1), d = M_PP⁻¹M_Pj,
    // without changing z while q decreases (slope = slack_j < 0): move until a multiplier
    // of the working set reaches 0 and swap it out (Goldfarb–Idnani's dependent step).
    if (!P.empty()) {
      if (!SolveWorkingSet(qp, P, ws)) break;  // refactor M_PP (mu unused here)
      Eigen::VectorXd mPj(P.size());
      for (std::size_t a = 0; a < P.size(); ++a) mPj(a) = qp.M(P[a], j);
      Eigen::LLT<Eigen::MatrixXd> llt(ws->Mpp_full);
      const Eigen::VectorXd d = llt.solve(mPj);
      const double schur = qp.M(j, j) - mPj.dot(d);
      if (!(schur > 1e-9 * qp.M(j, j))) {
        double t = std::numeric_limits<double>::infinity();
        int drop = -1;
        for (std::size_t a = 0; a < P.size(); ++a) {
          if (d(a) > 1e-12 && ws->lambda_p(a) / d(a) < t) {
            t = ws->lambda_p(a) / d(a);
            drop = static_cast<int>(a);
          }
        }
        if (drop < 0) {
          // δ = (−d on P, 1 on j) ≥ 0 with M δ = 0, i.e. Gᵀδ = 0, along which q decreases
          // without bound: if hᵀδ < 0 it is a Farkas certificate (0 = δᵀG z ≤ δᵀh < 0 for
          // any feasible z). Verified directly on G and h before it is trusted.
          Eigen::VectorXd Gtd = qp.G.row(j).transpose();
          double htd = inst.h(j), norm = 1.0;
          for (std::size_t a = 0; a < P.size(); ++a) {
            Gtd -= d(a) * qp.G.row(P[a]).transpose();
            htd -= d(a) * inst.h(P[a]);
            norm += std::abs(d(a));
          }
          out->infeasible = htd < -1e-7 * norm && Gtd.cwiseAbs().maxCoeff() <= 1e-9 * norm;
          break;
        }
        ws->lambda_p -= t * d;
        std::vector<int> keepP;
        Eigen::VectorXd keepL(P.size() + 1);
        int k = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
          if (static_cast<int>(a) == drop) continue;
          keepP.push_back(P[a]);
          keepL(k++) = std::max(ws->lambda_p(a), 0.0);
        }
        keepP.push_back(static_cast<int>(j));
        keepL(k++) = t;
        P.swap(keepP);
        ws->lambda_p = keepL.head(k);
        ++out->iterations;
      } else {
        P.push_back(static_cast<int>(j));
        ws->lambda_p.conservativeResize(P.size());
        ws->lambda_p(P.size() - 1) = 0.0;
      }
    } else {
      P.push_back(static_cast<int>(j));
      ws->lambda_p.setZero(1);
    }
    // Inner loop: move λ towards the working-set minimiser, dropping rows that hit 0.
    bool inner_ok = false;
    for (int inner = 0; inner <= static_cast<int>(P.size()) + 1; ++inner) {
      if (P.empty() || !SolveWorkingSet(qp, P, ws)) break;
      if (ws->mu.minCoeff() > 0) {
        ws->lambda_p = ws->mu;
        inner_ok = true;
        break;
      }
      double alpha = 1.0;
      int drop = -1;
      for (std::size_t a = 0; a < P.size(); ++a) {
        if (ws->mu(a) <= 0) {
          const double t = ws->lambda_p(a) / (ws->lambda_p(a) - ws->mu(a));
          if (t < alpha) {
            alpha = t;
            drop = static_cast<int>(a);
          }
        }
      }
      if (drop < 0) break;
      ws->lambda_p += alpha * (ws->mu - ws->lambda_p);
      std::vector<int> keepP;
      Eigen::VectorXd keepL(P.size());
      int k = 0;
      for (std::size_t a = 0; a < P.size(); ++a) {
        if (static_cast<int>(a) == drop || ws->lambda_p(a) <= 1e-300) continue;
        keepP.push_back(P[a]);
        keepL(k++) = ws->lambda_p(a);
      }
      P.swap(keepP);
      ws->lambda_p = keepL.head(k);
      ++out->iterations;
    }
    if (!inner_ok) break;
  }
  if (!ok) return;
  out->z = ws->zu;
  out->lambda = Eigen::VectorXd::Zero(m);
  for (std::size_t a = 0; a < P.size(); ++a) {
    out->z.noalias() -= qp.HinvGt.col(P[a]) * ws->lambda_p(a);
    out->lambda(P[a]) = ws->lambda_p(a);
  }
  out->active = P;
  std::sort(out->active.begin(), out->active.end());
  out->kkt = ComputeKkt(qp, inst, out->z, out->lambda);
  out->solved = KktHolds(out->kkt, inst.f);
}

}  // namespace ecodrive
