#pragma once
/// @file The PV → CAV car-following model shared by the world and the tube MPC (SPEC §2).

#include <Eigen/Dense>

#include "lib/config/world_config.h"

namespace ecodrive {

/// Linear car-following model in the state
///   x = [x1, x2] = [s_p − s_c − h·v_c − d0,  v_p − v_c]
/// i.e. x = x_p + H x_c − [d0, 0] with H = [[−1, −h], [0, −1]].
///
/// Nominal:  x̄(k+1) = A x̄(k) + B_c ū_c(k) + B ā_p(k)
/// Actual:   x(k+1)  = A x(k)  + B_c u_c(k)  + B ā_p(k) + w(k)
/// with A = [[1, τ], [0, 1]], B = [τ²/2, τ]ᵀ, B_c = H B = [−τ²/2 − hτ, −τ]ᵀ.
/// The constant offset d0 cancels in the transition because A [d0, 0]ᵀ = [d0, 0]ᵀ.
/// Immutable after construction.
struct CarFollowingModel {
  double tau = 0.5;                ///< step, s
  double headway = 0.5;            ///< h, s
  double standstill_distance = 0;  ///< d0, m
  Eigen::Matrix2d A;               ///< vehicle/state transition
  Eigen::Vector2d B;               ///< input of one vehicle (the PV acceleration enters via B)
  Eigen::Matrix2d H;               ///< x = x_p + H x_c − [d0, 0]
  Eigen::Vector2d Bc;              ///< CAV input matrix H B

  /// Builds A, B, H, B_c from τ, h and d0.
  explicit CarFollowingModel(const DynamicsConfig& config = DynamicsConfig());

  /// x from the PV and CAV positions/speeds.
  Eigen::Vector2d State(double s_p, double v_p, double s_c, double v_c) const {
    return {s_p - s_c - headway * v_c - standstill_distance, v_p - v_c};
  }
  /// Nominal transition A x + B_c u_c + B a_p.
  Eigen::Vector2d Nominal(const Eigen::Vector2d& x, double u_c, double a_p) const {
    return A * x + Bc * u_c + B * a_p;
  }
  /// Actual transition A x + B_c u_c + B a_p + w.
  Eigen::Vector2d Actual(const Eigen::Vector2d& x, double u_c, double a_p,
                         const Eigen::Vector2d& w) const {
    return Nominal(x, u_c, a_p) + w;
  }
  /// The disturbance realised by a transition x → x_next that was predicted with
  /// ā_p: w = x_next − (A x + B_c u_c + B ā_p).
  Eigen::Vector2d RealisedDisturbance(const Eigen::Vector2d& x, double u_c, double a_p_predicted,
                                      const Eigen::Vector2d& x_next) const {
    return x_next - Nominal(x, u_c, a_p_predicted);
  }
};

}  // namespace ecodrive
