// The trainer's checkpoint section (TrainingCounters) and its fallbacks.csv row
// (FallbackEvent), the two pieces of the loop's state and output that live beside it.
#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "lib/safety/tube_mpc.h"
#include "lib/train/fallback_event.h"
#include "lib/train/training_counters.h"

namespace ecodrive {
namespace {

TrainingCounters Filled() {
  TrainingCounters a;
  a.rng.seed(7);
  a.rng.discard(3);
  a.episodes_started = 5;
  a.episodes_done = 3;
  a.transitions = 1234;
  a.updates = 1000;
  a.vec_steps = 617;
  a.last_checkpoint_episodes = 2;
  a.critic_sum = 1.5;
  a.actor_sum = -2.25;
  a.q_sum = 0.125;
  a.critic_n = 1000;
  a.actor_n = 500;
  a.active = {1, 0};
  a.exploration_index = {4, 3};
  a.acc.assign(2, EnvAccumulator{});
  a.acc[0].r_c = 0.5;
  a.acc[1].q_sum0 = 3.0;
  a.acc[1].actor_n0 = 9;
  a.tallies.assign(2, StepTally{});
  return a;
}

TEST(TrainingCounters, RoundTripRestoresEveryCounterAndTheStream) {
  TrainingCounters a = Filled();
  const std::string bytes = a.Bytes(2, 12.5);
  TrainingCounters b;
  EXPECT_EQ(b.LoadBytes(bytes, 2), 12.5);
  EXPECT_EQ(b.Bytes(2, 12.5), bytes);
  EXPECT_EQ(b.episodes_started, 5);
  EXPECT_EQ(b.episodes_done, 3);
  EXPECT_EQ(b.vec_steps, 617);
  EXPECT_EQ(b.actor_sum, -2.25);
  EXPECT_EQ(b.exploration_index, a.exploration_index);
  EXPECT_EQ(b.acc[0].r_c, 0.5);
  EXPECT_EQ(b.acc[1].q_sum0, 3.0);
  EXPECT_EQ(b.acc[1].actor_n0, 9);
  // The exploration stream continues where it stood: the next draws are the same.
  for (int i = 0; i < 4; ++i) EXPECT_EQ(b.rng(), a.rng());
}

TEST(TrainingCounters, RefusesAnotherEnvCountAndTruncatedBytes) {
  const std::string bytes = Filled().Bytes(2, 1.0);
  TrainingCounters c;
  try {
    c.LoadBytes(bytes, 3);
    FAIL() << "loaded a section of 2 envs as 3";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("train.num_envs"), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(TrainingCounters().LoadBytes(bytes.substr(0, bytes.size() - 1), 2));
  EXPECT_ANY_THROW(TrainingCounters().LoadBytes(bytes + "x", 2));
}

double Column(const FallbackEvent& e, const std::string& name) {
  const auto columns = FallbackEvent::Columns();
  const auto it = std::find(columns.begin(), columns.end(), name);
  EXPECT_NE(it, columns.end()) << name;
  return e.Values().at(static_cast<std::size_t>(it - columns.begin()));
}

TEST(FallbackEvent, UncertifiedAndCertifiedRows) {
  FallbackEvent e;
  e.exploration_index = 7;
  e.env = 1;
  e.k = 42;
  e.x = {10.5, -0.25};
  e.u_rl = 1.5;
  e.u_safe = -0.5;
  e.x_next = {10.25, -0.5};
  e.violation = true;
  ASSERT_EQ(e.Values().size(), FallbackEvent::Columns().size());
  EXPECT_EQ(Column(e, "exploration_index"), 7.0);
  EXPECT_EQ(Column(e, "k"), 42.0);
  EXPECT_EQ(Column(e, "x1"), 10.5);
  EXPECT_EQ(Column(e, "x2_next"), -0.5);
  EXPECT_EQ(Column(e, "u_safe"), -0.5);
  EXPECT_EQ(Column(e, "violation"), 1.0);
  EXPECT_EQ(Column(e, "tube_flag"), 0.0);
  // Not certified (rl): status and qp −1, plan_age 0.
  EXPECT_EQ(Column(e, "status"), -1.0);
  EXPECT_EQ(Column(e, "qp"), -1.0);
  EXPECT_EQ(Column(e, "plan_age"), 0.0);
  // Certified: the enum indices as documented in TRAINING.md (kFallbackShiftedPlan = 1,
  // QpOutcome::kInfeasible = 1, in their declaration order).
  CertifiedAction c;
  c.status = static_cast<int>(CertificationStatus::kFallbackShiftedPlan);
  c.qp = static_cast<int>(QpOutcome::kInfeasible);
  c.plan_age = 3;
  e.certification = c;
  EXPECT_EQ(Column(e, "status"), 1.0);
  EXPECT_EQ(Column(e, "qp"), 1.0);
  EXPECT_EQ(Column(e, "plan_age"), 3.0);
}

}  // namespace
}  // namespace ecodrive
