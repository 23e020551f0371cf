#pragma once
/// @file One falsification case: a leader profile and a start state run through the real
/// closed loop (lib/loop's ClosedLoopStep: VecWorld → Controller → tube MPC certificate →
/// VecWorld::Step), and the robustness of the safety claims on it.

#include <cstdint>
#include <memory>

#include "lib/config/experiment_config.h"
#include "lib/control/controller.h"
#include "lib/falsify/start_state.h"
#include "lib/safety/tube_mpc.h"
#include "lib/world/leader_profile.h"

namespace ecodrive {

/// The robustness of one case (S-TaLiRo's sense: negative means the claim is broken).
struct CaseRobustness {
  double min_gap = 0.0;          ///< smallest true bumper gap s_p − s_c at the samples k = 0…K, m
  int min_gap_step = 0;          ///< the k of min_gap
  /// min_gap − (collision_gap + mpc.brake_savable_margin): the invariant's own margin; it is
  /// ≤ −brake_savable_margin exactly when a collision (gap ≤ collision_gap) happened.
  double gap_robustness = 0.0;
  bool collision = false;
  /// Largest signed distance of x(k+1) outside X (x1_min − x1, x2_min − x2 and, with
  /// x2_max_hard, x2 − x2_max; > 0: outside) over the certified steps whose realised w (the
  /// tube monitor's, on the measured states) is in W; −inf when there is no such step.
  double x_excursion = 0.0;
  int steps = 0;
  int certified_steps = 0;       ///< status certified
  int certified_in_W = 0;        ///< of those, with w ∈ W (the steps x_excursion is over)
  int w_outside_W = 0;           ///< monitored steps (any status) with w ∉ W
};

/// Runs `profile` from `start` with `controller` in a one-env VecWorld built from
/// `config.world` (the arm's predictor, noise mode and d0 already set), world seed `seed`,
/// for config.world.episode_steps steps. `mpc` is the controller's certification model
/// (the tube monitor's W and the state set X come from it).
CaseRobustness RunFalsificationCase(const ExperimentConfig& config, const LeaderProfile& profile,
                                    const StartState& start, Controller& controller, const TubeMpc& mpc,
                                    std::uint64_t seed);

/// The signed distance of x outside X (see CaseRobustness::x_excursion).
double DistanceOutsideStateSet(const MpcConfig& mpc, const Eigen::Vector2d& x);

}  // namespace ecodrive
