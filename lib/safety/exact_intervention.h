#pragma once
/// @file Exact minimal intervention (mpc.objective = min_intervention): u_s = u_L whenever
/// some feasible plan applies u_L, else the achievable input closest to u_L.
///
/// The weighted QP R_l(u_s − u_L)² + ρ J_p(…) (tube_qp.h) alone is not exact: when a row
/// that involves ū₀ is active (stage-0 input bounds, stage-1 state rows, stop / savable
/// rows), moving u_s by δ off u_L costs R_l δ² but can lower ρ J_p by O(δ), so its optimum
/// z₁ applies u₁ ≠ u_L even where a feasible plan applies u_L.
///
/// Method. The applied inputs of feasible plans, {a z + K x : G z ≤ h} with a = [−K, 1, 0…],
/// form an interval, so u_L is achievable iff it lies between two feasible applied inputs.
/// The second solve is the same QP with only its linear term changed, f − dμa with
/// d = sign(u_L − u₁) (H and its factorisations unchanged). In this QP H e_{ū₀} = 2R_l a, so the
/// change moves the R_l term's target to u_L + dS (μ = 2R_l S) and leaves the regulariser
/// as it was. Its value as a function of the applied input, R_l(u − u_L − dS)² + ρΦ(u), is
/// decreasing in direction d on the whole interval as long as 2R_l(S − |u − u_L|) > ρ|Φ'(u)|.
/// Φ is convex and piecewise quadratic, so Φ' is finite at the ends. Then z₂ applies the
/// interval's end in direction d (of the backed-off QP). With S = 10 m/s² (U is 6 m/s²
/// wide) that needs ρ|Φ'| < 8 R_l. A larger S makes the multipliers larger (≈ 2R_l S on the
/// rows that stop the pull): at S = 100 the warm-started second solve failed the back-off
/// check on 2 of 100 test states at N = 50 (both verified at S = 10, and cold). A second
/// solve that is not verified is retried once from a cold start.
/// If u_L lies between u₁ and u₂, z = θz₁ + (1 − θ)z₂ with a z = u_L − K x is feasible
/// (the feasible set is convex). The back-off leaves both (fast-path) points ≥ β/2 inside every
/// row, so rounding cannot push z outside, and G z ≤ h is still checked in floating point
/// with no tolerance before z is used. Otherwise the closer of z₁ and z₂ is kept (z₂: the
/// closest achievable input when u_L lies outside the interval).
/// The combined plan applies u_L; among such plans it is not always the one with the lowest
/// J_p (it is when both solves have the same active set).

#include <Eigen/Dense>

#include <vector>

#include "lib/safety/dual_active_set.h"
#include "lib/safety/tube_qp.h"

namespace ecodrive {

/// How the weighted QP's plan was made exact.
enum class ExactInterventionStep {
  kAlreadyExact,   ///< z₁ applies u_L (within kExactInterventionTolerance): no second solve
  kCombined,       ///< z = θz₁ + (1 − θ)z₂ applies u_L
  kClosest,        ///< u_L not between u₁ and u₂: the closer of z₁, z₂
  kCombinationRejected,  ///< the combination failed G z ≤ h in floating point: the closer of z₁, z₂
  kSecondNotSolved ///< the second solve was not verified: z₁ kept
};

/// |u₁ − u_L| below which z₁ already counts as applying u_L (m/s²; rounding of a z is ~1e-15).
constexpr double kExactInterventionTolerance = 1e-12;
/// S (m/s²): how far beyond u_L the second solve's pull target lies.
constexpr double kExactInterventionPull = 10.0;

struct ExactInterventionResult {
  ExactInterventionStep step = ExactInterventionStep::kAlreadyExact;
  int iterations = 0;  ///< active-set changes of the second solve (and its retry)
};

/// Replaces the verified plan *z (G z ≤ h) of the min_intervention QP by one applying the
/// target a z = `target` = u_L − K x, or the closest achievable (see the file comment).
/// `inst` is the QP instance of z; its f is changed during the second solve and restored
/// exactly. `guess` seeds the second solve (z₁'s active set); `ws` is scratch.
/// Requires qp.objective.min_intervention and r_l > 0 (else nothing is done).
ExactInterventionResult MakeInterventionExact(const CondensedQp& qp, QpInstance* inst, double target,
                                              const std::vector<int>& guess, const DualActiveSetOptions& options,
                                              DualActiveSetWorkspace* ws, Eigen::VectorXd* z);

}  // namespace ecodrive
