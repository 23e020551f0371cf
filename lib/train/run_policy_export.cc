#include "lib/train/run_policy_export.h"

#include <sstream>
#include <stdexcept>

#include "lib/run/atomic_file.h"
#include "lib/run/checkpoint_store.h"
#include "lib/run/run_directory.h"
#include "lib/train/policy_export.h"
#include "lib/train/validation_tracker.h"
#include "lib/rl/td3_agent.h"
#include "lib/world/observation.h"

namespace ecodrive {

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
