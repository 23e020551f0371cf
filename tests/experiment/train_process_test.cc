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

#include "lib/run/atomic_file.h"
#include "lib/run/run_lock.h"
#include "tests/experiment/train_process_util.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

using namespace testing_support;  // NOLINT: the process helpers of this test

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

/// Sends `sig` mid-run: the trainer writes a checkpoint, exits 128 + sig, and the resumed
/// run ends exactly like the uninterrupted one.
void ExpectGracefulStopAndExactResume(const fs::path& ref, const std::string& name, int sig) {
  const fs::path run = TempRun(name);
  const pid_t pid = Spawn(TrainArgs(run));
  ASSERT_TRUE(WaitForFile(pid, run / "checkpoints" / "ckpt-00000004.bin")) << "run ended before the signal";
  ::kill(pid, sig);
  EXPECT_EQ(Wait(pid), 128 + sig);
  ASSERT_FALSE(fs::exists(run / "policy.pt"));
  EXPECT_EQ(Wait(Spawn(ResumeArgs(run))), 0);
  ExpectSameRun(ref, run);
  fs::remove_all(run);
}

TEST_F(TrainProcess, SigtermWritesACheckpointExits143AndResumesExactly) {
  ExpectGracefulStopAndExactResume(ref_, "sigterm", SIGTERM);
}

// D21: a hang-up (closed terminal or ssh session) stops as gracefully as SIGTERM.
TEST_F(TrainProcess, SighupWritesACheckpointExits129AndResumesExactly) {
  ExpectGracefulStopAndExactResume(ref_, "sighup", SIGHUP);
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
