#include "lib/experiment/policy_export.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "lib/experiment/atomic_file.h"
#include "lib/experiment/checkpoint_store.h"
#include "lib/experiment/run_directory.h"
#include "lib/experiment/validation_tracker.h"
#include "lib/rl/td3_agent.h"
#include "lib/rl/torchscript_policy.h"
#include "lib/world/observation.h"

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
  const PolicyMetadata metadata = MakePolicyMetadata(actor->obs_dim(), config.train.algorithm, hash);
  // Export beside the target, then rename: a reader never sees a half-written policy.
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  ExportPolicy(actor, normalizer, metadata, tmp.string());
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write policy '" + path.string() + "'");
  }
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

std::filesystem::path ExportPolicyFromRun(const std::filesystem::path& source, const std::filesystem::path& out,
                                          bool best) {
  namespace fs = std::filesystem;
  if (!fs::exists(source)) throw std::runtime_error("'" + source.string() + "' does not exist");
  const bool is_file = fs::is_regular_file(source);
  if (is_file && !CheckpointEpisodeFromName(source.filename().string())) {
    throw std::runtime_error("'" + source.string() + "' is neither a run directory nor a checkpoint file "
                             "(RUN_DIR/checkpoints/ckpt-<episode>.bin)");
  }
  const fs::path run_root = is_file ? source.parent_path().parent_path() : source;
  const RunDirectory run = RunDirectory::Open(run_root);
  const ExperimentConfig config = run.LoadConfig();
  Checkpoint checkpoint;
  fs::path used = source;
  if (is_file) {
    ParsedCheckpoint parsed = ParseCheckpoint(ReadFileBytes(source));
    if (parsed.status != CheckpointStatus::kOk) {
      throw std::runtime_error("checkpoint " + source.string() + " is " + ToString(parsed.status));
    }
    checkpoint = std::move(parsed.checkpoint);
  } else {
    // Read-only look-up: unlike resuming, exporting must not rename damaged files.
    const CheckpointStore store(run.checkpoints_dir(), config.train.checkpoint.keep);
    const auto files = store.List();
    for (auto it = files.rbegin(); it != files.rend() && used == source; ++it) {
      ParsedCheckpoint parsed = ParseCheckpoint(ReadFileBytes(*it));
      if (parsed.status == CheckpointStatus::kOk) {
        checkpoint = std::move(parsed.checkpoint);
        used = *it;
      }
    }
    if (used == source) throw std::runtime_error("no valid checkpoint in " + run.checkpoints_dir().string());
  }
  if (checkpoint.config_hash != run.ConfigFileHash()) {
    throw std::runtime_error("checkpoint " + used.string() + " does not belong to " + run.config_path().string());
  }
  const int obs_dim = ObservationDim(config.world.scenario);
  Td3Agent agent(config.td3, obs_dim, 0);
  std::istringstream in(checkpoint.Get("agent"));
  agent.Load(in);
  if (!best) {
    ExportTrainedPolicy(agent, config, out);
    return used;
  }
  const BestValidatedPolicy validated =
      checkpoint.Has("validation") ? ReadBestValidatedPolicy(checkpoint.Get("validation")) : BestValidatedPolicy{};
  if (validated.episode < 0) {
    throw std::runtime_error("checkpoint " + used.string() +
                             " holds no validated policy (train.validation.every_episodes was 0, or no "
                             "validation had run yet)");
  }
  ExportTrainedPolicy(agent, validated.actor, config, out);
  return used;
}

}  // namespace ecodrive
