#pragma once
/// @file Validation of the deterministic policy during training (train.validation): a fixed
/// set of training-distribution episodes, all stepped together, certified as in training.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/world/leader_profile.h"

namespace ecodrive {

/// u_L = π(obs) for `count` rows of physical observations (row-major, SPEC §7 order).
using PolicyFunction = std::function<void(const float* obs, int count, float* actions)>;

/// Means over the validation episodes.
struct ValidationResult {
  int episodes = 0;
  double mean_return = 0.0;
  double mean_holistic_kj_per_km = 0.0;
  double mean_cav_kj_per_km = 0.0;
  double mean_hdv_kj_per_km = 0.0;
  /// After train.validation.transient_s (SteadyStateTally; NaN if an episode is shorter).
  double mean_holistic_kj_per_km_steady = 0.0;
  double mean_gap_pc_steady = 0.0;  ///< mean over episodes of each one's mean gap, m
  int collisions = 0;             ///< steps with the PV–CAV gap ≤ collision_gap, all episodes
  int constraint_violations = 0;  ///< steps with x ∉ X or u ∉ U
  int fallbacks = 0;              ///< certification fallbacks (rmpc_rl)
  /// The score of train.validation.metric, oriented so that larger is better
  /// (the return, or −holistic kJ/km of the whole episode or of its steady state).
  double score = 0.0;
};

/// Runs the validation episodes of `config.train.validation` for a policy. Episode i has
/// the HDV's T_i (evenly spaced over world.drivers' range), leader profile i mod pool size,
/// the training initial state, and world stream (validation.seed, i): every call replays
/// the same disturbances, so scores of different policies are directly comparable. With
/// train.algorithm = rmpc_rl every action is certified, as in training; with rl a collision
/// ends the episode with the penalty. Nothing of the training run is read or changed.
class PolicyValidator {
 public:
  PolicyValidator(const ExperimentConfig& config, LeaderPoolPtr pool);
  ~PolicyValidator();
  PolicyValidator(const PolicyValidator&) = delete;
  PolicyValidator& operator=(const PolicyValidator&) = delete;

  int episodes() const;
  /// HDV time headway of each validation episode, s.
  const std::vector<double>& time_headways() const;

  ValidationResult Run(const PolicyFunction& policy);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ecodrive
