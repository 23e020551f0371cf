// `mpirun --oversubscribe -n 2 ecodrive sweep`: the same job directories and tables as the
// sequential sweep, with both ranks working; and a rank SIGKILLed mid-training, after which
// a rerun finishes the sweep with the results of an uninterrupted one.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/distributed/mpi_test_support.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;
using testing_support::ReadText;
using testing_support::RunEcodrive;

const std::string kConfigs = std::string(ECODRIVE_SOURCE_DIR) + "/configs/";

/// The deterministic outputs of a finished sweep directory, file by file.
void ExpectSameResults(const fs::path& a, const fs::path& b, const std::vector<std::string>& train,
                       const std::vector<std::string>& eval) {
  for (const char* f : {"aggregate_eval.csv", "aggregate_train.csv", "aggregate.md", "jobs.txt"}) {
    EXPECT_FALSE(ReadText(a / f).empty()) << f;
    EXPECT_EQ(ReadText(a / f), ReadText(b / f)) << f;
  }
  for (const auto& t : train)
    EXPECT_EQ(testing_support::MetricsWithoutTimings(a / t), testing_support::MetricsWithoutTimings(b / t)) << t;
  for (const auto& e : eval)
    for (const char* f : {"cases.csv", "summary.csv"}) EXPECT_EQ(ReadText(a / e / f), ReadText(b / e / f)) << e << f;
}

TEST(SweepMpiTest, TwoRanksShareTheJobsAndMatchTheSequentialSweep) {
  const fs::path seq = testing_support::ScratchPath("mpi_sweep_seq"), par = testing_support::ScratchPath("mpi_sweep_par");
  const std::string sweep = kConfigs + "sweeps/quick.yaml";
  ASSERT_EQ(RunEcodrive({"sweep", sweep, "--out", seq.string(), "--data-dir", ECODRIVE_SHARED_DATA}, 0,
                        seq.string() + ".log"),
            0)
      << ReadText(seq.string() + ".log");
  ASSERT_EQ(RunEcodrive({"sweep", sweep, "--out", par.string(), "--data-dir", ECODRIVE_SHARED_DATA}, 2,
                        par.string() + ".log"),
            0)
      << ReadText(par.string() + ".log");
  const std::string log = ReadText(par.string() + ".log");
  EXPECT_NE(log.find("on 2 rank(s)"), std::string::npos) << log;
  EXPECT_NE(log.find("sweep: rank 0: train "), std::string::npos) << log;
  EXPECT_NE(log.find("sweep: rank 1: train "), std::string::npos) << log;
  ExpectSameResults(seq, par, {"train/rmpc_rl_s1", "train/rmpc_rl_s2", "train/rl_s1", "train/rl_s2"},
                    {"eval/eval_s1", "eval/eval_s2", "eval/baseline"});
  fs::remove_all(seq);
  fs::remove_all(par);
}

pid_t SpawnMpiSweep(const std::string& sweep, const fs::path& out, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string cmd = std::string("exec ") + ECODRIVE_MPIEXEC + " --oversubscribe -n 2 " +
                            testing_support::ShellQuote(testing_support::kEcodrive) + " sweep " +
                            testing_support::ShellQuote(sweep) + " --out " + testing_support::ShellQuote(out.string()) +
                            " --data-dir " + testing_support::ShellQuote(ECODRIVE_SHARED_DATA) + " > " +
                            testing_support::ShellQuote(log.string()) + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

TEST(SweepMpiTest, ARankKilledMidTrainingIsFinishedByTheRerun) {
  const fs::path dir = testing_support::ScratchPath("mpi_sweep_kill");
  fs::create_directories(dir);
  const fs::path sweep = dir / "sweep.yaml";
  std::ofstream(sweep) << "name: kill\nseeds: [1, 2]\ntrain:\n  - name: rmpc_rl\n    config: " << kConfigs
                       << "quick_train.yaml\n    set: [\"train.episodes=60\", \"train.validation.every_episodes=0\"]\n"
                       << "evaluate:\n  - name: ev\n    config: " << kConfigs << "quick_eval.yaml\n"
                       << "    set: [\"eval.controllers=[rmpc, rmpc_rl]\", \"eval.max_cases=2\", \"eval.threads=1\"]\n"
                       << "    policies: {rmpc_rl: rmpc_rl/policy.pt}\n";
  const fs::path ref = dir / "ref", out = dir / "out";
  ASSERT_EQ(RunEcodrive({"sweep", sweep.string(), "--out", ref.string(), "--data-dir", ECODRIVE_SHARED_DATA}, 0,
                        dir / "ref.log"),
            0)
      << ReadText(dir / "ref.log");

  // Kill the rank training seed 1 once that run has a complete checkpoint (renamed from its
  // .tmp; mid-run: 60 episodes, a checkpoint every 2).
  const pid_t mpirun = SpawnMpiSweep(sweep.string(), out, dir / "first.log");
  const fs::path run = out / "train/rmpc_rl_s1";
  pid_t victim = -1;
  for (int i = 0; i < 120000 && victim < 0; ++i) {
    bool has_checkpoint = false;
    if (fs::is_directory(run / "checkpoints"))
      for (const auto& e : fs::directory_iterator(run / "checkpoints"))
        has_checkpoint |= e.path().filename().string().rfind("ckpt-", 0) == 0 && e.path().extension() == ".bin";
    if (has_checkpoint && fs::is_directory(out / ".sweep/claims"))
      for (const auto& attempt : fs::directory_iterator(out / ".sweep/claims")) {
        std::ifstream claim(attempt.path() / "train+rmpc_rl_s1");
        int rank = -1;
        if (claim >> rank >> victim) break;
        victim = -1;
      }
    int status = 0;
    if (victim < 0 && ::waitpid(mpirun, &status, WNOHANG) == mpirun) FAIL() << "the sweep ended first: " << ReadText(dir / "first.log");
    if (victim < 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_GT(victim, 0) << "no claim and checkpoint appeared";
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  int status = 0;
  ::waitpid(mpirun, &status, 0);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadText(dir / "first.log");
  EXPECT_FALSE(fs::exists(out / ".sweep/done/train+rmpc_rl_s1"));
  EXPECT_FALSE(fs::exists(out / "aggregate_eval.csv"));

  // The rerun resumes the killed run from its checkpoint and finishes everything.
  ASSERT_EQ(RunEcodrive({"sweep", sweep.string(), "--out", out.string(), "--data-dir", ECODRIVE_SHARED_DATA}, 2,
                        dir / "rerun.log"),
            0)
      << ReadText(dir / "rerun.log");
  EXPECT_NE(ReadText(out / "logs/train+rmpc_rl_s1.log").find("sweep: resuming"), std::string::npos)
      << ReadText(out / "logs/train+rmpc_rl_s1.log") << ReadText(dir / "first.log") << ReadText(dir / "rerun.log");
  ExpectSameResults(ref, out, {"train/rmpc_rl_s1", "train/rmpc_rl_s2"}, {"eval/ev_s1", "eval/ev_s2"});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ecodrive
