#pragma once
/// @file The condensed tube-MPC QP's data (tube_qp.h builds it, staged_rows.h multiplies
/// with its rows, the solvers read it): H, f, G, h and the rows in stage form.

#include <Eigen/Dense>

#include <vector>

namespace ecodrive {

/// What a constraint row constrains (for active-set shifting and reporting).
enum class QpRowKind { kState, kInput, kTerminal, kTube, kStop, kSavable };

/// The cost's pull towards the RL action u_L (r_l = 0: none, the pure RMPC).
struct QpObjective {
  double r_l = 0.0;
  /// false: the paper's R_l(ū_0 − u_L)²; true: R_l(u_s − u_L)² plus ρ J_p (see the file
  /// comment), ρ = regularizer > 0.
  bool min_intervention = false;
  double regularizer = 0.0;
};

/// Immutable condensed QP data for one objective.
struct CondensedQp {
  int N = 0;            ///< horizon
  int n = 0;            ///< number of variables N + 2
  int m = 0;            ///< number of inequality rows
  QpObjective objective;
  Eigen::MatrixXd H;    ///< n×n Hessian (of ½zᵀHz)
  Eigen::MatrixXd Fa;   ///< n×N: gradient part F_a ā
  // The pull target t (u_L, or u_L − K x for min_intervention) enters f = F_a ā + t f_t and
  // c0 = w_c Σ c_iᵀQ̄_ic_i + t² c_tt + t (c_ta · ā).
  Eigen::VectorXd f_t;       ///< n
  Eigen::RowVectorXd c_ta;   ///< N
  double c_tt = 0.0;
  double w_c = 1.0;
  Eigen::RowVector2d K = Eigen::RowVector2d::Zero();  ///< the tube's feedback (t = u_L − K x)
  Eigen::MatrixXd Ca2;  ///< N+1 blocks: rows 2i..2i+1 = C_i (2(N+1)×N)
  Eigen::MatrixXd S;    ///< 2(N+1)×n: rows 2i..2i+1 = S_i
  Eigen::MatrixXd Qbar; ///< 2(N+1)×2(N+1) block-diagonal state weights (Q…Q, P)
  Eigen::MatrixXd G;    ///< m×n
  Eigen::VectorXd h0;   ///< m
  Eigen::MatrixXd Ha;   ///< m×N
  Eigen::MatrixX2d Hx;  ///< m×2
  std::vector<QpRowKind> row_kind;  ///< per row
  std::vector<int> row_stage;       ///< per row: stage i (tube/terminal rows: 0 / N)
  int rows_per_stage = 0;           ///< rows of X̄ per stage
  int input_offset = 0;             ///< first ū row
  int terminal_offset = 0;          ///< first X_f row
  int tube_offset = 0;              ///< first tube row
  int stop_row = -1;                ///< index of the stop row (−1: none)
  int savable_row = -1;             ///< index of the savable row (−1: none)
  double tau = 0.0;                 ///< τ (the stop row's v_c/τ)
  // The rows in stage form, for products in O(m + N) instead of O(m·n) (staged_rows.h):
  // row r of G z + (−H_a ā) is row_a_r·x̄_{s} + row_b_r·ū_{s}, s = row_stage[r], with x̄ the
  // nominal states of (z, ā) by x̄_{i+1} = A x̄_i + B_c ū_i + B ā_i.
  Eigen::Matrix2d A;
  Eigen::Vector2d Bc, B;
  Eigen::MatrixX2d row_a;           ///< m×2 (0 for input rows)
  Eigen::VectorXd row_b;            ///< m (±1 for input rows, −1 stop row, +1 savable row, else 0)
  Eigen::VectorXd G_row_l1;         ///< ‖G_r‖₁ (the back-off margins' scale)
  // Factorisations shared by every solve (the fast path).
  Eigen::LLT<Eigen::MatrixXd> H_llt;
  Eigen::MatrixXd Hinv;      ///< H⁻¹
  Eigen::MatrixXd HinvGt;    ///< H⁻¹ Gᵀ (n×m)
  Eigen::MatrixXd M;         ///< G H⁻¹ Gᵀ (m×m), the dual Hessian

  /// Row index of the same constraint one step later in the horizon (what the row becomes
  /// when the plan is shifted), or −1 if it has no successor.
  int ShiftedRow(int row) const;
};

}  // namespace ecodrive
