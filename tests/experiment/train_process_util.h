#pragma once
// The real `ecodrive train` process for the process tests: spawn, wait, the quick run's
// arguments, and the comparison of a run with an uninterrupted reference.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "lib/run/atomic_file.h"
#include "lib/run/checkpoint.h"
#include "lib/train/episode_record.h"
#include "lib/train/validation_tracker.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive::testing_support {
namespace fs = std::filesystem;

inline const std::string kBinary = std::string(ECODRIVE_BINARY_DIR) + "/bin/ecodrive";
inline const std::string kConfig = std::string(ECODRIVE_SOURCE_DIR) + "/configs/quick_train.yaml";
constexpr int kEpisodes = 60;

inline pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // Quiet child: progress goes to a file, not the test log.
    ::execv(kBinary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

inline int Wait(pid_t pid, int* signal_out = nullptr) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (signal_out) *signal_out = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::vector<std::string> TrainArgs(const fs::path& out) {
  return {kBinary, "train", kConfig, "--out", out.string(), "--data-dir", ECODRIVE_SHARED_DATA,
          "--set", "train.episodes=" + std::to_string(kEpisodes), "--progress-interval", "1000"};
}

inline std::vector<std::string> ResumeArgs(const fs::path& run) {
  return {kBinary, "train", "--resume", run.string(), "--data-dir", ECODRIVE_SHARED_DATA};
}

inline fs::path TempRun(const std::string& name) { return ScratchPath("process_" + name); }

/// Waits until `file` exists (or the process ended); true if it appeared while running.
inline bool WaitForFile(pid_t pid, const fs::path& file) {
  for (int i = 0; i < 60000; ++i) {
    if (fs::exists(file)) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return false;
}

inline std::string CsvWithoutTimings(const fs::path& file) {
  return CsvWithoutLastColumns(file, ValidationTracker::kTimingColumns);
}

inline Checkpoint Final(const fs::path& run) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt-%08d.bin", kEpisodes);
  const ParsedCheckpoint p = ParseCheckpoint(ReadFileBytes(run / "checkpoints" / name));
  EXPECT_EQ(p.status, CheckpointStatus::kOk);
  return p.checkpoint;
}

inline void ExpectSameRun(const fs::path& ref, const fs::path& got) {
  EXPECT_EQ(MetricsWithoutTimings(got), MetricsWithoutTimings(ref));
  const Checkpoint a = Final(ref), b = Final(got);
  // Networks, targets, Adam states, counters, RNGs and replay buffer; world; certifier.
  for (const char* section : {"agent", "world", "certifier"}) {
    EXPECT_TRUE(a.Get(section) == b.Get(section)) << "section " << section << " differs";
  }
  EXPECT_TRUE(fs::exists(got / "policy.pt"));
  // train.validation of the quick config: the same log (timings aside) and the same best policy.
  EXPECT_TRUE(fs::exists(got / "best_policy.pt"));
  EXPECT_EQ(ReadBestValidatedPolicy(a.Get("validation")).actor, ReadBestValidatedPolicy(b.Get("validation")).actor);
  EXPECT_EQ(CsvWithoutTimings(got / "validation.csv"), CsvWithoutTimings(ref / "validation.csv"));
}

}  // namespace ecodrive::testing_support
