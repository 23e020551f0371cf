#pragma once
/// @file Fast path of the certification QP: a dual active-set method on the condensed QP,
/// warm-started from a guessed active set and verified by the KKT conditions.
///
/// The QP min ½zᵀHz + fᵀz s.t. Gz ≤ h (H ≻ 0) has the dual
///   min_{λ ≥ 0} q(λ) = ½ λᵀ M λ − s0ᵀ λ,   M = G H⁻¹ Gᵀ,  s0 = G z_u − h,  z_u = −H⁻¹ f,
/// with z(λ) = z_u − H⁻¹Gᵀλ and ∇q(λ) = h − G z(λ) (the primal slacks). The bound-
/// constrained dual is solved by a Lawson–Hanson (NNLS-type) active-set iteration: add the
/// most violated primal row, solve M_PP λ_P = s0_P, step back along the segment when a
/// multiplier would turn negative. q decreases strictly, so no active set repeats and the
/// iteration is finite; it stops when every slack is ≥ −tol.
///
/// Why the answer is the optimum: at exit the point (z, λ) satisfies the KKT conditions
/// of the primal (stationarity Hz + f + Gᵀλ = 0 by construction, λ ≥ 0, Gz ≤ h,
/// λᵢ(h − Gz)ᵢ = 0). For a convex QP the KKT conditions are sufficient for global
/// optimality, and H ≻ 0 makes the optimum unique. VerifyKkt recomputes these residuals
/// directly from (H, f, G, h) — independent of how λ was found — and only a verified
/// point is used; anything else (rank-deficient active rows, iteration cap, infeasible QP)
/// goes to Ipopt.

#include <Eigen/Dense>

#include <vector>

#include "lib/safety/tube_qp.h"

namespace ecodrive {

/// Residuals of the KKT conditions of a candidate (z, λ).
struct KktResiduals {
  double primal = 0.0;          ///< max(G z − h, 0)
  double dual = 0.0;            ///< max(−λ, 0)
  double stationarity = 0.0;    ///< ‖H z + f + Gᵀ λ‖∞
  double complementarity = 0.0; ///< max |λᵢ (h − G z)ᵢ|
  double lambda_max = 0.0;      ///< ‖λ‖∞ (scale of the rounding in the two above)
};

/// Tolerances of the verification: primal in the units of h (m, m/s, m/s²); stationarity
/// relative to 1 + max(‖f‖∞, ‖λ‖∞) and complementarity relative to 1 + ‖λ‖∞ (multipliers
/// reach 10⁴ when many stages are active, and rounding scales with them).
struct KktTolerances {
  double primal = 1e-8;
  double dual = 0.0;
  double stationarity = 1e-8;
  double complementarity = 1e-8;
};

/// Computes the residuals directly from the QP data.
KktResiduals ComputeKkt(const CondensedQp& qp, const QpInstance& inst, const Eigen::VectorXd& z,
                        const Eigen::VectorXd& lambda);
/// Whether the residuals are within `tol`.
bool KktHolds(const KktResiduals& r, const Eigen::VectorXd& f, const KktTolerances& tol = {});

/// Scratch storage of the fast path (one per thread).
struct DualActiveSetWorkspace {
  Eigen::VectorXd zu, s0, slack, lambda_p, mu, tmp;
  Eigen::MatrixXd L;      ///< Cholesky factor of M_PP (top-left k×k)
  int k = 0;              ///< working-set size
  std::vector<int> rows;  ///< working-set rows, in factor order
};

/// Outcome of the fast path.
struct DualActiveSetResult {
  bool solved = false;         ///< converged and KKT verified
  /// A verified Farkas certificate δ ≥ 0, Gᵀδ = 0, hᵀδ < 0 was found: the QP is infeasible.
  bool infeasible = false;
  int iterations = 0;          ///< active-set changes
  Eigen::VectorXd z;           ///< n
  Eigen::VectorXd lambda;      ///< m (zero off the active set)
  std::vector<int> active;     ///< rows with λ > 0, ascending
  KktResiduals kkt;
};

/// Runs the dual active-set iteration from the rows `guess` (may be empty or wrong).
void SolveDualActiveSet(const CondensedQp& qp, const QpInstance& inst, const std::vector<int>& guess,
                        int max_iterations, DualActiveSetWorkspace* ws, DualActiveSetResult* out);

}  // namespace ecodrive
