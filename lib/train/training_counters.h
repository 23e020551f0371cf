#pragma once
/// @file The training loop's own state between two steps: the run's counters, the episodes
/// in progress and the exploration stream. It is the checkpoint's "trainer" section, so a
/// resumed run continues with exactly these values.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "lib/loop/step_tally.h"

namespace ecodrive {

/// Per-env sums of the episode in progress (its step counters are the env's StepTally).
/// Checkpointed as raw bytes: its layout is part of the checkpoint format.
struct EnvAccumulator {
  double r_c = 0, r_h = 0, r_t = 0, r_s = 0;
  // Global loss sums when the episode started (the episode's mean is the difference).
  double critic_sum0 = 0, actor_sum0 = 0, q_sum0 = 0;
  std::int64_t critic_n0 = 0, actor_n0 = 0;
};

struct TrainingCounters {
  std::mt19937_64 rng;  // exploration noise
  std::int64_t episodes_started = 0, episodes_done = 0, transitions = 0, updates = 0, vec_steps = 0;
  std::int64_t last_checkpoint_episodes = 0;
  double critic_sum = 0, actor_sum = 0, q_sum = 0;  // TD3 losses and Q summed over the run's updates
  std::int64_t critic_n = 0, actor_n = 0;
  std::vector<std::uint8_t> active;               // per env: running an episode the run needs
  std::vector<std::int64_t> exploration_index;    // per env: i of σ_i of its episode
  std::vector<EnvAccumulator> acc;
  std::vector<StepTally> tallies;                 // per env: the steps of its episode so far

  /// The checkpoint section of a run with `num_envs` envs and `wall_time_s` seconds so far.
  std::string Bytes(int num_envs, double wall_time_s) const;
  /// Restores Bytes() and returns its wall time. Throws std::runtime_error when it was
  /// written with another number of envs or is inconsistent, binary_io::SerializationError
  /// when truncated.
  double LoadBytes(const std::string& bytes, int num_envs);
};

}  // namespace ecodrive
