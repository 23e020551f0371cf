#pragma once
/// @file Robust control invariance for the 2-D system x⁺ = A x + b u + e a with a bounded
/// input u ∈ [u_lo, u_hi] and a bounded disturbance a ∈ [a_lo, a_hi] (for the tube MPC: the
/// leader's acceleration beyond the horizon entering the nominal car-following error).

#include <Eigen/Dense>

#include "lib/geometry/polyhedron2d.h"

namespace ecodrive {

/// The scalar-input, scalar-disturbance linear system of RobustPreSet.
struct ScalarInputSystem2d {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  ///< input direction
  Eigen::Vector2d e = Eigen::Vector2d::Zero();  ///< disturbance direction
  double u_lo = 0.0, u_hi = 0.0;                ///< input bounds
  double a_lo = 0.0, a_hi = 0.0;                ///< disturbance bounds
};

/// Robust one-step pre-set Pre(S) = {x : ∃u ∈ [u_lo, u_hi] ∀a ∈ [a_lo, a_hi]:
/// A x + b u + e a ∈ S}, exact: the disturbance is removed by the support of e·[a_lo, a_hi]
/// on every row of S, then u by Fourier–Motzkin elimination (one variable, so every pair of
/// a lower and an upper bound on u gives one row). S may be unbounded.
Polyhedron2d RobustPreSet(const ScalarInputSystem2d& sys, const Polyhedron2d& S);

/// Result of MaximalRobustControlInvariantSet.
struct RobustControlInvariantSet {
  Polyhedron2d set;      ///< C_∞ (redundancy removed)
  int iterations = 0;
  bool converged = false;
};

/// The maximal robust control invariant subset of C: C_0 = C, C_{t+1} = C_t ∩ Pre(C_t),
/// stopped at the first t with C_t ⊆ Pre(C_t) (then C_t is robust control invariant and,
/// containing every robust control invariant subset of C, maximal).
RobustControlInvariantSet MaximalRobustControlInvariantSet(const ScalarInputSystem2d& sys,
                                                           const Polyhedron2d& C, int max_iterations);

/// max over the rows of Pre(S) of h_S(a_i) − b_i: ≤ 0 iff S ⊆ Pre(S) (S robust control
/// invariant), else by how much it fails.
double RobustControlInvarianceViolation(const ScalarInputSystem2d& sys, const Polyhedron2d& S);

}  // namespace ecodrive
