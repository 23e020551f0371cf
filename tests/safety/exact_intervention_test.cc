// The exact minimal intervention (lib/safety/exact_intervention.h) against an independent
// LP of the achievable applied inputs (exact_intervention_check.h): u_s = u_L where a
// feasible plan applies u_L, else the closest achievable input. The 1000-state version at
// N = 50 is exact_intervention_slow_test.cc.
#include <gtest/gtest.h>

#include "lib/safety/exact_intervention.h"
#include "tests/safety/exact_intervention_check.h"

namespace ecodrive {
namespace {

using testing_exact::FilterConfig;
using testing_exact::RunExactCheck;

TEST(ExactIntervention, AppliesTheRlActionWhereverTheLpSaysItIsAchievable) {
  const TubeMpc mpc(FilterConfig(/*horizon=*/10), DynamicsConfig{});
  testing_exact::ExpectExact(RunExactCheck(mpc, /*certifiable=*/20, /*outside=*/6, /*seed=*/11), 20, 6, 10);
}

TEST(ExactIntervention, PaperObjectiveAndPureRmpcTakeNoSecondSolve) {
  // Nothing changes without min_intervention: the paper objective's u_s is its QP's optimum
  // (bitwise what the first solve gives), and MakeInterventionExact leaves z alone.
  MpcConfig paper = FilterConfig(10);
  paper.objective = "paper";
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
