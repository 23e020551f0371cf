// Run directory, atomic writes, metrics log, progress reporter, stop flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include "lib/config/config_loader.h"
#include "lib/run/atomic_file.h"
#include "lib/core/checksum.h"
#include "lib/run/metrics_log.h"
#include "lib/run/progress_reporter.h"
#include "lib/run/run_directory.h"
#include "lib/run/stop_signal.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

fs::path TempPath(const std::string& name) { return testing_support::ScratchPath("run_" + name); }

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const fs::path dir = TempPath("atomic");
  fs::create_directories(dir);
  const fs::path f = dir / "x.bin";
  WriteFileAtomically(f, std::string("a\0b", 3));
  EXPECT_EQ(ReadFileBytes(f), std::string("a\0b", 3));
  WriteFileAtomically(f, "second");
  EXPECT_EQ(ReadFileBytes(f), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_THROW(WriteFileAtomically(dir / "no_such_dir" / "y", "z"), std::runtime_error);
  EXPECT_THROW(ReadFileBytes(dir / "missing"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(RunDirectory, CreatesResolvedConfigAndRefusesToOverwrite) {
  const fs::path root = TempPath("run");
  ExperimentConfig config;
  config.train.episodes = 7;
  config.mpc.horizon = 12;
  const RunDirectory run = RunDirectory::Create(root, config);
  EXPECT_TRUE(fs::is_directory(run.checkpoints_dir()));
  const ExperimentConfig back = run.LoadConfig();
  EXPECT_EQ(back.train.episodes, 7);
  EXPECT_EQ(back.mpc.horizon, 12);
  EXPECT_EQ(ToYaml(back), ToYaml(config));
  EXPECT_EQ(RunConfigHash(back), RunConfigHash(config));
  EXPECT_EQ(run.ConfigFileHash(), Fnv1a64(ToYaml(config)));
  // Non-empty: refused, with a hint to resume.
  try {
    RunDirectory::Create(root, config);
    FAIL() << "overwrote an existing run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos);
  }
  EXPECT_NO_THROW(RunDirectory::Open(root));
  fs::remove_all(root);
  // An existing empty directory is fine.
  fs::create_directories(root);
  EXPECT_NO_THROW(RunDirectory::Create(root, config));
  fs::remove_all(root);
  EXPECT_THROW(RunDirectory::Open(root), std::runtime_error);
}

// D2: one trainer per run directory; the lock goes with the trainer (here: the object).
TEST(RunDirectory, ASecondTrainerOnTheSameRunIsRefused) {
  const fs::path root = TempPath("locked");
  ExperimentConfig config;
  {
    const RunDirectory first = RunDirectory::Create(root, config);
    try {
      RunDirectory::Open(root, RunDirectory::Access::kTrain);
      FAIL() << "two trainers on one run directory";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("in use by another ecodrive train"), std::string::npos) << msg;
      EXPECT_NE(msg.find("pid " + std::to_string(::getpid())), std::string::npos) << msg;
    }
    EXPECT_NO_THROW(RunDirectory::Open(root));  // reading (export) needs no lock
  }
  // Released with its holder: the run can be resumed now, and then locks again.
  const RunDirectory resumed = RunDirectory::Open(root, RunDirectory::Access::kTrain);
  EXPECT_THROW(RunDirectory::Open(root, RunDirectory::Access::kTrain), std::runtime_error);
  fs::remove_all(root);
  // A directory holding only a lock file (a trainer failed before writing) counts as empty.
  fs::create_directories(root);
  { RunLock lock(root); }
  EXPECT_NO_THROW(RunDirectory::Create(root, config));
  fs::remove_all(root);
}

// D15: what a killed trainer leaves behind is no dead end and is cleaned up.
TEST(RunDirectory, LeftoversOfKilledTrainersAreHandled) {
  const fs::path root = TempPath("leftovers");
  ExperimentConfig config;
  // Killed before config.yaml: an empty checkpoints/ and a lock file; a new run may use it.
  fs::create_directories(root / "checkpoints");
  { RunLock lock(root); }
  EXPECT_NO_THROW(RunDirectory::Create(root, config));
  // Killed mid-write: stale temporaries are removed when the next trainer takes the run.
  WriteFileAtomically(root / "metrics.csv.tmp.12345", "partial");
  WriteFileAtomically(root / "checkpoints" / "ckpt-00000002.bin.tmp.777", "partial");
  WriteFileAtomically(root / "notes.tmp.txt", "user file");  // not a temporary
  { const RunDirectory reader = RunDirectory::Open(root); }  // reading removes nothing
  EXPECT_TRUE(fs::exists(root / "metrics.csv.tmp.12345"));
  { const RunDirectory trainer = RunDirectory::Open(root, RunDirectory::Access::kTrain); }
  EXPECT_FALSE(fs::exists(root / "metrics.csv.tmp.12345"));
  EXPECT_FALSE(fs::exists(root / "checkpoints" / "ckpt-00000002.bin.tmp.777"));
  EXPECT_TRUE(fs::exists(root / "notes.tmp.txt"));
  fs::remove_all(root);
}

TEST(RunDirectory, ConfigHashIgnoresDataDirButNotExperimentKeys) {
  ExperimentConfig a, b, c;
  b.data_dir = "/elsewhere";
  c.td3.gamma = 0.91;
  EXPECT_EQ(RunConfigHash(a), RunConfigHash(b));
  EXPECT_NE(RunConfigHash(a), RunConfigHash(c));
}

TEST(MetricsLog, RestoreDropsRowsWrittenAfterTheCheckpoint) {
  const fs::path dir = TempPath("metrics");
  fs::create_directories(dir);
  MetricsLog log(dir / "metrics.csv", {"episode", "return"});
  log.Start();
  log.Append({0, -1.5});
  log.Append({1, 0.125});
  const std::string at_checkpoint = log.text();
  log.Append({2, 3.0});  // written, then the process "dies"
  EXPECT_EQ(ReadFileBytes(dir / "metrics.csv"), "episode,return\n0,-1.5\n1,0.125\n2,3\n");

  MetricsLog resumed(dir / "metrics.csv", {"episode", "return"});
  resumed.Restore(at_checkpoint);
  EXPECT_EQ(resumed.rows(), 2);
  resumed.Append({2, 4.0});
  EXPECT_EQ(ReadFileBytes(dir / "metrics.csv"), "episode,return\n0,-1.5\n1,0.125\n2,4\n");
  EXPECT_THROW(resumed.Append({1}), std::invalid_argument);
  MetricsLog other(dir / "metrics.csv", {"episode", "loss"});
  EXPECT_THROW(other.Restore(at_checkpoint), std::runtime_error);
  fs::remove_all(dir);
}

// Rows carry 12 significant digits (the precision of every committed metrics.csv) and NaN
// as "nan"; expected texts written by hand.
TEST(MetricsLog, RowsHoldTwelveDigitsAndNanAsAWord) {
  const fs::path dir = TempPath("metrics_format");
  fs::create_directories(dir);
  MetricsLog log(dir / "metrics.csv", {"a", "b", "c", "d"});
  log.Start();
  log.Append({300, -0.1, 1.0 / 3.0, std::nan("")});
  EXPECT_EQ(ReadFileBytes(dir / "metrics.csv"), "a,b,c,d\n300,-0.1,0.333333333333,nan\n");
  MetricsLog bad(dir / "bad.csv", {"a,b"});  // a comma in a column name would shift the columns
  EXPECT_THROW(bad.Start(), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(ProgressReporter, DurationsAndPlainLines) {
  EXPECT_EQ(ProgressReporter::FormatDuration(0), "00:00");
  EXPECT_EQ(ProgressReporter::FormatDuration(754), "12:34");
  EXPECT_EQ(ProgressReporter::FormatDuration(3723), "1:02:03");
  EXPECT_EQ(ProgressReporter::FormatDuration(-1), "--:--");
  std::ostringstream out;
  ProgressReporter plain(100, out, /*live=*/false, /*plain_interval_s=*/1e9);
  plain.Update(10, 3000, "return -5");
  plain.Update(11, 3300, "return -4");  // within the interval: silent
  plain.Finish(100, 30000, "done");
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("10/100 episodes"), std::string::npos);
  EXPECT_NE(text.find("100/100 episodes"), std::string::npos);
  std::ostringstream live_out;
  ProgressReporter live(4, live_out, /*live=*/true);
  live.Update(0, 0, "");
  live.Finish(4, 40, "");
  EXPECT_NE(live_out.str().find("[########################]"), std::string::npos);
}

TEST(StopSignal, SigtermSetsTheFlagInsteadOfKilling) {
  ClearStopRequest();
  InstallStopHandlers();
  EXPECT_FALSE(StopRequested());
  std::raise(SIGTERM);
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(StopSignalNumber(), SIGTERM);
  ClearStopRequest();
  RequestStop();
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(StopSignalNumber(), 0);
  ClearStopRequest();
}

}  // namespace
}  // namespace ecodrive
