// The kill-trial harness (label `slow`): the real `ecodrive train` process is SIGKILLed at
// random times — two trials in three during training (a random delay after config.yaml
// appeared, up to 90 % of the uninterrupted run's training time), one in three during start-up; half of them the moment after the delay that a
// temporary file of an atomic write exists, i.e. mid-write — and then continued (`--resume`, or a fresh `train --out` when it died
// before writing config.yaml) until it finishes. Every trial must end bit for bit equal to
// the uninterrupted run (metrics, validation log, networks, world and certifier states).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <thread>

#include "tests/experiment/train_process_util.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;
using namespace testing_support;  // NOLINT: the process helpers of this test

constexpr int kTrials = 36;

// True once any "*.tmp.<pid>" file (an atomic write in progress) exists in the run.
bool WriteInProgress(const fs::path& run) {
  std::error_code ec;
  for (const fs::path& dir : {run, run / "checkpoints"}) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
    }
  }
  return false;
}

/// Kills `pid` `delay` after it started (or, `after_config`, after run/config.yaml appeared:
/// training has begun), at once or (mid_write) at the first write in progress from then on.
/// Returns false when the process ended by itself first.
bool KillAt(pid_t pid, const fs::path& run, std::chrono::milliseconds delay, bool after_config, bool mid_write) {
  auto start = std::chrono::steady_clock::now();
  bool started = !after_config;
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    if (!started && fs::exists(run / "config.yaml")) {
      started = true;
      start = std::chrono::steady_clock::now();
    }
    const bool due = started && std::chrono::steady_clock::now() - start >= delay;
    if (due && (!mid_write || WriteInProgress(run))) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(due ? 50 : 500));
  }
}

TEST(TrainKillTrials, EveryKilledAndContinuedRunEqualsTheUninterruptedOne) {
  const fs::path ref = TempRun("kill_reference");
  const pid_t ref_pid = Spawn(TrainArgs(ref));
  ASSERT_TRUE(WaitForFile(ref_pid, ref / "config.yaml"));
  const auto training_start = std::chrono::steady_clock::now();
  ASSERT_EQ(Wait(ref_pid), 0);
  // Kill delays span this machine's training time (from config.yaml to the exit).
  const int training_ms_max = std::max(100, static_cast<int>(0.9 * std::chrono::duration<double, std::milli>(
                                                                         std::chrono::steady_clock::now() - training_start)
                                                                         .count()));
  std::mt19937_64 rng(20261216);  // fixed seed: the same schedule relative to the training time
  std::uniform_int_distribution<int> startup_ms(0, 4000), training_ms(0, training_ms_max);
  int killed = 0, killed_training = 0, killed_mid_write = 0, ended_first = 0, restarted_fresh = 0, equal = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const fs::path run = TempRun("kill_trial_" + std::to_string(trial));
    const bool during_training = trial % 3 != 0;
    const bool mid_write = trial % 2 == 1;
    const std::chrono::milliseconds delay(during_training ? training_ms(rng) : startup_ms(rng));
    const bool was_killed = KillAt(Spawn(TrainArgs(run)), run, delay, during_training, mid_write);
    killed += was_killed ? 1 : 0;
    killed_training += was_killed && during_training ? 1 : 0;
    killed_mid_write += was_killed && mid_write ? 1 : 0;
    ended_first += was_killed ? 0 : 1;
    // Continue until finished: a run killed before config.yaml existed is started again.
    int rc = 0;
    if (!fs::exists(run / "config.yaml")) {
      ++restarted_fresh;
      rc = Wait(Spawn(TrainArgs(run)));
    } else if (!fs::exists(run / "policy.pt")) {
      rc = Wait(Spawn(ResumeArgs(run)));
    }
    EXPECT_EQ(rc, 0) << "trial " << trial << " (delay " << delay.count() << " ms)";
    const int failures_before = ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
    ExpectSameRun(ref, run);
    if (::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count() == failures_before) ++equal;
    fs::remove_all(run);
  }
  fs::remove_all(ref);
  std::cout << "kill trials: " << kTrials << " (" << killed << " killed: " << killed_training
            << " during training, " << killed_mid_write << " mid-write; " << ended_first << " finished before the kill, " << restarted_fresh
            << " restarted before config.yaml existed); " << equal << " equal to the uninterrupted run\n";
  RecordProperty("trials_equal", equal);
  EXPECT_EQ(equal, kTrials);
  EXPECT_GE(killed_training, 20);
}

}  // namespace
}  // namespace ecodrive
