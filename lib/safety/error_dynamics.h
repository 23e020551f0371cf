#pragma once
/// @file Matrices of the car-following error dynamics used by the tube MPC (SPEC §2).
///
/// The safety room builds them itself from DynamicsConfig (it must not depend on the world
/// room); tests in tests/experiment may cross-check them against lib/world.

#include <Eigen/Dense>

#include "lib/config/world_config.h"

namespace ecodrive {

/// x(k+1) = A x(k) + B_c u_c(k) + B a_p(k) + w(k) with x = [x1, x2] =
/// [s_p − s_c − h v_c − d0, v_p − v_c]:
/// A = [[1, τ], [0, 1]], B = [τ²/2, τ]ᵀ (the PV's input), H = [[−1, −h], [0, −1]],
/// B_c = H B = [−τ²/2 − h τ, −τ]ᵀ (the CAV's input). d0 is a constant offset and
/// does not enter the matrices.
struct ErrorDynamics {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;   ///< input matrix of the PV acceleration a_p
  Eigen::Vector2d Bc;  ///< input matrix of the CAV acceleration u_c
  double tau = 0.0;
  double headway = 0.0;
};

/// The matrices for step τ and headway h of `config`.
ErrorDynamics MakeErrorDynamics(const DynamicsConfig& config);

}  // namespace ecodrive
