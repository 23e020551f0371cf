#pragma once
/// @file Config of a training run: algorithm, length, vectorisation, checkpoints.

#include <string>

#include "lib/config/bounds.h"

namespace ecodrive {

struct CheckpointConfig {
  int every_episodes = 100;  ///< a checkpoint each time this many episodes completed
  int keep = 3;              ///< newest checkpoints kept on disk

  template <class V>
  void Visit(V& v) {
    v.Field("every_episodes", every_episodes, AtLeast(1));
    v.Field("keep", keep, AtLeast(1));
  }
};

struct TrainConfig {
  /// "rmpc_rl": every action certified by the tube MPC; "rl": unfiltered baseline
  /// (collision: reward_collision and episode end).
  std::string algorithm = "rmpc_rl";
  int episodes = 5000;
  int num_envs = 8;          ///< E episodes stepped together
  /// Which action the replay buffer stores: "u_L" (agent's action, the certifier is
  /// part of the environment) or "u_s" (the applied, certified action).
  std::string stored_action = "u_L";
  CheckpointConfig checkpoint;

  template <class V>
  void Visit(V& v) {
    v.Choice("algorithm", algorithm, {"rmpc_rl", "rl"});
    v.Field("episodes", episodes, AtLeast(1));
    v.Field("num_envs", num_envs, AtLeast(1));
    v.Choice("stored_action", stored_action, {"u_L", "u_s"});
    v.Field("checkpoint", checkpoint);
  }
};

}  // namespace ecodrive
