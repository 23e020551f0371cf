#pragma once
// Helpers of the multi-process sweep tests, for both ways of running workers: K MPI ranks
// (`mpirun -n K ecodrive sweep`) and N local processes (`ecodrive sweep --jobs N`).

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/distributed/mpi_test_support.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive::testing_support {

inline const std::string kConfigs = std::string(ECODRIVE_SOURCE_DIR) + "/configs/";

/// How a parallel sweep is started: under mpirun with `ranks` ranks, or alone with `extra`
/// arguments (--jobs N).
struct SweepLauncher {
  int ranks = 0;
  std::vector<std::string> extra;
};

inline int RunSweepWith(const SweepLauncher& l, std::vector<std::string> args, const std::filesystem::path& log) {
  args.insert(args.end(), l.extra.begin(), l.extra.end());
  return RunEcodrive(args, l.ranks, log);
}

/// The deterministic outputs of a finished sweep directory, file by file.
inline void ExpectSameResults(const std::filesystem::path& a, const std::filesystem::path& b,
                              const std::vector<std::string>& train, const std::vector<std::string>& eval) {
  for (const char* f : {"aggregate_eval.csv", "aggregate_train.csv", "aggregate.md", "jobs.txt"}) {
    EXPECT_FALSE(ReadText(a / f).empty()) << f;
    EXPECT_EQ(ReadText(a / f), ReadText(b / f)) << f;
  }
  for (const auto& t : train) EXPECT_EQ(MetricsWithoutTimings(a / t), MetricsWithoutTimings(b / t)) << t;
  for (const auto& e : eval)
    for (const char* f : {"cases.csv", "summary.csv"}) EXPECT_EQ(ReadText(a / e / f), ReadText(b / e / f)) << e << f;
}

/// configs/sweeps/quick.yaml run sequentially and with `l`: the same results, and worker
/// (rank) 1 trained.
inline void ExpectParallelQuickSweepEqualsSequential(const SweepLauncher& l, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path seq = ScratchPath(name + "_seq"), par = ScratchPath(name + "_par");
  const std::string sweep = kConfigs + "sweeps/quick.yaml";
  ASSERT_EQ(RunEcodrive({"sweep", sweep, "--out", seq.string(), "--data-dir", ECODRIVE_SHARED_DATA}, 0, seq.string() + ".log"), 0)
      << ReadText(seq.string() + ".log");
  ASSERT_EQ(RunSweepWith(l, {"sweep", sweep, "--out", par.string(), "--data-dir", ECODRIVE_SHARED_DATA}, par.string() + ".log"), 0)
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

/// Starts the sweep with `l` in the background (output to `log`); returns the launcher's pid.
inline pid_t SpawnSweep(const SweepLauncher& l, const std::string& sweep, const std::filesystem::path& out,
                        const std::filesystem::path& log) {
  std::string cmd = "exec " + (l.ranks > 0 ? MpiexecPrefix(l.ranks) : std::string()) + ShellQuote(kEcodrive) + " sweep " +
                    ShellQuote(sweep) + " --out " + ShellQuote(out.string()) + " --data-dir " +
                    ShellQuote(ECODRIVE_SHARED_DATA);
  for (const auto& a : l.extra) cmd += " " + ShellQuote(a);
  cmd += " > " + ShellQuote(log.string()) + " 2>&1";
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// A worker (rank) SIGKILLed while training, once its run has a complete checkpoint: the
/// sweep fails without marking the run done; a rerun with `l` resumes the run from its
/// checkpoint and ends with the results of an uninterrupted sequential sweep.
inline void ExpectKilledWorkerFinishedByRerun(const SweepLauncher& l, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = ScratchPath(name);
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

  // Kill the worker training seed 1 once that run has a complete checkpoint (renamed from its
  // .tmp; mid-run: 60 episodes, a checkpoint every 2). Its claim file names its pid.
  const pid_t launcher = SpawnSweep(l, sweep.string(), out, dir / "first.log");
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
    if (victim < 0 && ::waitpid(launcher, &status, WNOHANG) == launcher)
      FAIL() << "the sweep ended first: " << ReadText(dir / "first.log");
    if (victim < 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_GT(victim, 0) << "no claim and checkpoint appeared";
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  int status = 0;
  ::waitpid(launcher, &status, 0);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << ReadText(dir / "first.log");
  EXPECT_FALSE(fs::exists(out / ".sweep/done/train+rmpc_rl_s1"));
  EXPECT_FALSE(fs::exists(out / "aggregate_eval.csv"));

  // The rerun resumes the killed run from its checkpoint and finishes everything.
  ASSERT_EQ(RunSweepWith(l, {"sweep", sweep.string(), "--out", out.string(), "--data-dir", ECODRIVE_SHARED_DATA},
                         dir / "rerun.log"),
            0)
      << ReadText(dir / "rerun.log");
  EXPECT_NE(ReadText(out / "logs/train+rmpc_rl_s1.log").find("sweep: resuming"), std::string::npos)
      << ReadText(out / "logs/train+rmpc_rl_s1.log") << ReadText(dir / "first.log") << ReadText(dir / "rerun.log");
  ExpectSameResults(ref, out, {"train/rmpc_rl_s1", "train/rmpc_rl_s2"}, {"eval/ev_s1", "eval/ev_s2"});
  fs::remove_all(dir);
}

}  // namespace ecodrive::testing_support
