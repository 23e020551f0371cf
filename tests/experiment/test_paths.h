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
