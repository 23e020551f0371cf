#pragma once
/// @file Fast path of the certification QP: an active-set solver on the condensed QP
///   min ½zᵀHz + fᵀz  s.t.  Gz ≤ h   (H ≻ 0, any number and kind of rows),
/// warm-started from a guessed active set, with three possible outcomes, each checked
/// directly on (H, f, G, h) before it is reported:
///
/// * solved: z satisfies G z ≤ h in floating point with no tolerance (h − G z ≥ 0 as
///   computed by ComputeKkt), ‖z‖∞ ≤ z_bound, and (z, λ) are a KKT point, within the
///   KktTolerances, of the QP with h backed off to h_b = h − β, β_r = backoff·(|h_r| +
///   ‖G_r‖₁) (relative, so invariant under row scaling). A KKT point of a strictly convex
///   QP is its unique optimum, so z is the optimum of a QP whose feasible set lies inside the
///   original one by at most β, and it is feasible for the original exactly.
/// * infeasible: a Farkas certificate δ ≥ 0 was verified (VerifyFarkas) against the original
///   h: no z with ‖z‖∞ ≤ z_bound satisfies G z ≤ h.
/// * neither (iteration cap, rank trouble, or the certificate holds only for h_b): the
///   caller must not use z; it falls back. Never a wrong answer.
///
/// Method: a Lawson–Hanson / Goldfarb–Idnani dual active set on
///   min_{λ ≥ 0} q(λ) = ½ λᵀ M λ − s0ᵀ λ,   M = G H⁻¹ Gᵀ,  s0 = G z_u − h_b,  z_u = −H⁻¹ f,
/// with z(λ) = z_u − H⁻¹Gᵀλ and ∇q(λ) = h_b − G z(λ) (the slacks). Warm start: the guess's
/// independent rows; the row with the most negative equality-constrained multiplier μ is
/// dropped, one at a time, until μ > 0 (λ = μ is then working-set optimal and dual
/// feasible). Then: add a violated row, move λ towards the new
/// working-set minimiser and drop rows that reach 0; a dependent row with no blocking
/// multiplier gives the Farkas direction δ = (−M_PP⁻¹M_Pj on P, 1 on j). Every added row is
/// violated at the current λ, so q decreases strictly, no working set repeats and the method
/// is finite. Full slack passes cost O(m·k); between them only the 8 most violated rows of
/// the last pass are re-evaluated. The factor of M_PP is updated in O(k²) (row appends,
/// Givens deletions). Every active-set change counts towards max_iterations; hitting it gives
/// "neither".

#include <Eigen/Dense>

#include <vector>

#include "lib/safety/tube_qp.h"

namespace ecodrive {

/// Residuals of the KKT conditions of a candidate (z, λ) for the backed-off QP.
struct KktResiduals {
  double primal = 0.0;          ///< max(G z − h, 0) against the original h (accepted: exactly 0)
  double primal_backed_off = 0.0;  ///< max_r ((G z − h_b)_r − β_r/2, 0) (accepted: 0)
  double dual = 0.0;            ///< max(−λ, 0)
  double stationarity = 0.0;    ///< ‖H z + f + Gᵀ λ‖∞
  double complementarity = 0.0; ///< max |λᵢ (h_b − G z)ᵢ|
  double lambda_max = 0.0;      ///< ‖λ‖∞ (scale of the rounding in the two above)
  double z_max = 0.0;           ///< ‖z‖∞
};

/// Tolerances of the verification: stationarity relative to 1 + max(‖f‖∞, ‖λ‖∞) and
/// complementarity relative to 1 + ‖λ‖∞ (multipliers reach 10⁴ when many stages are active,
/// and rounding scales with them). Primal feasibility has no tolerance (see the file comment).
struct KktTolerances {
  double dual = 0.0;
  double stationarity = 1e-8;
  double complementarity = 1e-8;
};

/// Options of the solver.
struct DualActiveSetOptions {
  int max_iterations = 300;    ///< cap on active-set changes (then "neither")
  double backoff = 1e-9;       ///< β_r = backoff·(|h_r| + ‖G_r‖₁)
  double z_bound = 1e6;        ///< the box ‖z‖∞ ≤ z_bound of the infeasibility statement
  KktTolerances kkt;
};

/// β_r = backoff·(|h_r| + ‖G_r‖₁) for every row.
Eigen::VectorXd BackoffMargins(const CondensedQp& qp, const Eigen::VectorXd& h, double backoff);

/// Computes the residuals directly from the QP data; `beta` are the back-off margins.
KktResiduals ComputeKkt(const CondensedQp& qp, const QpInstance& inst, const Eigen::VectorXd& beta,
                        const Eigen::VectorXd& z, const Eigen::VectorXd& lambda);
/// Whether the residuals are acceptable: primal residuals exactly 0, ‖z‖∞ ≤ z_bound,
/// the others within `tol`.
bool KktHolds(const KktResiduals& r, const Eigen::VectorXd& f, double z_bound, const KktTolerances& tol = {});

/// Whether δ proves that no z with ‖z‖∞ ≤ R satisfies G z ≤ h. With δ⁺ = max(δ, 0) (exact),
/// r = Gᵀδ⁺ and s = hᵀδ⁺, every feasible z gives −R‖r‖₁ ≤ rᵀz = δ⁺ᵀGz ≤ s, so
/// s + R‖r‖₁ < 0 is a proof. The test is done on the computed r̂, ŝ with the standard
/// bound on their rounding error, |fl(Σ xᵢ) − Σ xᵢ| ≤ γ_k Σ|xᵢ|, γ_k = k·u/(1 − k·u),
/// u = 2⁻⁵³: ŝ + γ(|h|ᵀδ⁺) + R Σⱼ(|r̂ⱼ| + γ(|G|ᵀδ⁺)ⱼ) < 0 with γ = 2γ_{m+1} (rounding of
/// the bound itself included). Invariant under positive row scaling (δ scales inversely).
bool VerifyFarkas(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const Eigen::VectorXd& delta, double R);

/// Scratch storage of the fast path (one per thread).
struct DualActiveSetWorkspace {
  Eigen::VectorXd zu, s0, beta, hb, slack, lambda_p, mu, tmp, z, xs;
  Eigen::MatrixXd L;      ///< Cholesky factor of M_PP (top-left k×k)
  Eigen::VectorXd w;      ///< L⁻¹ s0_P (head k)
  int k = 0;              ///< working-set size
  std::vector<int> rows;  ///< working-set rows, in factor order
  std::vector<int> order;  ///< scratch (violated rows)
};

/// Outcome of the fast path.
struct DualActiveSetResult {
  bool solved = false;         ///< a verified optimum (see the file comment)
  /// A verified Farkas certificate: no z with ‖z‖∞ ≤ z_bound satisfies G z ≤ h.
  bool infeasible = false;
  bool iteration_cap = false;  ///< stopped at max_iterations (then neither of the above)
  int iterations = 0;          ///< active-set changes
  Eigen::VectorXd z;           ///< n
  Eigen::VectorXd lambda;      ///< m (zero off the active set)
  std::vector<int> active;     ///< rows with λ > 0, ascending
  KktResiduals kkt;
};

/// Runs the solver from the rows `guess` (may be empty or wrong).
void SolveDualActiveSet(const CondensedQp& qp, const QpInstance& inst, const std::vector<int>& guess,
                        const DualActiveSetOptions& options, DualActiveSetWorkspace* ws,
                        DualActiveSetResult* out);

}  // namespace ecodrive
