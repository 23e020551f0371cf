// Long closed-loop sweep (LABELS slow): many seeds, longer runs, every leader/disturbance
// combination, pure RMPC and adversarial random RL actions.
#include <gtest/gtest.h>

#include "tests/safety/closed_loop_sim.h"

namespace ecodrive {
namespace {

using testing_sim::Disturbance;

TEST(ClosedLoopSweep, ManySeedsNeverLeaveXOrUAndNeverCollide) {
  const TubeMpc mpc(MpcConfig::PaperFormulation(), DynamicsConfig{});
  const DynamicsConfig dyn;
  const int steps = 400;
  long total = 0, certified = 0;
  double min_gap = 1e300;
  for (const bool braking : {true, false}) {
    const auto ap = braking ? testing_sim::HardBraking(dyn.tau, steps + 60) : testing_sim::StopAndGo(dyn.tau, steps + 60);
    for (const Disturbance d : {Disturbance::kRandom, Disturbance::kVertex, Disturbance::kWorstConstant}) {
      for (const bool rl : {false, true}) {
        for (std::uint64_t seed = 100; seed < 125; ++seed) {
          const testing_sim::RunStats st = testing_sim::RunLoop(mpc, dyn, ap, braking ? 15.0 : 6.0, steps, d, rl, seed);
          total += st.steps;
          certified += st.certified;
          min_gap = std::min(min_gap, st.min_gap);
        }
      }
    }
  }
  EXPECT_GT(min_gap, 0.0);
  EXPECT_EQ(certified, total);
  RecordProperty("min_gap_mm", static_cast<int>(1000 * min_gap));
}

}  // namespace
}  // namespace ecodrive
