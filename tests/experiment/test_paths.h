#pragma once
// Helpers shared by the experiment tests: scratch paths and metrics without timings.

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "lib/config/config_loader.h"
#include "lib/run/atomic_file.h"
#include "lib/train/episode_record.h"
#include "lib/train/trainer.h"

namespace ecodrive::testing_support {

/// A fresh (removed) path in the temp directory, unique per test process.
inline std::filesystem::path ScratchPath(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("ecodrive_exp_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

/// A training run of seconds: 6 episodes x 20 steps, 2 envs, N = 8, synthetic leaders.
inline ExperimentConfig SmallTrainingConfig(const std::string& algorithm, const std::string& scenario = "C") {
  ExperimentConfig c = LoadExperimentConfig("", {});
  c.seed = 11;
  c.world.scenario = ParseChoice<WorldScenario>(scenario).value();
  c.world.episode_steps = 20;
  c.world.leader.pool_size = 2;
  c.world.leader.synthetic.duration = 40.0;
  c.mpc.horizon = 8;
  c.mpc.threads = 2;
  c.td3.replay_capacity = 150;  // smaller than the run: the ring wraps
  c.td3.hidden = {16, 8};
  c.td3.warmup_transitions = 16;
  c.train.algorithm = ParseChoice<TrainAlgorithm>(algorithm).value();
  c.train.episodes = 6;
  c.train.num_envs = 2;
  c.train.checkpoint.every_episodes = 2;
  c.train.checkpoint.keep = 2;
  return c;
}

/// Trainer options for a test run in `dir`: no progress output, no policy export.
inline TrainerOptions QuietTrainerOptions(const std::filesystem::path& dir, bool resume = false) {
  TrainerOptions o;
  o.run_dir = dir;
  o.resume = resume;
  o.export_policy = false;
  return o;
}

/// A CSV file without its last `k` columns.
inline std::string CsvWithoutLastColumns(const std::filesystem::path& file, int k) {
  std::istringstream in(ReadFileBytes(file));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    for (int i = 0; i < k; ++i) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

/// RUN/metrics.csv without its timing columns (the last EpisodeRecord::kTimingColumns), which
/// are the only ones allowed to differ between equal runs.
inline std::string MetricsWithoutTimings(const std::filesystem::path& run) {
  return CsvWithoutLastColumns(run / "metrics.csv", EpisodeRecord::kTimingColumns);
}

}  // namespace ecodrive::testing_support
