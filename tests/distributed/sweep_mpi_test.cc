// `mpirun --oversubscribe -n 2 ecodrive sweep`: the same job directories and tables as the
// sequential sweep, with both ranks working; and a rank SIGKILLed mid-training, after which
// a rerun finishes the sweep with the results of an uninterrupted one; --jobs is refused.
#include <gtest/gtest.h>

#include "tests/distributed/sweep_test_support.h"

namespace ecodrive {
namespace {
using testing_support::SweepLauncher;

TEST(SweepMpiTest, TwoRanksShareTheJobsAndMatchTheSequentialSweep) {
  testing_support::ExpectParallelQuickSweepEqualsSequential(SweepLauncher{2, {}}, "mpi_sweep");
}

TEST(SweepMpiTest, ARankKilledMidTrainingIsFinishedByTheRerun) {
  testing_support::ExpectKilledWorkerFinishedByRerun(SweepLauncher{2, {}}, "mpi_sweep_kill");
}

TEST(SweepMpiTest, LocalJobsUnderMpirunAreRefusedWithExitCode2) {
  const auto out = testing_support::ScratchPath("mpi_sweep_jobs");
  const int code = testing_support::RunEcodrive(
      {"sweep", testing_support::kConfigs + "sweeps/quick.yaml", "--out", out.string(), "--jobs", "2"}, 1,
      out.string() + ".log");
  const std::string log = testing_support::ReadText(out.string() + ".log");
  EXPECT_EQ(code, 2) << log;
  EXPECT_NE(log.find("--jobs starts local worker processes"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(out / "jobs.txt"));
  std::filesystem::remove_all(out);
  std::filesystem::remove(out.string() + ".log");
}

}  // namespace
}  // namespace ecodrive
