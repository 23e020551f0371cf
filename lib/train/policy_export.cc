#include "lib/train/policy_export.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "lib/control/policy_settings.h"
#include "lib/run/atomic_file.h"
#include "lib/run/run_directory.h"
#include "lib/rl/td3_agent.h"
#include "lib/rl/torchscript_policy.h"

namespace ecodrive {

namespace {

void ExportActor(const Actor& actor, const ObservationNormalizer& normalizer, const ExperimentConfig& config,
                 const std::filesystem::path& path) {
  for (const auto& p : actor->parameters()) {
    if (!torch::isfinite(p).all().item<bool>()) {
      throw std::runtime_error("refusing to export a policy with non-finite weights to '" + path.string() +
                               "' (its training diverged)");
    }
  }
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(RunConfigHash(config)));
  const PolicyMetadata metadata = MakePolicyMetadata(actor->obs_dim(), ChoiceText(config.train.algorithm), hash);
  // Export beside the target, then rename: a reader never sees a half-written policy.
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  ExportPolicy(actor, normalizer, metadata, tmp.string());
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write policy '" + path.string() + "'");
  }
  // What it was trained with, beside it (the policy's bytes stay as they were).
  WriteFileAtomically(PolicySettingsPath(path.string()),
                      PolicySettingsText(PolicySettingsOf(config, ChoiceText(config.world.disturbance.predictor))));
}

}  // namespace

void ExportTrainedPolicy(const Td3Agent& agent, const ExperimentConfig& config, const std::filesystem::path& path) {
  ExportActor(agent.actor(), agent.normalizer(), config, path);
}

void ExportTrainedPolicy(const Td3Agent& agent, const std::vector<float>& actor_parameters,
                         const ExperimentConfig& config, const std::filesystem::path& path) {
  const Actor& live = agent.actor();
  Actor copy(live->obs_dim(), live->hidden(), live->action_max());
  std::size_t expected = 0;
  for (const auto& p : copy->parameters()) expected += static_cast<std::size_t>(p.numel());
  if (actor_parameters.size() != expected) {
    throw std::invalid_argument("ExportTrainedPolicy: " + std::to_string(actor_parameters.size()) +
                                " actor parameters given, the agent's actor has " + std::to_string(expected));
  }
  torch::NoGradGuard no_grad;
  std::size_t offset = 0;
  for (auto& p : copy->parameters()) {
    std::memcpy(p.data_ptr<float>(), actor_parameters.data() + offset, static_cast<std::size_t>(p.numel()) * sizeof(float));
    offset += static_cast<std::size_t>(p.numel());
  }
  ExportActor(copy, agent.normalizer(), config, path);
}

}  // namespace ecodrive
