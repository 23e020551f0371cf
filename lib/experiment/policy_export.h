#pragma once
/// @file The trained policy as a TorchScript file (adapter over the rl room's export).

#include <filesystem>
#include <vector>

#include "lib/config/experiment_config.h"

namespace ecodrive {

class Td3Agent;

/// Writes agent's actor as a TorchScript module to `path` (atomically): forward(state) takes
/// raw physical states [B, obs_dim] float32 and returns accelerations [B, 1] in m/s²; the
/// metadata records the algorithm and the config hash.
void ExportTrainedPolicy(const Td3Agent& agent, const ExperimentConfig& config, const std::filesystem::path& path);

/// The same for an earlier copy of agent's actor parameters (Td3Agent::ActorParameters),
/// e.g. the best validated policy. Throws std::invalid_argument if the size does not match.
void ExportTrainedPolicy(const Td3Agent& agent, const std::vector<float>& actor_parameters,
                         const ExperimentConfig& config, const std::filesystem::path& path);

}  // namespace ecodrive

namespace ecodrive {

/// `ecodrive export`: the policy of a run directory (its newest valid checkpoint) or of one
/// checkpoint file (RUN_DIR/checkpoints/ckpt-*.bin; the config is RUN_DIR/config.yaml).
/// `best`: the best validated policy up to that checkpoint (train.validation) instead of the
/// actor at the checkpoint. Throws std::runtime_error with a clear message if there is no
/// valid checkpoint, or no validated policy for `best`.
/// @return the checkpoint file used
std::filesystem::path ExportPolicyFromRun(const std::filesystem::path& run_or_checkpoint,
                                          const std::filesystem::path& out, bool best = false);

}  // namespace ecodrive
