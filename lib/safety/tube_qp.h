#pragma once
/// @file The condensed tube-MPC quadratic program (SPEC §9) as dense matrices.
///
/// Decision z = [x̄(0|k); ū(0|k) … ū(N−1|k)] ∈ ℝ^{N+2}. The nominal states are affine in
/// z and in the predictions ā = [ā_p(0|k) … ā_p(N−1|k)]:
///   x̄_i = S_i z + C_i ā,   S_i = [Aⁱ, A^{i−1}B_c, …, B_c, 0…],  C_i = [A^{i−1}B, …, B, 0…].
/// The paper's cost (mpc.objective = paper) J_p(z) + R_l(ū_0 − u_L)², with
/// J_p = Σ_{i<N} x̄_iᵀQx̄_i + ū_iᵀRū_i + x̄_NᵀPx̄_N, becomes
///   ½ zᵀ H z + fᵀ z + c0,   f = F_a ā + t f_t,   t = u_L, f_t = −2 R_l e_{u0}.
/// The minimal-intervention cost (mpc.objective = min_intervention) penalises the applied
/// input u_s = a z + K x(k), a = [−K, 1, 0…]:
///   R_l (u_s − u_L)² + ρ J_p(P z + e_{u0} t),   t = u_L − K x(k),  P = I − e_{u0} aᵀ.
/// P z + e_{u0} t is the same plan with ū_0 moved so that its applied input is u_L, so the
/// regulariser (ρ = mpc.intervention_regularizer) does not depend on u_s: where no active
/// row involves u_s, u_s = u_L exactly; it makes H positive definite and chooses the
/// paper's plan among those applying u_L. (Where such a row is active this optimum can miss
/// u_L: exact_intervention.h makes the applied input exact.) Then
/// f = ρPᵀF_a ā + t (ρPᵀH_p e − 2R_l a).
/// and all constraints become G z ≤ h, h = h0 + H_a ā + H_x x(k), with rows
///   [X̄ rows of x̄_i, i = 0..N−1] [ū_i ≤ ū_max, −ū_i ≤ −ū_min] [X_f rows of x̄_N] [tube rows]
///   [stop row, if mpc.stop_aware] [savable row, if mpc.brake_savable]
/// where the tube constraint x(k) ∈ x̄_0 ⊕ Z reads −F_Z x̄_0 ≤ g_Z − F_Z x(k), the stop
/// row u_s = ū_0 + K(x − x̄_0) ≥ −v_c/τ reads K x̄_0 − ū_0 ≤ v_c/τ + K x(k), and the
/// savable row u_s ≤ u_sav (brake_backup.h) reads ū_0 − K x̄_0 ≤ u_sav − K x(k).
/// H is positive definite (Q, R, P > 0), so the QP is strictly convex with a unique optimum.

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <vector>

#include "lib/safety/condensed_qp.h"
#include "lib/safety/tube_sets.h"

namespace ecodrive {

/// The optional rows on the applied input u_s, whose bounds come with each request.
struct AppliedInputRows {
  bool stop = false;     ///< u_s ≥ −v_c/τ (mpc.stop_aware)
  bool savable = false;  ///< u_s ≤ u_sav (mpc.brake_savable)
};

/// Builds the condensed QP for `sets`, horizon N and `objective`, with the applied-input
/// rows `rows`. Throws std::invalid_argument for min_intervention without ρ > 0.
CondensedQp BuildCondensedQp(const TubeSets& sets, int N, const QpObjective& objective, AppliedInputRows rows);

/// The objective of the RL-pull QP that `mpc` configures (mpc.objective, r_l, ρ).
QpObjective RlObjective(const MpcConfig& mpc);

/// The stop row's right-hand side when the CAV's speed is not given: u_s ≥ −1e3 m/s², far
/// below U, so the row can never be active.
constexpr double kStopRowInactiveSpeed = 1e3;
/// The savable row's bound when it does not apply (v_c unknown): u_s ≤ 1e3 m/s², never active.
constexpr double kSavableRowInactiveBound = 1e3;

/// Per-request data of the QP: f and h for measured x, predictions ā and RL action u_L
/// (ignored when qp.objective.r_l = 0); c0 is the constant of the cost.
struct QpInstance {
  Eigen::VectorXd f;
  Eigen::VectorXd h;
  double c0 = 0.0;
  Eigen::VectorXd free_states;  ///< C ā: the nominal states of z = 0 (2(N+1))
};

/// Fills `out` (reusing its storage) for one request; v_c (m/s, ≥ 0) is the CAV's speed
/// of the stop row and u_savable the savable row's bound (each ignored without its row).
void MakeQpInstance(const CondensedQp& qp, const Eigen::Vector2d& x, const Eigen::VectorXd& ap, double u_l,
                    double v_c, double u_savable, QpInstance* out);

}  // namespace ecodrive

namespace ecodrive {

/// The same QP in its sparse (uncondensed) form for Ipopt: y = [x̄_0 … x̄_N, ū_0 … ū_{N−1}],
/// equality rows x̄_{i+1} − A x̄_i − B_c ū_i = B ā_i, then the X̄ rows of x̄_i (i < N), the
/// X_f rows of x̄_N and the tube rows −F_Z x̄_0 ≤ g_Z − F_Z x; ū bounds are variable bounds.
/// The objective is written on the states directly (not condensed): for min_intervention
/// with δ = u_L − u_s = t + dᵀy (d: +K on x̄_0, −1 on ū_0) and the sensitivity
/// g_i = A^{i−1}B_c of x̄_i to ū_0, J_p of the plan with ū_0 + δ is
/// J_p(y) + 2δ s + γδ², s = Σ_{i≥1} g_iᵀQ_i x̄_i + Rū_0, γ = Σ_{i≥1} g_iᵀQ_ig_i + R.
struct SparseTubeQp {
  int N = 0, n = 0, m = 0;
  int eq_rows = 0;       ///< first 2N rows are the dynamics
  int tube_offset = 0;   ///< first tube row
  int stop_row = -1;     ///< the stop row K x̄_0 − ū_0 ≤ v_c/τ + K x (−1: none)
  int savable_row = -1;  ///< the savable row ū_0 − K x̄_0 ≤ u_sav − K x (−1: none)
  std::vector<Eigen::Triplet<double>> H_pure, H_rl, G;
  Eigen::VectorXd f_t;   ///< the RL QP's linear term per unit pull target t (f = t f_t)
  bool min_intervention = false;  ///< t = u_L − K x (else t = u_L)
  Eigen::VectorXd g_upper0;  ///< constant part of the upper bounds (inequalities)
  Eigen::VectorXd lb, ub;
  Eigen::MatrixX2d tube_A;   ///< F_Z (rows of Z)
};

SparseTubeQp BuildSparseTubeQp(const TubeSets& sets, int N, const QpObjective& rl_objective, AppliedInputRows rows);

}  // namespace ecodrive
