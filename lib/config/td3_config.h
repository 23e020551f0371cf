#pragma once
/// @file Config of the TD3 agent (SPEC §8, paper Table III).

#include <string>
#include <vector>

#include "lib/config/bounds.h"

namespace ecodrive {

struct Td3Config {
  int replay_capacity = 20000;
  double gamma = 0.9;
  int batch_size = 16;
  double actor_lr = 1e-5;
  double critic_lr = 2e-5;
  double target_rate = 0.005;      ///< soft target update τ
  int policy_delay = 2;
  double exploration_initial = 1.0;  ///< std of exploration noise at episode 0, m/s²
  double exploration_decay = 0.9992;  ///< std = initial · decay^episode
  double target_noise = 0.1;
  double target_noise_clip = 0.1;
  std::vector<int> hidden = {256, 128};
  double action_max = 3.0;         ///< u_L ∈ [−action_max, action_max], m/s²
  int warmup_transitions = 16;     ///< updates start once the buffer holds this many
  int updates_per_transition = 1;
  /// Threads of one TD3 update: 2 runs critic Q2's passes and Adam slice (and the critic's
  /// soft target update) on a second thread beside Q1's. Every element is computed by the same
  /// operations either way, so 1 and 2 give bitwise equal runs. 2 pays off only with a core to
  /// spare per run (not for sweeps with one rank per core, nor on a loaded machine, where the
  /// lanes wait for each other), hence the default 1.
  int update_threads = 1;
  /// Observation normalisation: obs_n = (obs − offset) / scale, SPEC §7 order
  /// [s_pc, s_ch, v_p − v_c, v_c, v_h] (scenario B uses entries 0, 2, 3).
  std::vector<double> observation_offset = {20.0, 20.0, 0.0, 10.0, 10.0};
  std::vector<double> observation_scale = {20.0, 20.0, 5.0, 10.0, 10.0};

  template <class V>
  void Visit(V& v) {
    // Upper bounds keep a typo from ending in std::bad_alloc: 1e7 transitions are ~0.5 GB.
    v.Field("replay_capacity", replay_capacity, Between(1, 1e7));
    v.Field("gamma", gamma, Between(0.0, 1.0));
    v.Field("batch_size", batch_size, Between(1, 1e5));
    v.Field("actor_lr", actor_lr, Positive());
    v.Field("critic_lr", critic_lr, Positive());
    v.Field("target_rate", target_rate, UnitInterval());
    v.Field("policy_delay", policy_delay, AtLeast(1));
    v.Field("exploration_initial", exploration_initial, NonNegative());
    v.Field("exploration_decay", exploration_decay, UnitInterval());
    v.Field("target_noise", target_noise, NonNegative());
    v.Field("target_noise_clip", target_noise_clip, NonNegative());
    v.Field("hidden", hidden, Between(1, 8192));
    v.Field("action_max", action_max, Positive());
    v.Field("warmup_transitions", warmup_transitions, AtLeast(1));
    v.Field("updates_per_transition", updates_per_transition, AtLeast(0));
    v.Field("update_threads", update_threads, Between(1, 2));
    v.Field("observation_offset", observation_offset, Any());
    v.Field("observation_scale", observation_scale, Positive());
    v.Check(observation_offset.size() == 5, "observation_offset", "a list of 5 numbers");
    v.Check(observation_scale.size() == 5, "observation_scale", "a list of 5 numbers");
    v.Check(!hidden.empty(), "hidden", "at least one hidden layer");
    v.Check(warmup_transitions <= replay_capacity, "warmup_transitions",
            "warmup_transitions <= replay_capacity (a smaller buffer never holds enough to start learning)");
  }
};

}  // namespace ecodrive
