#pragma once
/// @file Invariant-set algorithms for 2-D linear systems x⁺ = A x (+ w).

#include <Eigen/Dense>

#include "lib/geometry/polyhedron2d.h"

namespace ecodrive {

/// Result of the Raković et al. (2005) outer approximation of the minimal RPI set.
struct MrpiApproximation {
  Polyhedron2d set;     ///< Z = (1 − α)⁻¹ ⊕_{i=0}^{s−1} Aⁱ W (redundancy removed)
  int s = 0;            ///< number of Minkowski terms
  double alpha = 0.0;   ///< Aˢ W ⊆ α W
  /// ε-guarantee: F_∞ ⊆ Z ⊆ F_∞ ⊕ 𝔹_∞(ε) with F_∞ the exact minimal RPI set.
  double epsilon = 0.0;
};

/// Raković, Kerrigan, Kouramas, Mayne (2005), "Invariant approximations of the minimal
/// robust positively invariant set", IEEE TAC 50(3), Algorithm 1: the smallest s with
/// α°(s) ≤ ε / (ε + M(s)), where α°(s) = max_j h_W((Aˢ)ᵀ f_j)/g_j and
/// M(s) = max_d Σ_{i<s} h_W((Aⁱ)ᵀ (±e_d)); then Z = (1 − α)⁻¹ F_s is an RPI outer
/// ε-approximation (in ‖·‖∞) of the mRPI set.
/// @param A Schur-stable matrix, @param W bounded polytope containing 0 in its interior
/// (W = {f_jᵀ w ≤ g_j}, g_j > 0). Throws std::invalid_argument otherwise, or
/// std::runtime_error if no s ≤ max_s qualifies.
MrpiApproximation MinimalRpiOuterApproximation(const Eigen::Matrix2d& A, const Polyhedron2d& W,
                                               double epsilon, int max_s = 2000);

/// max_i (h_Z(Aᵀ a_i) + h_W(a_i) − b_i) over the rows of Z: ≤ 0 iff A Z ⊕ W ⊆ Z
/// (Z robust positively invariant), else by how much it fails.
double RpiViolation(const Eigen::Matrix2d& A, const Polyhedron2d& Z, const Polyhedron2d& W);

/// Result of the Gilbert–Tan iteration.
struct MaximalInvariantSet {
  Polyhedron2d set;      ///< O_∞ (redundancy removed)
  int iterations = 0;    ///< t* with O_{t*} = O_{t*+1}
  bool converged = false;
};

/// Maximal positively invariant set of x⁺ = A x inside C = {G x ≤ g} (Gilbert & Tan 1991):
/// O_t = {x : G Aⁱ x ≤ g, i = 0..t}, stopped at the first t with O_t ⊆ O_{t+1} (then
/// O_t = O_∞). Finitely determined for Schur-stable A and bounded C with 0 in its interior.
MaximalInvariantSet MaximalPositivelyInvariantSet(const Eigen::Matrix2d& A, const Polyhedron2d& C,
                                                  int max_iterations);

/// max_i (h_O(Aᵀ a_i) − b_i): ≤ 0 iff A O ⊆ O.
double InvarianceViolation(const Eigen::Matrix2d& A, const Polyhedron2d& O);

}  // namespace ecodrive
