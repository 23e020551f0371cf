// The falsifier on the real closed loop: two negative controls that show how hard it looks
// (it finds the collision that a weakened certificate or a leader beyond the bound allows),
// and the positive case (no collision with the invariant on, and a closest approach within
// 0.3 m of collision_gap + margin: the search got close).
#include <gtest/gtest.h>

#include "lib/config/config_error.h"
#include "lib/config/config_loader.h"
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "lib/falsify/falsifier.h"
#include "lib/falsify/falsify_report.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

/// A small search: constant-speed prediction (no preview), the optimistic measurement
/// error, d0 = 0, 30 s cases.
ExperimentConfig SmallSearch(bool brake_savable, const std::vector<std::string>& controllers) {
  ExperimentConfig c = LoadExperimentConfig("");
  c.mpc.brake_savable = brake_savable;
  c.mpc.backup = BackupPolicy::kBrake;
  c.mpc.threads = 1;
  FalsifyConfig& f = c.falsify;
  f.controllers = controllers;
  f.predictors = {"constant_speed"};
  f.noise = {"measurement_optimistic"};
  f.standstill_distances = {0.0};
  f.duration = 30.0;
  f.random_candidates = 40;
  f.improvement_steps = 20;
  f.seed = 5;
  return c;
}

double WorstGapRobustness(const FalsifyOutcome& o) {
  return o.candidates.at(static_cast<std::size_t>(o.worst_gap)).result.gap_robustness;
}

TEST(Falsifier, NegativeControlInvariantOffFindsACollision) {
  const ExperimentConfig c = SmallSearch(false, {"rmpc", "adversarial_max"});
  Falsifier f(c);
  const FalsifyOutcome o = f.Run();
  EXPECT_EQ(static_cast<int>(o.candidates.size()), f.planned_candidates());
  EXPECT_TRUE(o.any_collision());
  // A collision is a gap <= collision_gap, i.e. a robustness <= −margin.
  EXPECT_LE(WorstGapRobustness(o), -c.mpc.brake_savable_margin);
  const int first = o.first_collision();
  ASSERT_GE(first, 0);
  for (int j = 0; j < first; ++j) EXPECT_FALSE(o.candidates[static_cast<std::size_t>(j)].result.collision);

  // The report: one CSV row per candidate; the worst profile replays through the drive-cycle
  // loader (what eval.leader_files reads) with the same speeds and accelerations.
  const std::string csv = CandidatesCsv(o);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), o.candidates.size() + 1);
  const LeaderProfile worst = f.ProfileOf(o.candidates[static_cast<std::size_t>(o.worst_gap)]);
  const std::string path = ::testing::TempDir() + "/falsify_worst_gap.csv";
  std::ofstream(path) << LeaderProfileCsv(worst);
  const LeaderProfile replayed = LoadDriveCycle(path, worst.tau);
  std::remove(path.c_str());
  ASSERT_EQ(replayed.size(), worst.size());
  for (int k = 0; k < worst.size(); ++k) {
    EXPECT_NEAR(replayed.Speed(k), worst.Speed(k), 1e-12) << k;
    EXPECT_NEAR(replayed.Accel(k), worst.Accel(k), 1e-10) << k;
  }
}

TEST(Falsifier, NegativeControlLeaderBeyondTheBoundFindsACollisionWithTheInvariantOn) {
  ExperimentConfig c = SmallSearch(true, {"adversarial_max"});
  c.falsify.leader_decel_extra = 0.5;  // the leader brakes at up to 5.0 m/s², the certificate assumes 4.5
  Falsifier f(c);
  EXPECT_DOUBLE_EQ(f.bounds().decel_max, c.mpc.leader_decel_max + 0.5);
  const FalsifyOutcome o = f.Run();
  EXPECT_TRUE(o.any_collision());
}

TEST(Falsifier, InvariantOnWithinTheBoundNoCollisionAndItGotClose) {
  const ExperimentConfig c = SmallSearch(true, {"rmpc", "adversarial_max"});
  Falsifier f(c);
  const FalsifyOutcome o = f.Run();
  EXPECT_FALSE(o.any_collision());
  const double worst = WorstGapRobustness(o);
  EXPECT_GT(worst, -c.mpc.brake_savable_margin);  // no collision
  EXPECT_LE(worst, 0.3);                           // within 0.3 m of collision_gap + margin
  EXPECT_GT(o.improvements_gap, 0);                // the local improvement did its part
}

TEST(Falsifier, RmpcRlWithoutAPolicyIsRefusedBeforeAnyCase) {
  EXPECT_THROW(Falsifier(SmallSearch(true, {"rmpc_rl"})), ConfigError);
}

}  // namespace
}  // namespace ecodrive
