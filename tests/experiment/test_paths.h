#pragma once
// Helpers shared by the experiment tests: scratch paths and metrics without timings.

#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "lib/experiment/atomic_file.h"
#include "lib/experiment/episode_record.h"

namespace ecodrive::testing_support {

/// A fresh (removed) path in the temp directory, unique per test process.
inline std::filesystem::path ScratchPath(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("ecodrive_exp_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  return p;
}

/// RUN/metrics.csv without its timing columns (the last EpisodeRecord::kTimingColumns), which
/// are the only ones allowed to differ between equal runs.
inline std::string MetricsWithoutTimings(const std::filesystem::path& run) {
  std::istringstream in(ReadFileBytes(run / "metrics.csv"));
  std::string out;
  for (std::string line; std::getline(in, line);) {
    for (int i = 0; i < EpisodeRecord::kTimingColumns; ++i) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

}  // namespace ecodrive::testing_support
