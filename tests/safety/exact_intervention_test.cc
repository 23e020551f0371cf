// The exact minimal intervention (lib/safety/exact_intervention.h) against an independent
// LP of the achievable applied inputs (exact_intervention_reference.h): u_s = u_L where a
// feasible plan applies u_L, else the closest achievable input. The 1000-state version at
// N = 50 is exact_intervention_slow_test.cc and benchmarks/exact_intervention_experiment.cc.
#include <gtest/gtest.h>

#include "lib/safety/exact_intervention.h"
#include "tests/safety/exact_intervention_expect.h"

namespace ecodrive {
namespace {

using exact_reference::ExpectExact;
using exact_reference::MinInterventionConfig;
using exact_reference::RunExactCheck;

/// The formulation without the applied-input upper row (savable and speed-limit rows off).
MpcConfig WithoutUpperRow(int horizon) {
  MpcConfig c = MinInterventionConfig(horizon);
  c.brake_savable = false;
  c.respect_speed_limit = false;
  return c;
}

TEST(ExactIntervention, AppliesTheRlActionWhereverTheLpSaysItIsAchievable) {
  // The default formulation: the savable row and (30 % of the states) a binding speed limit.
  const TubeMpc mpc(MinInterventionConfig(/*horizon=*/10), DynamicsConfig{});
  const exact_reference::ExactCheckCounts c = RunExactCheck(mpc, /*certifiable=*/14, /*outside=*/3, /*seed=*/12);
  ExpectExact(c, 14, 3, 10);
  EXPECT_GT(c.speed_limited, 0);  // the speed limit's bound was the upper row's on some states
  EXPECT_GT(c.skipped_braking, 0);  // and unsavable draws were met (braking, no QP)
}

TEST(ExactIntervention, AppliesTheRlActionWithoutTheUpperRow) {
  const TubeMpc mpc(WithoutUpperRow(/*horizon=*/10), DynamicsConfig{});
  ExpectExact(RunExactCheck(mpc, /*certifiable=*/8, /*outside=*/2, /*seed=*/11), 8, 2, 10);
}

TEST(ExactIntervention, PaperObjectiveAndPureRmpcTakeNoSecondSolve) {
  // Nothing changes without min_intervention: the paper objective's u_s is its QP's optimum
  // (bitwise what the first solve gives), and MakeInterventionExact leaves z alone.
  MpcConfig paper = WithoutUpperRow(10);
  paper.objective = MpcObjective::kPaper;
  const TubeMpc mpc(paper, DynamicsConfig{});
  const CondensedQp& qp = mpc.qp(true);
  CertifyRequest req;
  req.x = Eigen::Vector2d(0.5, -1.0);
  req.v_c = 10.0;
  req.u_rl = 2.5;
  req.predicted_ap = Eigen::VectorXd::Constant(10, 0.3);
  TubeMpcState state;
  TubeMpcWorkspace ws;
  const CertifyResult r = mpc.Certify(req, state, ws);
  ASSERT_EQ(r.status, CertificationStatus::kCertified);
  QpInstance inst;
  MakeQpInstance(qp, req.x, req.predicted_ap, *req.u_rl, *req.v_c, kSavableRowInactiveBound, &inst);
  DualActiveSetWorkspace das;
  DualActiveSetResult first;
  DualActiveSetOptions options;
  options.max_iterations = 6 * (10 + 2);
  SolveDualActiveSet(qp, inst, {}, options, &das, &first);
  ASSERT_TRUE(first.solved);
  EXPECT_EQ(r.ubar0, first.z(2));
  EXPECT_EQ(r.xbar0, first.z.head<2>());
  EXPECT_EQ(r.iterations, first.iterations);
  Eigen::VectorXd z = first.z;
  const ExactInterventionResult e =
      MakeInterventionExact(qp, &inst, *req.u_rl - mpc.K().dot(req.x), first.active, options, &das, &z);
  EXPECT_EQ(e.step, ExactInterventionStep::kAlreadyExact);
  EXPECT_EQ(e.iterations, 0);
  EXPECT_EQ(z, first.z);
}

}  // namespace
}  // namespace ecodrive
