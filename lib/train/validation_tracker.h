#pragma once
/// @file train.validation inside a run: every `every_episodes` finished episodes the
/// deterministic policy is validated (PolicyValidator), the result is appended to
/// RUN_DIR/validation.csv, and when it beats the best so far its actor parameters are kept
/// and written to RUN_DIR/best_policy.pt. Its state goes into every checkpoint, so a resumed
/// run validates, logs and selects exactly as an uninterrupted one.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/run/metrics_log.h"
#include "lib/train/policy_validation.h"

namespace ecodrive {

class Td3Agent;

/// The best validated policy of a run as its checkpoint stores it.
struct BestValidatedPolicy {
  std::int64_t episode = -1;  ///< episodes finished when it was validated (−1: none yet)
  double score = 0.0;
  std::vector<float> actor;   ///< Td3Agent::ActorParameters()
};

/// Reads the best policy from a checkpoint's "validation" section (ValidationTracker::Bytes).
BestValidatedPolicy ReadBestValidatedPolicy(const std::string& validation_section);

class ValidationTracker {
 public:
  /// Timing columns at the end of validation.csv (the only ones that differ between equal runs).
  static constexpr int kTimingColumns = 2;

  ValidationTracker(const ExperimentConfig& config, LeaderPoolPtr pool, const std::filesystem::path& run_root);

  /// A fresh log (header only).
  void Start();
  /// True once `episodes_done` reaches the next multiple of every_episodes.
  bool Due(std::int64_t episodes_done) const;
  /// Validates agent's current deterministic policy after `episodes_done` episodes, logs it
  /// and, if it is eligible (from start_episode on, no collision, no constraint violation,
  /// mean steady-state gap within max_mean_gap_pc) and the best so far (strictly), keeps it and rewrites best_policy.pt.
  ValidationResult Validate(Td3Agent& agent, std::int64_t episodes_done, double wall_time_s);

  bool has_best() const { return best_.episode >= 0; }
  double best_score() const { return best_.score; }
  std::int64_t best_episode() const { return best_.episode; }
  const std::vector<float>& best_actor() const { return best_.actor; }
  std::filesystem::path best_policy_path() const { return run_root_ / "best_policy.pt"; }
  /// Writes the best policy to `path` (throws std::runtime_error when nothing was validated).
  void ExportBest(const Td3Agent& agent, const std::filesystem::path& path) const;

  /// Checkpoint section: the best policy, the validation counter, the log's text.
  std::string Bytes() const;
  /// Restores Bytes() (also rewrites validation.csv and best_policy.pt to match it).
  void LoadBytes(const std::string& bytes, const Td3Agent& agent);

 private:
  ExperimentConfig config_;
  std::filesystem::path run_root_;
  PolicyValidator validator_;
  MetricsLog log_;
  std::int64_t last_validated_episodes_ = 0;
  BestValidatedPolicy best_;
};

}  // namespace ecodrive
