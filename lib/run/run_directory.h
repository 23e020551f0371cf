#pragma once
/// @file The directory of one training run and the names of the files in it.
///
///   RUN_DIR/config.yaml       fully resolved config (ToYaml), written once at creation
///   RUN_DIR/metrics.csv       one row per finished episode
///   RUN_DIR/checkpoints/      ckpt-<episode>.bin (CheckpointStore)
///   RUN_DIR/fallbacks.csv     every step whose certification fell back or that left X/U:
///                             status / qp = CertificationStatus / QpOutcome enum index
///                             (-1: rl, no certification), x before and after, u_rl, u_safe
///   RUN_DIR/policy.pt         final TorchScript policy
///   RUN_DIR/train.lock        flock held by the one trainer writing the run (RunLock)

#include <cstdint>
#include <filesystem>
#include <memory>

#include "lib/config/experiment_config.h"
#include "lib/run/run_lock.h"

namespace ecodrive {

class RunDirectory {
 public:
  /// Who may write the run while this object lives.
  enum class Access {
    kRead,   ///< reading its files (export); no lock
    kTrain,  ///< the one trainer: holds RUN_DIR/train.lock (throws if another trainer holds it)
  };

  /// Creates a new run for training (Access::kTrain): refuses (std::runtime_error) an
  /// existing non-empty directory, so finished or interrupted runs are never overwritten
  /// (resume those with Open). Writes config.yaml atomically.
  static RunDirectory Create(const std::filesystem::path& root, const ExperimentConfig& config);

  /// Opens an existing run; throws if it has no config.yaml, or for Access::kTrain if
  /// another trainer holds its lock.
  static RunDirectory Open(const std::filesystem::path& root, Access access = Access::kRead);

  /// The run's config, read back from config.yaml (the same values Create wrote).
  ExperimentConfig LoadConfig() const;

  /// Fnv1a64 of config.yaml as written at creation: what checkpoints are bound to. The file
  /// never changes, so a run stays resumable when later builds add config keys (with
  /// defaults) to the structs.
  std::uint64_t ConfigFileHash() const;

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path config_path() const { return root_ / "config.yaml"; }
  std::filesystem::path metrics_path() const { return root_ / "metrics.csv"; }
  std::filesystem::path checkpoints_dir() const { return root_ / "checkpoints"; }
  std::filesystem::path policy_path() const { return root_ / "policy.pt"; }

 private:
  explicit RunDirectory(std::filesystem::path root) : root_(std::move(root)) {}
  std::filesystem::path root_;
  std::shared_ptr<const RunLock> lock_;  // Access::kTrain (shared by copies of this object)
};

/// Hash identifying the experiment a checkpoint belongs to: Fnv1a64 of ToYaml(config)
/// with data_dir blanked (where the data lives is not part of the experiment).
std::uint64_t RunConfigHash(const ExperimentConfig& config);

}  // namespace ecodrive
