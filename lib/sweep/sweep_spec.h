#pragma once
/// @file `ecodrive sweep SWEEP.yaml`: the sweep file and the jobs it expands to.
///
/// ```yaml
/// name: paper                     # label of the sweep
/// seeds: [1, 2, 3]                # every train job once per seed (--set seed=S); may be empty
/// data_dir: ../shared/data        # optional, for every job (--data-dir wins)
/// train:                          # training runs: OUT/train/NAME[__GRID]_sS
///   - name: rmpc_rl
///     config: ../paper_rmpc_rl.yaml   # relative to the sweep file
///     set: ["train.episodes=4000"]    # --set overrides (optional)
///     seeds: [1]                      # optional: a subset of the sweep's seeds
///     grid: {td3.actor_lr: [1.0e-5, 3.0e-5]}   # optional: one run per combination
/// evaluate:                       # evaluations: OUT/eval/NAME_sS (S: the policies' seed)
///   - name: paper
///     config: ../eval_paper.yaml
///     set: [...]
///     seeds: [1]                      # optional subset (only with policies)
///     policies: {rmpc_rl: rmpc_rl/best_policy.pt}   # LABEL: TRAIN_RUN/FILE of the same seed
/// report:                         # optional: scripts/make_report.py over the job directories
///   eval: [paper]                 #   --eval (first listed seed of each)
///   scenarios: []                 #   --scenarios (first seed)
///   seeds: paper                  #   --seeds: every seed's directory of this evaluation
///   runs: [rmpc_rl]               #   --runs: every seed's run of these train entries
/// ```
/// An evaluation without policies runs once (OUT/eval/NAME). Unknown keys, missing files,
/// bad overrides (each job's config is loaded and validated up front) and references to
/// unknown train runs throw ConfigError naming the file and key.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ecodrive {

/// One job of a sweep.
struct SweepJob {
  enum class Kind { kTrain, kEvaluate, kReport };
  Kind kind = Kind::kTrain;
  std::string id;           ///< its directory below the sweep output, e.g. "train/rmpc_rl_s1"
  std::string entry;        ///< the train/evaluate entry's name (train: with the grid tag)
  std::string config;       ///< config file, absolute or relative to the working directory
  std::vector<std::string> overrides;  ///< --set values (train: seed=S last)
  std::optional<std::int64_t> seed;    ///< the sweep seed (train: of the run; evaluate: of its policies)
  std::vector<std::string> policies;   ///< evaluate: "LABEL=JOB_ID/FILE" (relative to the sweep output)
  std::vector<std::string> report_args;  ///< report: make_report.py arguments, job ids as paths
  /// Everything that defines the job, as text: a rerun refuses a job directory made by a
  /// different description.
  std::string Description() const;
};

struct SweepSpec {
  std::string name;
  std::string file;      ///< the sweep file
  std::string data_dir;  ///< may be empty
  std::vector<SweepJob> jobs;  ///< train jobs first, then evaluations, then the report
};

/// Reads and expands `path`; every job's config is loaded once (with its overrides) to
/// validate it. Throws ConfigError.
SweepSpec LoadSweepSpec(const std::string& path);

}  // namespace ecodrive
