#pragma once
/// @file The clairvoyant bound (issue 24 item 2): given the leader's whole trajectory and the
/// noise-free IDM follower, the CAV inputs u_c(0..N−1) of minimum holistic consumption
/// (CAV kJ/km + HDV kJ/km; or the CAV's alone, follower_weight = 0) subject to X, U, the stop row and a time-gap band, solved by Ipopt
/// with exact sparse first and second derivatives (README.md of this room).

#include <limits>
#include <string>
#include <vector>

#include "lib/bound/smooth_models.h"
#include "lib/config/mpc_config.h"
#include "lib/config/world_config.h"
#include "lib/world/vec_world.h"

namespace ecodrive::bound {

/// The time-gap band (r_t = 0): s_pc(k) ≤ time_gap_max·v_c(k) + standstill_gap for k ≥ start_step.
/// At standstill the world's r_t band is gap ≤ 0, which X forbids for d0 > 2 m: hence the
/// standstill allowance. The evaluation starts at s_pc(0) = 15 m, which behind a stopped leader
/// is outside the band and cannot be closed in one step: hence the start step.
struct TimeGapBand {
  double time_gap_max = 2.5;    ///< s
  double standstill_gap = 5.0;  ///< m
  int start_step = 0;
};

/// The CAV–HDV gap the bound keeps by default, m: above the IDM's gap guard (0.1 m), so that
/// the guard's kink is never reached.
constexpr double kDefaultMinGapCh = 0.5;

/// One instance: the leader's trajectory s_p(k), v_p(k), k = 0..N, and the constraints.
struct BoundProblem {
  DynamicsConfig dynamics;  ///< τ, h, d0
  MpcConfig mpc;            ///< X (x1_min, x2_min, x2_max) and U (u_min, u_max) on x = [s_pc − h v_c − d0, v_p − v_c]
  TimeGapBand band;
  IdmConfig idm;
  double time_headway = 1.2;  ///< the HDV's T, s
  EnergyConfig energy;
  PhysicalState start{0, 0, 0, 0, 0, 0};  ///< all three vehicles at k = 0 (s_p, v_p as s_p[0], v_p[0])
  std::vector<double> s_p, v_p;           ///< PV at k = 0..N (size N + 1)
  double min_gap_ch = kDefaultMinGapCh;  ///< CAV–HDV gap kept ≥ this (> world.idm.gap_guard), m
  IdmSmoothing smoothing;
  /// Weight of the HDV's kJ/km in the objective: 1 holistic, 0 the CAV alone (the HDV is then
  /// still simulated behind the CAV, and the CAV–HDV gap row still holds).
  double follower_weight = 1.0;
  /// If finite: v_c(N) is fixed to this, m/s (a window that must end at a given speed: no energy
  /// bought back by ending slower). It must lie within X's speed rows at N.
  double terminal_speed_c = std::numeric_limits<double>::quiet_NaN();

  int steps() const { return static_cast<int>(s_p.size()) - 1; }
};

struct BoundOptions {
  double tol = 1e-7;
  int max_iter = 3000;
  int print_level = 0;
  /// Starting CAV inputs (size N; empty: an IDM CAV with T = 1.5 s, clipped to U and the stop row).
  std::vector<double> u_start;
};

struct BoundSolution {
  std::vector<double> u;            ///< CAV acceleration u_c(k), k = 0..N−1
  std::vector<double> a_h;          ///< the NLP's (smoothed-model) HDV acceleration
  double objective_kj_per_km = 0;   ///< holistic kJ/km of the NLP's (smoothed) model
  std::string status;               ///< Ipopt's ApplicationReturnStatus, e.g. "Solve_Succeeded"
  bool solved = false;              ///< Solve_Succeeded or Solved_To_Acceptable_Level
  int iterations = 0;
  double seconds = 0;
};

/// Checks the problem (sizes, finite values) and solves it. std::invalid_argument on bad input.
BoundSolution SolveClairvoyantBound(const BoundProblem& problem, const BoundOptions& options = BoundOptions());

/// The NLP's functions at a full variable vector (for derivative tests): layout per step k,
/// 6 variables [u_k, a_k, s_c(k+1), v_c(k+1), s_h(k+1), v_h(k+1)].
class BoundNlpFunctions {
 public:
  explicit BoundNlpFunctions(const BoundProblem& problem);
  int num_variables() const;
  int num_constraints() const;
  double Objective(const std::vector<double>& x) const;
  std::vector<double> ObjectiveGradient(const std::vector<double>& x) const;
  std::vector<double> Constraints(const std::vector<double>& x) const;
  /// Dense Jacobian, row-major [num_constraints × num_variables].
  std::vector<double> DenseJacobian(const std::vector<double>& x) const;
  /// Dense Hessian of σ f + Σ λ_r g_r (full symmetric), [n × n].
  std::vector<double> DenseLagrangianHessian(const std::vector<double>& x, double sigma,
                                             const std::vector<double>& lambda) const;
  /// The variable vector of a forward simulation of the smoothed model under inputs u.
  std::vector<double> Simulate(const std::vector<double>& u) const;

 private:
  BoundProblem p_;
};

}  // namespace ecodrive::bound
