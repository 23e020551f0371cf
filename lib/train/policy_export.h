#pragma once
/// @file The trained policy as a TorchScript file (adapter over the rl room's export).

#include <filesystem>
#include <vector>

#include "lib/config/experiment_config.h"

namespace ecodrive {

class Td3Agent;

/// Writes agent's actor as a TorchScript module to `path` (atomically): forward(state) takes
/// raw physical states [B, obs_dim] float32 and returns accelerations [B, 1] in m/s²; the
/// metadata records the algorithm and the config hash. Also writes the settings it was trained
/// with beside it (lib/control/policy_settings.h: X.pt → X.settings.yaml, atomically).
void ExportTrainedPolicy(const Td3Agent& agent, const ExperimentConfig& config, const std::filesystem::path& path);

/// The same for an earlier copy of agent's actor parameters (Td3Agent::ActorParameters),
/// e.g. the best validated policy. Throws std::invalid_argument if the size does not match.
void ExportTrainedPolicy(const Td3Agent& agent, const std::vector<float>& actor_parameters,
                         const ExperimentConfig& config, const std::filesystem::path& path);

}  // namespace ecodrive
