#pragma once
/// @file Discrete-time infinite-horizon LQR for a single-input 2-state system.

#include <Eigen/Dense>

namespace ecodrive {

/// Solution of the discrete algebraic Riccati equation (DARE)
///   P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA,
/// with the gain in the sign convention u = K x: K = −(R + BᵀPB)⁻¹ BᵀPA, so that the
/// closed loop is A_K = A + B K.
struct LqrSolution {
  Eigen::RowVector2d K;
  Eigen::Matrix2d P;
  Eigen::Matrix2d AK;            ///< A + B K
  double spectral_radius = 0.0;  ///< ρ(A_K) (< 1: Schur stable)
  double dare_residual = 0.0;    ///< max |DARE(P) − P| entry
  int iterations = 0;
};

/// Solves the DARE by the Riccati recursion from P = Q to its fixed point (converges
/// for stabilisable (A, B) and Q > 0; stopped when an iteration changes P by < 1e-15
/// relative).
/// Throws std::runtime_error if it does not converge or A_K is not Schur stable.
LqrSolution SolveDiscreteLqr(const Eigen::Matrix2d& A, const Eigen::Vector2d& B,
                             const Eigen::Matrix2d& Q, double R);

/// The DARE residual max|Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA − P| of a candidate P.
double DareResidual(const Eigen::Matrix2d& A, const Eigen::Vector2d& B, const Eigen::Matrix2d& Q,
                    double R, const Eigen::Matrix2d& P);

}  // namespace ecodrive
