// The one closed-loop step against the same step written out by hand (the world stepped
// directly, the certification stage called directly), lane by lane and bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lib/control/constraint_check.h"
#include "lib/loop/closed_loop_step.h"

namespace ecodrive {
namespace {

LeaderPoolPtr Pool() {
  auto pool = std::make_shared<LeaderPool>();
  for (int i = 0; i < 3; ++i) {
    std::vector<double> v;
    for (int k = 0; k < 80; ++k) v.push_back(10.0 + 3.0 * std::sin(0.1 * k + i));
    pool->profiles.push_back(LeaderProfile::FromSpeeds(i, "test", 0.5, v));
  }
  return pool;
}

ExperimentConfig Config() {
  ExperimentConfig cfg;
  cfg.world.episode_steps = 40;
  cfg.mpc.threads = 1;
  return cfg;
}

VecWorld World(const ExperimentConfig& cfg, LeaderPoolPtr pool, int E) {
  WorldOptions wo;
  wo.num_envs = E;
  wo.seed = 7;
  return VecWorld(cfg.world, std::move(pool), wo);
}

TEST(ClosedLoopStep, UncertifiedAppliesTheActionsAndRecordsTheTransition) {
  const ExperimentConfig cfg = Config();
  const int E = 3;
  VecWorld a = World(cfg, Pool(), E), b = World(cfg, Pool(), E);
  ClosedLoopStep step(cfg, E, /*certify=*/false);
  std::vector<StepTally> tallies(E);
  std::vector<std::uint8_t> active(E, 1);
  active[2] = 0;  // stepped with u = 0
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-4.0, 3.0);  // beyond U = [−3, 2]: some input violations
  StepBatch direct;
  int violations_by_hand = 0, input_by_hand = 0;
  for (int k = 0; k < 60; ++k) {
    std::vector<double> u_L(E);
    for (double& u : u_L) u = U(rng);
    step.Step(a, u_L.data(), active.data(), InactiveLanes::kStepWithZero, tallies.data());
    std::vector<double> u = u_L;
    u[2] = 0.0;
    b.Step(u.data(), &direct);
    for (int e = 0; e < E; ++e) {
      const StepInfo& x = step.batch().info[e];
      const StepInfo& y = direct.info[e];
      ASSERT_EQ(x.x_after, y.x_after) << "k " << k << " env " << e;
      ASSERT_EQ(x.reward, y.reward);
      if (!active[e]) continue;
      EXPECT_EQ(step.record(e).u_s, u_L[e]);
      EXPECT_EQ(step.record(e).u_L, u_L[e]);
      EXPECT_FALSE(step.record(e).status.has_value());
      const bool v = !InStateSet(cfg.mpc, y.x_after) || !InInputSet(cfg.mpc, y.u_applied);
      EXPECT_EQ(step.record(e).Violation(), v);
      if (e == 0) {
        violations_by_hand += v;
        input_by_hand += !InInputSet(cfg.mpc, y.u_applied);
      }
    }
  }
  EXPECT_EQ(tallies[0].steps, 60);
  EXPECT_EQ(tallies[0].violation_steps, violations_by_hand);
  EXPECT_EQ(tallies[0].input_violations, input_by_hand);
  EXPECT_GT(input_by_hand, 0);
  EXPECT_EQ(tallies[0].fallbacks, 0);
  EXPECT_EQ(tallies[2].steps, 0);  // inactive lanes are not tallied
}

TEST(ClosedLoopStep, CertifiedIsTheCertificationStageFollowedByTheWorldStep) {
  const ExperimentConfig cfg = Config();
  const int E = 2;
  VecWorld a = World(cfg, Pool(), E), b = World(cfg, Pool(), E);
  ClosedLoopStep step(cfg, E, /*certify=*/true);
  CertificationStage stage(cfg, E);
  std::vector<StepTally> tallies(E);
  std::vector<std::uint8_t> active(E, 1);
  std::vector<CertifiedAction> certified(E);
  StepBatch direct;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-3.0, 2.0);
  int fallbacks = 0, flags = 0, interventions = 0;
  for (int k = 0; k < 50; ++k) {
    std::vector<double> u_L(E);
    for (double& u : u_L) u = U(rng);
    step.Step(a, u_L.data(), active.data(), InactiveLanes::kStepWithZero, tallies.data());
    stage.Certify(b, u_L.data(), active.data(), certified.data());
    std::vector<double> u(E);
    for (int e = 0; e < E; ++e) u[e] = certified[e].u_safe;
    b.Step(u.data(), &direct);
    for (int e = 0; e < E; ++e) {
      const StepRecord& r = step.record(e);
      ASSERT_EQ(r.u_s, certified[e].u_safe) << "k " << k << " env " << e;
      ASSERT_EQ(static_cast<int>(*r.status), certified[e].status);
      ASSERT_EQ(step.batch().info[e].x_after, direct.info[e].x_after);
      const bool flag = stage.Monitor(e, direct.info[e]);
      EXPECT_EQ(r.TubeFlag(), flag);
      fallbacks += certified[e].fallback;
      flags += flag;
      interventions += std::abs(certified[e].u_safe - u_L[e]) > kInterventionThreshold;
    }
    for (const EpisodeSummary& s : direct.finished) {
      step.ResetLane(s.env);
      stage.ResetEnv(s.env);
    }
  }
  EXPECT_EQ(tallies[0].steps + tallies[1].steps, 100);
  EXPECT_EQ(tallies[0].fallbacks + tallies[1].fallbacks, fallbacks);
  EXPECT_EQ(tallies[0].tube_flags + tallies[1].tube_flags, flags);
  EXPECT_EQ(tallies[0].interventions + tallies[1].interventions, interventions);
  EXPECT_GT(interventions, 0);  // random actions: the certifier corrects some
}

TEST(ClosedLoopStep, HeldLanesAreLeftUntouched) {
  const ExperimentConfig cfg = Config();
  const int E = 2;
  VecWorld a = World(cfg, Pool(), E);
  ClosedLoopStep step(cfg, E, /*certify=*/false);
  const std::vector<double> u_L{1.0, 1.0};
  const std::vector<std::uint8_t> active{1, 0};
  const PhysicalState held = a.State(1);
  const int k_held = a.EpisodeStep(1);
  step.Step(a, u_L.data(), active.data(), InactiveLanes::kHold, nullptr);
  EXPECT_EQ(a.State(1).s_c, held.s_c);
  EXPECT_EQ(a.State(1).v_c, held.v_c);
  EXPECT_EQ(a.EpisodeStep(1), k_held);
  EXPECT_EQ(a.EpisodeStep(0), k_held + 1);
  EXPECT_EQ(step.u_s()[1], 0.0);
}

/// u = a fixed gain on x1 and the gap's speed difference; claims a u_L and a status so that the
/// record's decision half can be checked.
class GainController : public Controller {
 public:
  std::string Name() const override { return "gain"; }
  int PredictionHorizon() const override { return 4; }
  ControllerOutput Act(const ControllerInput& in) override {
    ++calls;
    EXPECT_EQ(in.horizon, 4);
    std::vector<double> expected(4);
    in.world->PredictLeaderAcceleration(in.env, 4, expected.data());
    for (int i = 0; i < 4; ++i) EXPECT_EQ(in.a_p_prediction[i], expected[static_cast<std::size_t>(i)]);
    ControllerOutput out;
    out.u = 0.2 * in.x(0) + 0.5 * in.x(1);
    out.u_rl = out.u + 0.25;
    out.status = CertificationStatus::kFallbackShiftedPlan;
    return out;
  }
  int calls = 0;
};

TEST(ClosedLoopStep, ControllerLanesActOnTheirObservationAndTheOthersStepWithZero) {
  const ExperimentConfig cfg = Config();
  const int E = 2;
  VecWorld a = World(cfg, Pool(), E), b = World(cfg, Pool(), E);
  ClosedLoopStep step(cfg.mpc, E);
  GainController gain;
  std::vector<Controller*> controllers{nullptr, &gain};
  std::vector<StepTally> tallies(E);
  StepBatch direct;
  for (int k = 0; k < 30; ++k) {
    const Eigen::Vector2d x = b.CarFollowingState(1);
    std::vector<double> u{0.0, 0.2 * x(0) + 0.5 * x(1)};
    step.Step(a, controllers.data(), InactiveLanes::kStepWithZero, tallies.data());
    b.Step(u.data(), &direct);
    EXPECT_EQ(step.input(1).k, direct.info[1].k);
    EXPECT_EQ(step.input(1).x, x);
    EXPECT_EQ(step.record(1).u_s, u[1]);
    EXPECT_EQ(step.record(1).u_L, u[1] + 0.25);
    EXPECT_GT(step.output(1).solve_time_s, 0.0);  // measured: the controller gave none
    for (int e = 0; e < E; ++e) ASSERT_EQ(step.batch().info[e].x_after, direct.info[e].x_after) << "k " << k;
  }
  EXPECT_EQ(gain.calls, 30);
  EXPECT_EQ(tallies[1].steps, 30);
  EXPECT_EQ(tallies[1].fallbacks_shifted_plan, 30);
  EXPECT_EQ(tallies[1].interventions, 30);  // |u_s − u_L| = 0.25 > 0.1
  EXPECT_EQ(tallies[0].steps, 0);
}

}  // namespace
}  // namespace ecodrive
