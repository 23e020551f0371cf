#pragma once
/// @file Offline sets of the tube-based robust MPC (SPEC §9): K, P, Z, X̄, Ū, X_f.

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

#include "lib/config/mpc_config.h"
#include "lib/config/world_config.h"
#include "lib/geometry/invariant_sets.h"
#include "lib/geometry/polyhedron2d.h"
#include "lib/geometry/robust_control_invariant.h"
#include "lib/safety/error_dynamics.h"
#include "lib/safety/lqr.h"

namespace ecodrive {

/// Thrown when the tube sets cannot be built (e.g. W too large for the constraints); the
/// message names the set and by how much it fails.
class TubeSetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything the online QP needs, computed once and verified.
struct TubeSets {
  ErrorDynamics dynamics;
  LqrSolution lqr;                ///< K (u = K x), P, A_K = A + B_c K
  Eigen::Matrix2d Q;              ///< stage cost weight diag(q1, q2)
  double R = 1.0;                 ///< input weight
  Polyhedron2d X;                 ///< state constraints {x1 ≥ x1_min, x2_min ≤ x2 (≤ x2_max if hard)}
  Eigen::Vector2d U;              ///< input constraints [u_min, u_max], m/s²
  Polyhedron2d W;                 ///< disturbance set {‖w‖∞ ≤ c_w}
  Polyhedron2d Z;                 ///< RPI tube cross-section for e = x − x̄ (Raković et al.)
  int z_terms = 0;                ///< s of Z = (1 − α)⁻¹ ⊕_{i<s} A_Kⁱ W
  double z_alpha = 0.0;           ///< α of A_Kˢ W ⊆ α W
  Polyhedron2d Xbar;              ///< X ⊖ Z (same rows as X)
  Eigen::Vector2d Ubar;           ///< U ⊖ K Z = [u_min + h_Z(−Kᵀ), u_max − h_Z(Kᵀ)]
  /// nominal: MPI set of x̄⁺ = A_K x̄ in {x̄ ∈ X̄, K x̄ ∈ Ū};
  /// robust: maximal robust control invariant set of terminal_system inside X̄
  Polyhedron2d Xf;
  int xf_iterations = 0;          ///< iterations to convergence
  /// robust X_f only: x̄⁺ = A x̄ + B_c ū + B a, ū ∈ Ū, a ≥ −terminal_leader_decel
  ScalarInputSystem2d terminal_system;
  // Verification results (all ≤ 0 up to rounding when the construction is right).
  double rpi_violation = 0.0;         ///< max over Z's rows of h_Z(A_Kᵀa) + h_W(a) − b
  double xf_invariance_violation = 0.0;  ///< ≤ 0 iff X_f is (robust control) invariant
  double xf_constraint_violation = 0.0;  ///< how far X_f leaves {X̄, K x ∈ Ū}
};

/// Builds and verifies the sets for `mpc` (weights, bounds, W, ε) and `dynamics` (τ, h).
/// Throws TubeSetError if X̄, Ū or X_f is empty or a verification fails.
TubeSets ComputeTubeSets(const MpcConfig& mpc, const DynamicsConfig& dynamics);

/// The terminal dynamics of the robust X_f: the nominal error with the leader's acceleration
/// a ∈ [−leader_decel, +∞) as the disturbance.
ScalarInputSystem2d TerminalSystem(const TubeSets& s, double leader_decel);
/// Sets s->Xf to the robust terminal set (mpc.terminal_set = TerminalSetKind::kRobust); throws TubeSetError.
void BuildRobustTerminalSet(const MpcConfig& mpc, TubeSets* s);

}  // namespace ecodrive
