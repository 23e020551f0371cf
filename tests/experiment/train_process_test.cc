// End to end: the real `ecodrive train` process is SIGKILLed (or SIGTERMed) mid-run, then
// `ecodrive train --resume` finishes it; the final agent/world state and the metrics equal
// those of an uninterrupted process run bit for bit.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "lib/experiment/atomic_file.h"
#include "lib/experiment/checkpoint.h"
#include "lib/experiment/episode_record.h"
#include "lib/experiment/run_lock.h"
#include "lib/experiment/validation_tracker.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

const std::string kBinary = std::string(ECODRIVE_BINARY_DIR) + "/bin/ecodrive";
const std::string kConfig = std::string(ECODRIVE_SOURCE_DIR) + "/configs/quick_train.yaml";
constexpr int kEpisodes = 60;

pid_t Spawn(const std::vector<std::string>& args) {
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

int Wait(pid_t pid, int* signal_out = nullptr) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (signal_out) *signal_out = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> TrainArgs(const fs::path& out) {
  return {kBinary, "train", kConfig, "--out", out.string(), "--data-dir", ECODRIVE_SHARED_DATA,
          "--set", "train.episodes=" + std::to_string(kEpisodes), "--progress-interval", "1000"};
}

std::vector<std::string> ResumeArgs(const fs::path& run) {
  return {kBinary, "train", "--resume", run.string(), "--data-dir", ECODRIVE_SHARED_DATA};
}

fs::path TempRun(const std::string& name) { return testing_support::ScratchPath("process_" + name); }

/// Waits until `file` exists (or the process ended); true if it appeared while running.
bool WaitForFile(pid_t pid, const fs::path& file) {
  for (int i = 0; i < 60000; ++i) {
    if (fs::exists(file)) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return false;
}

std::string CsvWithoutTimings(const fs::path& file) {
  return testing_support::CsvWithoutLastColumns(file, ValidationTracker::kTimingColumns);
}

Checkpoint Final(const fs::path& run) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt-%08d.bin", kEpisodes);
  const ParsedCheckpoint p = ParseCheckpoint(ReadFileBytes(run / "checkpoints" / name));
  EXPECT_EQ(p.status, CheckpointStatus::kOk);
  return p.checkpoint;
}

void ExpectSameRun(const fs::path& ref, const fs::path& got) {
  EXPECT_EQ(testing_support::MetricsWithoutTimings(got), testing_support::MetricsWithoutTimings(ref));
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

class TrainProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ref_ = TempRun("reference");
    ASSERT_EQ(Wait(Spawn(TrainArgs(ref_))), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(ref_); }
  static fs::path ref_;
};
fs::path TrainProcess::ref_;

TEST_F(TrainProcess, SigkillMidRunThenResumeEqualsUninterrupted) {
  const fs::path run = TempRun("sigkill");
  const pid_t pid = Spawn(TrainArgs(run));
  ASSERT_TRUE(WaitForFile(pid, run / "checkpoints" / "ckpt-00000006.bin")) << "run ended before the kill";
  ::kill(pid, SIGKILL);
  int sig = 0;
  Wait(pid, &sig);
  ASSERT_EQ(sig, SIGKILL);
  ASSERT_FALSE(fs::exists(run / "policy.pt"));
  EXPECT_EQ(Wait(Spawn(ResumeArgs(run))), 0);
  ExpectSameRun(ref_, run);
  fs::remove_all(run);
}

TEST_F(TrainProcess, SigtermWritesACheckpointExits143AndResumesExactly) {
  const fs::path run = TempRun("sigterm");
  const pid_t pid = Spawn(TrainArgs(run));
  ASSERT_TRUE(WaitForFile(pid, run / "checkpoints" / "ckpt-00000004.bin")) << "run ended before the signal";
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 143);
  ASSERT_FALSE(fs::exists(run / "policy.pt"));
  EXPECT_EQ(Wait(Spawn(ResumeArgs(run))), 0);
  ExpectSameRun(ref_, run);
  fs::remove_all(run);
}

// D2: a `--resume` while the run is still training is refused (exit 2) and leaves the
// running trainer alone: it goes on, and its metrics.csv has each episode once, in order
// (two writers interleaved rows and made the episode numbers go backwards).
TEST(TrainProcessLock, ResumeWhileTrainingIsRefusedAndDoesNotDisturbTheRun) {
  const fs::path run = TempRun("locked");
  std::vector<std::string> args = TrainArgs(run);
  args.push_back("--set");
  args.push_back("train.episodes=100000");  // runs until it is stopped below
  const pid_t pid = Spawn(args);
  ASSERT_TRUE(WaitForFile(pid, run / "checkpoints" / "ckpt-00000002.bin")) << "run ended too early";
  // Before the lock the second trainer ran on (here: forever); after 120 s it is a failure.
  const pid_t second = Spawn(ResumeArgs(run));
  int status = 0;
  for (int i = 0; i < 1200 && ::waitpid(second, &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (::kill(second, 0) == 0 && ::waitpid(second, &status, WNOHANG) == 0) {
    ::kill(second, SIGKILL);
    ::waitpid(second, &status, 0);
    ADD_FAILURE() << "a second trainer ran on the same run directory";
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2);
  EXPECT_EQ(::waitpid(pid, &status, WNOHANG), 0) << "the first trainer ended";
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 143);
  std::istringstream metrics(ReadFileBytes(run / "metrics.csv"));
  std::string line;
  std::getline(metrics, line);
  ASSERT_EQ(line.rfind("episode,", 0), 0u) << line;
  int expected = 0;
  while (std::getline(metrics, line)) EXPECT_EQ(std::stoi(line.substr(0, line.find(','))), expected++);
  EXPECT_GT(expected, 2);
  // Stopped, the run can be resumed again: the lock went with its process.
  EXPECT_NO_THROW(RunLock{run});
  fs::remove_all(run);
}

TEST(TrainProcessInput, BadConfigFailsBeforeTraining) {
  const fs::path run = TempRun("bad");
  std::vector<std::string> args = TrainArgs(run);
  args.push_back("--set");
  args.push_back("world.leader.source=drive_cycle");
  args.push_back("--set");
  args.push_back("world.leader.file=drive_cycles/none.csv");
  EXPECT_EQ(Wait(Spawn(args)), 2);
  EXPECT_FALSE(fs::exists(run));
  EXPECT_EQ(Wait(Spawn({kBinary, "train", kConfig, "--out", run.string(), "--set", "td3.gamma=7"})), 2);
  EXPECT_FALSE(fs::exists(run));
}

}  // namespace
}  // namespace ecodrive
