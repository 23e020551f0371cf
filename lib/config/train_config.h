#pragma once
/// @file Config of a training run: algorithm, length, vectorisation, checkpoints.

#include <array>
#include <cstdint>
#include <string>

#include "lib/config/bounds.h"
#include "lib/config/config_choice.h"
#include "lib/config/controller_names.h"
#include "lib/config/world_config.h"

namespace ecodrive {

/// train.validation.metric: what chooses the best policy (YAML words in ChoiceWords).
enum class ValidationMetric { kReturn, kHolisticKjPerKm, kHolisticKjPerKmSteady };
constexpr std::array<ChoiceWord<ValidationMetric>, 3> ChoiceWords(ValidationMetric) {
  return {{{ValidationMetric::kReturn, "return"},
           {ValidationMetric::kHolisticKjPerKm, "holistic_kj_per_km"},
           {ValidationMetric::kHolisticKjPerKmSteady, "holistic_kj_per_km_steady"}}};
}

/// train.algorithm: the policy trained certified (rmpc_rl) or unfiltered (rl) (YAML words in ChoiceWords).
enum class TrainAlgorithm { kRmpcRl, kRl };
constexpr std::array<ChoiceWord<TrainAlgorithm>, 2> ChoiceWords(TrainAlgorithm) {
  return {{{TrainAlgorithm::kRmpcRl, controller_names::kRmpcRl}, {TrainAlgorithm::kRl, controller_names::kRl}}};
}

/// train.stored_action: the action stored in the replay buffer (YAML words in ChoiceWords).
enum class StoredAction { kUL, kUs };
constexpr std::array<ChoiceWord<StoredAction>, 2> ChoiceWords(StoredAction) {
  return {{{StoredAction::kUL, "u_L"}, {StoredAction::kUs, "u_s"}}};
}

struct CheckpointConfig {
  int every_episodes = 100;  ///< a checkpoint each time this many episodes completed
  int keep = 3;              ///< newest checkpoints kept on disk

  template <class V>
  void Visit(V& v) {
    v.Field("every_episodes", every_episodes, AtLeast(1));
    v.Field("keep", keep, AtLeast(1));
  }
};

/// Periodic validation of the deterministic policy during training, to keep the best one.
/// TD3's policy keeps moving after it has converged (the r_t cliff at TG = 2.5 s can push a
/// late policy off a good optimum), so the run also exports the policy that scored best on
/// a fixed validation set drawn from the training distribution (never the evaluation cases).
struct ValidationConfig {
  int every_episodes = 0;  ///< validate each time this many episodes completed (0: never)
  /// Validation episodes: `cases` drivers with T evenly spaced over world.drivers'
  /// [time_headway_min, time_headway_max] (0: world.drivers.count, the training population),
  /// the training leader and initial state, no exploration noise, certified as in training.
  int cases = 0;
  /// What "best" means: the mean episode return (the quantity TD3 maximises), the mean
  /// holistic consumption (lower is better), or the mean holistic consumption in steady
  /// state, i.e. without the first `transient_s` seconds (the evaluation's
  /// holistic_kj_per_km_steady; the whole-episode figure rewards the start transient from
  /// s_pc(0)). A validation with a collision or a constraint violation is never the best.
  ValidationMetric metric = ValidationMetric::kReturn;
  /// Seconds at the start of each validation episode left out of the steady-state metric
  /// and of the gap bound below (the evaluation's eval.transient_s).
  double transient_s = 10.0;
  /// Guard against a policy that saves energy by dropping back from the leader: a
  /// validation whose mean PV–CAV gap after `transient_s` (over all steps of all episodes)
  /// exceeds this is never the best (m; 0: no bound).
  double max_mean_gap_pc = 0.0;
  /// Validations before this many finished episodes are logged but never chosen as the best
  /// (early, still exploring policies can score well on one term of the reward).
  int start_episode = 0;
  /// Seed of the validation world; every validation replays the same disturbances.
  std::int64_t seed = 424242;
  /// Also write every validated policy to RUN_DIR/validated/ep-<episodes>.pt (~140 kB each),
  /// e.g. to study a different selection rule afterwards without training again.
  bool keep_policies = false;
  /// Validate behind `leader` instead of the training leader (e.g. the NGSIM validation
  /// split of a leader-pool run; episode e uses profile e mod pool size).
  bool own_leader = false;
  LeaderConfig leader;

  bool enabled() const { return every_episodes > 0; }

  template <class V>
  void Visit(V& v) {
    v.Field("every_episodes", every_episodes, AtLeast(0));
    v.Field("cases", cases, AtLeast(0));
    v.Choice("metric", metric);
    v.Field("transient_s", transient_s, NonNegative());
    v.Field("max_mean_gap_pc", max_mean_gap_pc, NonNegative());
    v.Field("start_episode", start_episode, AtLeast(0));
    v.Field("seed", seed);
    v.Field("keep_policies", keep_policies);
    v.Field("own_leader", own_leader);
    v.Field("leader", leader);
  }
};

struct TrainConfig {
  /// rmpc_rl: every action certified by the tube MPC; rl: the unfiltered baseline
  /// (collision: reward_collision and episode end).
  TrainAlgorithm algorithm = TrainAlgorithm::kRmpcRl;
  int episodes = 5000;
  int num_envs = 8;          ///< E episodes stepped together
  /// Which action the replay buffer stores: "u_L" (agent's action, the certifier is
  /// part of the environment) or "u_s" (the applied, certified action).
  StoredAction stored_action = StoredAction::kUL;
  CheckpointConfig checkpoint;
  ValidationConfig validation;

  template <class V>
  void Visit(V& v) {
    v.Choice("algorithm", algorithm);
    v.Field("episodes", episodes, AtLeast(1));
    v.Field("num_envs", num_envs, Between(1, 4096));  // each env holds a world and a certifier
    v.Choice("stored_action", stored_action);
    v.Field("checkpoint", checkpoint);
    v.Field("validation", validation);
  }
};

}  // namespace ecodrive
