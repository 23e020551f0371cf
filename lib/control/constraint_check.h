#pragma once
/// @file Membership in the MPC's constraint sets X and U (SPEC §2), for counting violations.

#include <Eigen/Dense>

#include "lib/config/mpc_config.h"

namespace ecodrive {

/// x ∈ X = {x1 ≥ x1_min, x2_min ≤ x2 (≤ x2_max if mpc.x2_max_hard)}, with a tolerance `tol`
/// (default 1e-9, far below any physical meaning, only to absorb floating-point rounding of
/// the QP). The safe formulation drops x2 ≤ x2_max (not a safety constraint).
inline bool InStateSet(const MpcConfig& c, const Eigen::Vector2d& x, double tol = 1e-9) {
  return x(0) >= c.x1_min - tol && x(1) >= c.x2_min - tol && (!c.x2_max_hard || x(1) <= c.x2_max + tol);
}

/// u ∈ U = [u_min, u_max] (same tolerance).
inline bool InInputSet(const MpcConfig& c, double u, double tol = 1e-9) {
  return u >= c.u_min - tol && u <= c.u_max + tol;
}

}  // namespace ecodrive
