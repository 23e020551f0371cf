// The minimal-intervention objective (mpc.objective = min_intervention) against references
// built in the test from a rollout of the nominal dynamics (no condensed matrices): its
// Hessian and gradient by exact finite differences of the stated cost, the KKT system of a
// known active set, and Ipopt's sparse form against the active set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lib/safety/tube_mpc.h"

namespace ecodrive {
namespace {

MpcConfig MinInterventionConfig() {
  MpcConfig c;
  c.objective = MpcObjective::kMinIntervention;
  return c;
}

class MinInterventionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mpc_ = new TubeMpc(MinInterventionConfig(), DynamicsConfig{}); }
  static void TearDownTestSuite() { delete mpc_; }
  static TubeMpc* mpc_;
};
TubeMpc* MinInterventionTest::mpc_ = nullptr;

// The stated cost of z = [x̄₀, ū₀ … ū_{N−1}] by rollout:
//   R_l(u_s − u_L)² + ρ J_p(x̄₀, ū₀' , ū₁ …),  u_s = ū₀ + K(x − x̄₀),  ū₀' = u_L − K(x − x̄₀).
double StatedCost(const TubeSets& s, const MpcConfig& c, const Eigen::Vector2d& x, const Eigen::VectorXd& ap,
                  double u_l, const Eigen::VectorXd& z) {
  const int N = c.horizon;
  const Eigen::Vector2d xbar0 = z.head<2>();
  const double u_s = z(2) + s.lqr.K.dot(x - xbar0);
  Eigen::VectorXd u = z.tail(N);
  u(0) = u_l - s.lqr.K.dot(x - xbar0);
  double jp = 0.0;
  Eigen::Vector2d xb = xbar0;
  for (int i = 0; i < N; ++i) {
    jp += xb.dot(s.Q * xb) + s.R * u(i) * u(i);
    xb = s.dynamics.A * xb + s.dynamics.Bc * u(i) + s.dynamics.B * ap(i);
  }
  jp += xb.dot(s.lqr.P * xb);
  return c.r_l * (u_s - u_l) * (u_s - u_l) + c.intervention_regularizer * jp;
}

// The cost is quadratic: second differences with step 1 are its Hessian exactly (up to
// rounding), central first differences its gradient.
struct Quadratic {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;  // gradient at 0
};
Quadratic FiniteDifferenceQuadratic(const TubeSets& s, const MpcConfig& c, const Eigen::Vector2d& x,
                                    const Eigen::VectorXd& ap, double u_l) {
  const int n = c.horizon + 2;
  auto J = [&](const Eigen::VectorXd& z) { return StatedCost(s, c, x, ap, u_l, z); };
  const Eigen::VectorXd z0 = Eigen::VectorXd::Zero(n);
  const double f0 = J(z0);
  Quadratic q;
  q.H.resize(n, n);
  q.g.resize(n);
  std::vector<double> fi(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd ei = Eigen::VectorXd::Unit(n, i);
    fi[i] = J(ei);
    q.g(i) = 0.5 * (fi[i] - J(-ei));
  }
  // J(e_i + e_j) − J(e_i) − J(e_j) + J(0) = H_ij;  J(2e_i) − 2J(e_i) + J(0) = H_ii.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j)
      q.H(i, j) = q.H(j, i) = J(Eigen::VectorXd::Unit(n, i) + Eigen::VectorXd::Unit(n, j)) - fi[i] - fi[j] + f0;
    q.H(i, i) = J(2.0 * Eigen::VectorXd::Unit(n, i)) - 2.0 * fi[i] + f0;
  }
  return q;
}

Eigen::VectorXd PlanVector(const CertifyResult& r) {
  Eigen::VectorXd z(r.plan.ubar.size() + 2);
  z << r.xbar0, r.plan.ubar;
  return z;
}

TEST_F(MinInterventionTest, CondensedCostIsTheStatedCost) {
  // ½zᵀHz + fᵀz + c0 of the condensed QP equals the rollout of the stated cost.
  const TubeSets& s = mpc_->sets();
  const MpcConfig& c = mpc_->config();
  const CondensedQp& qp = mpc_->qp(true);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector2d x(10 * U(rng), 3 * U(rng));
    Eigen::VectorXd ap(c.horizon), z(qp.n);
    for (int i = 0; i < c.horizon; ++i) ap(i) = U(rng);
    for (int i = 0; i < qp.n; ++i) z(i) = 2 * U(rng);
    const double u_l = 3 * U(rng);
    QpInstance inst;
    MakeQpInstance(qp, x, ap, u_l, kStopRowInactiveSpeed, kSavableRowInactiveBound, &inst);
    const double condensed = 0.5 * z.dot(qp.H * z) + inst.f.dot(z) + inst.c0;
    const double stated = StatedCost(s, c, x, ap, u_l, z);
    EXPECT_NEAR(condensed, stated, 1e-9 * (1 + std::abs(stated)));
  }
}

// The optimum for a given active set: the KKT system [H G_Aᵀ; G_A 0][z; λ] = [−g; h_A] of
// the finite-difference quadratic (the constraint rows are the QP's, the cost is not).
struct KktReference {
  Eigen::VectorXd z, lambda;
};
KktReference SolveKkt(const Quadratic& q, const CondensedQp& qp, const Eigen::VectorXd& h, const std::vector<int>& active) {
  const int n = qp.n, k = static_cast<int>(active.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + k, n + k);
  Eigen::VectorXd rhs(n + k);
  kkt.topLeftCorner(n, n) = q.H;
  rhs.head(n) = -q.g;
  for (int j = 0; j < k; ++j) {
    kkt.block(n + j, 0, 1, n) = qp.G.row(active[j]);
    kkt.block(0, n + j, n, 1) = qp.G.row(active[j]).transpose();
    rhs(n + j) = h(active[j]);
  }
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
  return {sol.head(n), sol.tail(k)};
}

std::vector<int> ActiveRows(const CondensedQp& qp, const Eigen::VectorXd& h, const Eigen::VectorXd& z) {
  const Eigen::VectorXd slack = h - qp.G * z;
  std::vector<int> act;
  for (int r = 0; r < qp.m; ++r)
    if (slack(r) < 1e-6) act.push_back(r);
  return act;
}

TEST_F(MinInterventionTest, SmallActionsNearTheReferenceAreAppliedExactly) {
  // Only tube rows (or none) are active here: they bound x̄₀, not u_s, so u_s = u_L.
  const TubeSets& s = mpc_->sets();
  const MpcConfig& c = mpc_->config();
  const int N = c.horizon;
  const CondensedQp& qp = mpc_->qp(true);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  TubeMpcWorkspace ws;
  int unconstrained = 0;
  for (int trial = 0; trial < 10; ++trial) {
    CertifyRequest req;
    req.x = Eigen::Vector2d(1.0 + U(rng), 0.3 * U(rng));
    req.predicted_ap.resize(N);
    for (int i = 0; i < N; ++i) req.predicted_ap(i) = 0.1 * U(rng);
    const double u_l = 0.8 * U(rng);
    req.u_rl = u_l;
    TubeMpcState st;
    const CertifyResult r = mpc_->Certify(req, st, ws);
    ASSERT_EQ(r.status, CertificationStatus::kCertified) << r.message;
    EXPECT_NEAR(r.u_safe, u_l, 1e-9);
    const Eigen::VectorXd z = PlanVector(r);
    QpInstance inst;
    MakeQpInstance(qp, req.x, req.predicted_ap, u_l, kStopRowInactiveSpeed, kSavableRowInactiveBound, &inst);
    const std::vector<int> act = ActiveRows(qp, inst.h, z);
    for (int row : act) EXPECT_EQ(qp.row_kind[row], QpRowKind::kTube);
    if (act.empty()) ++unconstrained;
    const KktReference ref = SolveKkt(FiniteDifferenceQuadratic(s, c, req.x, req.predicted_ap, u_l), qp, inst.h, act);
    EXPECT_LE((z - ref.z).cwiseAbs().maxCoeff(), 1e-6 * (1 + ref.z.cwiseAbs().maxCoeff()));
    if (!act.empty()) {
      EXPECT_GE(ref.lambda.minCoeff(), -1e-9);
    }
    EXPECT_NEAR(ref.z(2) + s.lqr.K.dot(req.x - ref.z.head<2>()), u_l, 1e-9);
    // Ipopt's sparse form of the same objective.
    if (trial % 3 != 0) continue;
    const CertifyResult ri = mpc_->SolveWithIpopt(req, ws);
    ASSERT_EQ(ri.status, CertificationStatus::kCertified) << ri.message;
    EXPECT_NEAR(ri.u_safe, u_l, 1e-5);
  }
  EXPECT_GE(unconstrained, 2);  // the unconstrained minimiser itself, at least twice
}

TEST_F(MinInterventionTest, KktOfTheInputBoundCase) {
  // At the reference, the RL action above Ū's bound: ū₀ ≤ ū_max is active (with the first
  // stages' gap rows: accelerating closes the gap) at the weighted QP's optimum. The KKT
  // system of that active set is the reference; the bound's multiplier is positive. The
  // certified step then applies u_L exactly (exact_intervention.h): a plan reaches it
  // through K(x − x̄₀).
  const TubeSets& s = mpc_->sets();
  const MpcConfig& c = mpc_->config();
  const int N = c.horizon;
  const CondensedQp& qp = mpc_->qp(true);
  CertifyRequest req;
  req.x = Eigen::Vector2d(0.0, 0.0);
  req.predicted_ap = Eigen::VectorXd::Zero(N);
  const double u_l = s.Ubar(1) + 0.3 * (s.U(1) - s.Ubar(1));  // reachable only through K(x − x̄₀)
  req.u_rl = u_l;
  QpInstance inst;
  MakeQpInstance(qp, req.x, req.predicted_ap, u_l, kStopRowInactiveSpeed, kSavableRowInactiveBound, &inst);
  DualActiveSetWorkspace das;
  DualActiveSetResult weighted;
  SolveDualActiveSet(qp, inst, {}, DualActiveSetOptions{}, &das, &weighted);
  ASSERT_TRUE(weighted.solved);
  const Eigen::VectorXd& z = weighted.z;
  const std::vector<int> act = ActiveRows(qp, inst.h, z);
  const int bound_row = qp.input_offset;  // ū₀ ≤ ū_max
  const auto it = std::find(act.begin(), act.end(), bound_row);
  ASSERT_NE(it, act.end());
  const KktReference ref = SolveKkt(FiniteDifferenceQuadratic(s, c, req.x, req.predicted_ap, u_l), qp, inst.h, act);
  EXPECT_GT(ref.lambda(it - act.begin()), 1e-6);
  EXPECT_GE(ref.lambda.minCoeff(), -1e-9);
  EXPECT_LE((z - ref.z).cwiseAbs().maxCoeff(), 1e-6 * (1 + ref.z.cwiseAbs().maxCoeff()));
  EXPECT_NEAR(z(2), s.Ubar(1), 1e-8);
  // The tube lets u_s exceed Ū: the weighted filter moves x̄₀ towards the RL action, but
  // stops short of it.
  const double u_weighted = z(2) + s.lqr.K.dot(req.x - z.head<2>());
  EXPECT_GT(u_weighted, s.Ubar(1) + 1e-3);
  EXPECT_LT(u_weighted, u_l - 1e-6);
  TubeMpcState st;
  TubeMpcWorkspace ws;
  const CertifyResult r = mpc_->Certify(req, st, ws);
  ASSERT_EQ(r.status, CertificationStatus::kCertified) << r.message;
  EXPECT_NEAR(r.u_safe, u_l, 1e-9);
  EXPECT_GE((inst.h - qp.G * PlanVector(r)).minCoeff(), 0.0);  // a feasible plan applies it
}

TEST_F(MinInterventionTest, IpoptAndActiveSetSolveTheSameProblem) {
  const int N = mpc_->horizon();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> X1(-1.5, 30.0), X2(-4.0, 4.0), UL(-3, 3), AP(-1, 1);
  TubeMpcWorkspace ws;
  int compared = 0, intervened = 0;
  for (int trial = 0; trial < 24; ++trial) {
    CertifyRequest req;
    req.x = Eigen::Vector2d(X1(rng), X2(rng));
    req.u_rl = UL(rng);
    req.predicted_ap = Eigen::VectorXd::Constant(N, AP(rng));
    TubeMpcState st;
    const CertifyResult r = mpc_->Certify(req, st, ws);
    if (r.status != CertificationStatus::kCertified) continue;
    const CertifyResult ri = mpc_->SolveWithIpopt(req, ws);
    if (ri.status != CertificationStatus::kCertified) continue;
    ++compared;
    // Where the weighted QP alone moves u_s off u_L, both paths take the second solve of
    // exact_intervention.h.
    QpInstance inst;
    MakeQpInstance(mpc_->qp(true), req.x, req.predicted_ap, *req.u_rl, kStopRowInactiveSpeed,
                   kSavableRowInactiveBound, &inst);
    DualActiveSetWorkspace das;
    DualActiveSetResult weighted;
    SolveDualActiveSet(mpc_->qp(true), inst, {}, DualActiveSetOptions{}, &das, &weighted);
    if (weighted.solved &&
        std::abs(weighted.z(2) + mpc_->K().dot(req.x - weighted.z.head<2>()) - *req.u_rl) > 1e-6)
      ++intervened;
    EXPECT_NEAR(ri.u_safe, r.u_safe, 1e-5) << "trial " << trial;
    EXPECT_NEAR(ri.cost, r.cost, 1e-5 * (1 + std::abs(r.cost)));
  }
  EXPECT_GE(compared, 12);
  EXPECT_GE(intervened, 3);  // cases where the constraints moved the weighted QP's u_s
}

TEST_F(MinInterventionTest, InterventionIsSmallerThanThePapersAndPureRmpcIsUnchanged) {
  // The paper's cost pulls only ū₀: its applied input differs from u_L even with nothing
  // active. The pure RMPC (no u_L) is the same QP under either objective.
  const TubeMpc paper(MpcConfig{}, DynamicsConfig{});
  CertifyRequest req;
  req.x = Eigen::Vector2d(1.0, 0.2);
  req.predicted_ap = Eigen::VectorXd::Zero(mpc_->horizon());
  req.u_rl = 0.5;
  TubeMpcState st;
  TubeMpcWorkspace ws;
  const CertifyResult mi = mpc_->Certify(req, st, ws);
  st.Reset();
  const CertifyResult pa = paper.Certify(req, st, ws);
  ASSERT_EQ(mi.status, CertificationStatus::kCertified);
  ASSERT_EQ(pa.status, CertificationStatus::kCertified);
  EXPECT_NEAR(mi.u_safe, 0.5, 1e-9);
  EXPECT_GT(std::abs(pa.u_safe - 0.5), 0.05);
  req.u_rl.reset();
  st.Reset();
  const CertifyResult mp = mpc_->Certify(req, st, ws);
  st.Reset();
  const CertifyResult pp = paper.Certify(req, st, ws);
  EXPECT_EQ(mp.u_safe, pp.u_safe);
  EXPECT_EQ(mpc_->qp(false).H, paper.qp(false).H);
}

TEST(MinInterventionConfig, NeedsAPositiveRegulariser) {
  MpcConfig c = MinInterventionConfig();
  c.intervention_regularizer = 0.0;
  EXPECT_THROW(TubeMpc(c, DynamicsConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace ecodrive
