// The certification QP against independent references: an affine LQ dynamic programme
// (all constraints slack), KKT conditions, Ipopt vs fast path, fallbacks, state I/O.
#include "lib/safety/tube_mpc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

namespace ecodrive {
namespace {

class TubeMpcTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mpc_ = new TubeMpc(MpcConfig{}, DynamicsConfig{}); }
  static void TearDownTestSuite() { delete mpc_; }
  static TubeMpc* mpc_;
};
TubeMpc* TubeMpcTest::mpc_ = nullptr;

// Unconstrained optimum by backward dynamic programming with affine value functions
// V_i(x) = xᵀ P_i x + 2 p_iᵀ x + const, then x̄₀ = argmin V_0 (no condensing involved).
struct LqReference {
  Eigen::Vector2d x0;
  Eigen::VectorXd u;
};
LqReference AffineLq(const TubeSets& s, int N, const Eigen::VectorXd& ap, double r_l, double u_l) {
  const Eigen::Matrix2d& A = s.dynamics.A;
  const Eigen::Vector2d& Bc = s.dynamics.Bc;
  const Eigen::Vector2d& B = s.dynamics.B;
  std::vector<Eigen::Matrix2d> P(N + 1);
  std::vector<Eigen::Vector2d> p(N + 1);
  std::vector<Eigen::RowVector2d> L(N);  // u_i = L_i x + l_i
  std::vector<double> l(N);
  P[N] = s.lqr.P;
  p[N].setZero();
  for (int i = N - 1; i >= 0; --i) {
    const double ri = s.R + (i == 0 ? r_l : 0.0);
    const double lin = (i == 0 ? -r_l * u_l : 0.0);  // (u − u_L)² = u² − 2u u_L + ...
    // V_{i+1}(A x + Bc u + B a) with d = B a.
    const Eigen::Vector2d d = B * ap(i);
    const double S = ri + Bc.dot(P[i + 1] * Bc);
    const Eigen::RowVector2d Kx = Bc.transpose() * P[i + 1] * A;
    const double k0 = Bc.dot(P[i + 1] * d) + Bc.dot(p[i + 1]) + lin;
    L[i] = -Kx / S;
    l[i] = -k0 / S;
    const Eigen::Matrix2d Acl = A + Bc * L[i];
    const Eigen::Vector2d c = Bc * l[i] + d;
    P[i] = s.Q + L[i].transpose() * ri * L[i] + Acl.transpose() * P[i + 1] * Acl;
    p[i] = L[i].transpose() * ri * l[i] + L[i].transpose() * lin + Acl.transpose() * (P[i + 1] * c + p[i + 1]);
  }
  LqReference out;
  out.x0 = -P[0].ldlt().solve(p[0]);
  out.u.resize(N);
  Eigen::Vector2d x = out.x0;
  for (int i = 0; i < N; ++i) {
    out.u(i) = L[i] * x + l[i];
    x = A * x + Bc * out.u(i) + B * ap(i);
  }
  return out;
}

TEST_F(TubeMpcTest, SlackConstraintsGiveTheUnconstrainedLqSolution) {
  const TubeSets& s = mpc_->sets();
  const int N = mpc_->horizon();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> U(-0.1, 0.1);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd ap(N);
    for (int i = 0; i < N; ++i) ap(i) = U(rng);
    const double u_l = 0.5 * U(rng) * 10;
    const LqReference ref = AffineLq(s, N, ap, MpcConfig{}.r_l, u_l);
    CertifyRequest req;
    req.x = ref.x0 + Eigen::Vector2d(0.1, -0.05);  // x − x̄₀ well inside Z
    req.u_rl = u_l;
    req.predicted_ap = ap;
    TubeMpcState st;
    TubeMpcWorkspace ws;
    const CertifyResult r = mpc_->Certify(req, st, ws);
    ASSERT_EQ(r.status, CertificationStatus::kCertified);
    EXPECT_TRUE(r.fast_path);
    EXPECT_NEAR((r.xbar0 - ref.x0).cwiseAbs().maxCoeff(), 0.0, 1e-9);
    EXPECT_NEAR((r.plan.ubar - ref.u).cwiseAbs().maxCoeff(), 0.0, 1e-9);
    // Precondition of the closed form: every constraint is slack at the optimum.
    for (int i = 0; i < N; ++i) {
      EXPECT_LT(s.Xbar.MaxViolation(r.plan.xbar.row(i).transpose()), -1e-3);
      EXPECT_LT(std::abs(r.plan.ubar(i)), s.Ubar(1) - 1e-3);
    }
    EXPECT_LT(s.Xf.MaxViolation(r.plan.xbar.row(N).transpose()), -1e-3);
    // Ipopt gives the same.
    const CertifyResult ri = mpc_->SolveWithIpopt(req, ws);
    ASSERT_EQ(ri.status, CertificationStatus::kCertified) << ri.message;
    EXPECT_NEAR((ri.plan.ubar - ref.u).cwiseAbs().maxCoeff(), 0.0, 1e-6);
    // Pure RMPC with ā = 0 and x ∈ Z: x̄₀ = 0, ū = 0, u_s = K x.
    CertifyRequest pure;
    pure.x = Eigen::Vector2d(0.3, -0.2);
    st.Reset();  // an unrelated request, not the next step (the preview memory would shift)
    const CertifyResult rp = mpc_->Certify(pure, st, ws);
    EXPECT_NEAR(rp.xbar0.norm(), 0.0, 1e-9);
    EXPECT_NEAR(rp.u_safe, s.lqr.K * pure.x, 1e-9);
  }
}

// KKT conditions recomputed in the test: multipliers of the rows active at the returned
// solution by non-negative least squares of the stationarity equation.
void ExpectKkt(const CondensedQp& qp, const Eigen::VectorXd& f, const Eigen::VectorXd& h,
               const Eigen::VectorXd& z, double tol_primal, double tol_stat) {
  const Eigen::VectorXd slack = h - qp.G * z;
  EXPECT_GE(slack.minCoeff(), -tol_primal);
  std::vector<int> act;
  for (int r = 0; r < qp.m; ++r)
    if (slack(r) < 1e-6) act.push_back(r);
  Eigen::MatrixXd GA(act.size(), qp.n);
  for (std::size_t k = 0; k < act.size(); ++k) GA.row(k) = qp.G.row(act[k]);
  const Eigen::VectorXd g = qp.H * z + f;
  // min ‖g + G_Aᵀ λ‖ over λ (least squares); λ must come out ≥ 0 and the residual ≈ 0.
  Eigen::VectorXd lam = Eigen::VectorXd::Zero(act.size());
  if (!act.empty()) lam = GA.transpose().colPivHouseholderQr().solve(-g);
  EXPECT_LE((g + GA.transpose() * lam).cwiseAbs().maxCoeff(), tol_stat * (1 + f.cwiseAbs().maxCoeff()));
  if (!act.empty()) {
    EXPECT_GE(lam.minCoeff(), -1e-6);
  }
}

TEST_F(TubeMpcTest, KktConditionsHoldWithActiveConstraints) {
  const int N = mpc_->horizon();
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> X1(-1.5, 30.0), X2(-4.5, 4.5), UL(-3, 3), AP(-1, 1);
  int active_cases = 0, certified = 0;
  TubeMpcWorkspace ws;
  for (int trial = 0; trial < 60; ++trial) {
    CertifyRequest req;
    req.x = Eigen::Vector2d(X1(rng), X2(rng));
    if (trial % 3 == 0) req.u_rl.reset(); else req.u_rl = UL(rng);
    req.predicted_ap = Eigen::VectorXd::Constant(N, AP(rng));
    TubeMpcState st;
    const CertifyResult r = mpc_->Certify(req, st, ws);
    if (r.status != CertificationStatus::kCertified) continue;
    ++certified;
    const CondensedQp& qp = mpc_->qp(req.u_rl.has_value());
    QpInstance inst;
    MakeQpInstance(qp, req.x, req.predicted_ap, req.u_rl.value_or(0.0), kStopRowInactiveSpeed, kSavableRowInactiveBound, &inst);
    Eigen::VectorXd z(qp.n);
    z << r.xbar0, r.plan.ubar;
    const Eigen::VectorXd slack = inst.h - qp.G * z;
    if ((slack.array() < 1e-6).any()) ++active_cases;
    ExpectKkt(qp, inst.f, inst.h, z, 1e-8, 1e-7);
    // u_s in U, the tube constraint and the plan's own constraints.
    EXPECT_LE(std::abs(r.u_safe), 3.0 + 1e-12);
    EXPECT_TRUE(mpc_->sets().Z.Contains(req.x - r.xbar0, 1e-8));
    // Fast path and Ipopt agree (Ipopt is slow: every fourth case).
    if (trial % 4 != 0) continue;
    const CertifyResult ri = mpc_->SolveWithIpopt(req, ws);
    ASSERT_EQ(ri.status, CertificationStatus::kCertified);
    EXPECT_NEAR(ri.u_safe, r.u_safe, 1e-5);
    EXPECT_NEAR(ri.cost, r.cost, 1e-5 * (1 + std::abs(r.cost)));
  }
  EXPECT_GT(certified, 40);
  EXPECT_GT(active_cases, 10);
}

TEST_F(TubeMpcTest, StateOutsideXIsInfeasibleAndNeverCrashes) {
  TubeMpcState st;
  TubeMpcWorkspace ws;
  CertifyRequest req;
  req.x = Eigen::Vector2d(-3.0, 0.0);  // x1 < −2
  req.u_rl = 2.5;
  CertifyResult r = mpc_->Certify(req, st, ws);
  EXPECT_EQ(r.status, CertificationStatus::kBackupBrake);  // safe formulation: brake backup
  EXPECT_EQ(r.qp, QpOutcome::kInfeasible);
  EXPECT_EQ(r.u_safe, -3.0);  // speed unknown: the limit
  MpcConfig paper;
  paper.backup = BackupPolicy::kLinearFeedback;
  paper.brake_savable = false;
  const TubeMpc paper_mpc(paper, DynamicsConfig{});
  st.Reset();
  r = paper_mpc.Certify(req, st, ws);
  EXPECT_EQ(r.status, CertificationStatus::kInfeasible);
  EXPECT_NEAR(r.u_safe, std::clamp(double(mpc_->K() * req.x), -3.0, 3.0), 1e-12);
  req.x(0) = std::nan("");
  r = mpc_->Certify(req, st, ws);
  EXPECT_EQ(r.status, CertificationStatus::kInvalidInput);
  EXPECT_TRUE(std::isfinite(r.u_safe));
}

TEST_F(TubeMpcTest, NonFiniteRlActionIsInvalidNotPureRmpc) {
  TubeMpcState st;
  TubeMpcWorkspace ws;
  CertifyRequest req;
  req.x = Eigen::Vector2d(1.0, 0.5);
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    req.u_rl = bad;
    EXPECT_EQ(mpc_->Certify(req, st, ws).status, CertificationStatus::kInvalidInput);
  }
  req.u_rl.reset();  // pure RMPC, asked for explicitly
  EXPECT_EQ(mpc_->Certify(req, st, ws).status, CertificationStatus::kCertified);
}

TEST_F(TubeMpcTest, HugeRlActionCertifiesLikeTheBoundOfU) {
  CertifyRequest at_bound, huge;
  at_bound.x = huge.x = Eigen::Vector2d(1.0, 0.5);
  at_bound.u_rl = 3.0;
  huge.u_rl = 1e100;
  TubeMpcState s1, s2;
  TubeMpcWorkspace ws;
  const CertifyResult a = mpc_->Certify(at_bound, s1, ws), b = mpc_->Certify(huge, s2, ws);
  ASSERT_EQ(b.status, CertificationStatus::kCertified);
  EXPECT_EQ(a.u_safe, b.u_safe);
}

TEST_F(TubeMpcTest, FallbackFollowsTheShiftedPlanThenLinearFeedback) {
  MpcConfig paper;  // the paper's backup
  paper.backup = BackupPolicy::kLinearFeedback;
  paper.brake_savable = false;
  const TubeMpc paper_mpc(paper, DynamicsConfig{});
  const TubeMpc* mpc_ = &paper_mpc;
  const int N = mpc_->horizon();
  TubeMpcState st;
  TubeMpcWorkspace ws;
  CertifyRequest ok;
  ok.x = Eigen::Vector2d(5.0, 1.0);
  ok.u_rl = 1.0;
  const CertifyResult first = mpc_->Certify(ok, st, ws);
  ASSERT_EQ(first.status, CertificationStatus::kCertified);
  CertifyRequest bad;
  bad.x = Eigen::Vector2d(-2.5, 0.5);  // infeasible
  bad.u_rl = 3.0;
  for (int j = 1; j <= N - 1; ++j) {
    const CertifyResult r = mpc_->Certify(bad, st, ws);
    ASSERT_EQ(r.status, CertificationStatus::kFallbackShiftedPlan);
    EXPECT_EQ(r.plan_age, j);
    const double expect = first.plan.ubar(j) + mpc_->K() * (bad.x - first.plan.xbar.row(j).transpose());
    EXPECT_NEAR(r.u_safe, std::clamp(expect, -3.0, 3.0), 1e-12);
    EXPECT_NE(r.u_safe, *bad.u_rl);
  }
  const CertifyResult last = mpc_->Certify(bad, st, ws);
  EXPECT_EQ(last.status, CertificationStatus::kFallbackLinearFeedback);
  EXPECT_NEAR(last.u_safe, std::clamp(double(mpc_->K() * bad.x), -3.0, 3.0), 1e-12);
  st.Reset();
  EXPECT_FALSE(st.has_plan());
}

TEST_F(TubeMpcTest, StateSaveLoadRoundTripsExactly) {
  TubeMpcState a;
  TubeMpcWorkspace ws;
  CertifyRequest req;
  req.x = Eigen::Vector2d(3.0, -1.0);
  req.u_rl = -2.0;
  mpc_->Certify(req, a, ws);
  std::stringstream ss;
  a.Save(ss);
  TubeMpcState b;
  b.Load(ss);
  EXPECT_TRUE(a == b);
  // Same next result bit for bit.
  req.x = Eigen::Vector2d(2.9, -0.8);
  const CertifyResult ra = mpc_->Certify(req, a, ws);
  const CertifyResult rb = mpc_->Certify(req, b, ws);
  EXPECT_EQ(ra.u_safe, rb.u_safe);
  std::stringstream garbage("nonsense");
  EXPECT_THROW(b.Load(garbage), std::runtime_error);
}

}  // namespace
}  // namespace ecodrive
