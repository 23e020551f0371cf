// `ecodrive sweep --jobs 2` (two local worker processes, no MPI): the same job directories
// and tables as the sequential sweep, with both workers training; and a worker SIGKILLed
// mid-training, after which a rerun finishes the sweep with the results of an uninterrupted
// one (--jobs under mpirun is refused: sweep_mpi_test.cc).
#include <gtest/gtest.h>

#include "tests/distributed/sweep_test_support.h"

namespace ecodrive {
namespace {
using testing_support::SweepLauncher;

const SweepLauncher kTwoLocalJobs{0, {"--jobs", "2"}};

TEST(SweepLocalJobsTest, TwoWorkersShareTheJobsAndMatchTheSequentialSweep) {
  testing_support::ExpectParallelQuickSweepEqualsSequential(kTwoLocalJobs, "local_sweep");
}

TEST(SweepLocalJobsTest, AWorkerKilledMidTrainingIsFinishedByTheRerun) {
  testing_support::ExpectKilledWorkerFinishedByRerun(kTwoLocalJobs, "local_sweep_kill");
}

}  // namespace
}  // namespace ecodrive
