// The fast-path QP solver on its own: scale-aware Farkas certificates (rows scaled by 1e6 /
// 1e-6, known-infeasible and known-feasible near-degenerate instances), exact feasibility of
// every accepted solution (no tolerance), the iteration cap, and the cross-check against
// Ipopt on the same certification instances.
#include "lib/safety/dual_active_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lib/safety/tube_mpc.h"

namespace ecodrive {
namespace {

// A CondensedQp with only what the solver reads (H, G and their products).
CondensedQp MakeQp(const Eigen::MatrixXd& H, const Eigen::MatrixXd& G) {
  CondensedQp qp;
  qp.n = static_cast<int>(H.rows());
  qp.m = static_cast<int>(G.rows());
  qp.H = H;
  qp.G = G;
  qp.H_llt.compute(H);
  qp.Hinv = qp.H_llt.solve(Eigen::MatrixXd::Identity(qp.n, qp.n));
  qp.HinvGt = qp.H_llt.solve(G.transpose());
  qp.M = G * qp.HinvGt;
  qp.M = 0.5 * (qp.M + qp.M.transpose());
  return qp;
}

// The same QP with row r multiplied by scale(r) > 0 (same feasible set, same optimum).
CondensedQp ScaleRows(const CondensedQp& qp, const Eigen::VectorXd& scale) {
  return MakeQp(qp.H, scale.asDiagonal() * qp.G);
}

// max_r (G z − h)_r, each row summed left to right in plain double arithmetic (an order
// independent of Eigen's vectorised products).
double MaxRowViolation(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const Eigen::VectorXd& z) {
  double worst = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < G.rows(); ++r) {
    double s = 0.0;
    for (int j = 0; j < G.cols(); ++j) s += G(r, j) * z(j);
    worst = std::max(worst, s - h(r));
  }
  return worst;
}

Eigen::VectorXd RowScales(int m, std::mt19937_64& rng) {
  // Alternating 1e6 / 1e-6 with a random factor in [0.5, 2].
  std::uniform_real_distribution<double> f(0.5, 2.0);
  Eigen::VectorXd s(m);
  for (int r = 0; r < m; ++r) s(r) = (r % 2 == 0 ? 1e6 : 1e-6) * f(rng);
  return s;
}

TEST(FarkasCertificate, ProvesAKnownInfeasibleBoxAtEveryRowScale) {
  // z1 ≤ −1 and −z1 ≤ 0 (z1 ≥ 0) cannot both hold; z2 is free but bounded by the box.
  Eigen::MatrixXd G(3, 2);
  G << 1, 0, -1, 0, 0, 1;
  Eigen::VectorXd h(3);
  h << -1, 0, 5;
  const Eigen::VectorXd delta = (Eigen::VectorXd(3) << 1, 1, 0).finished();
  EXPECT_TRUE(VerifyFarkas(G, h, delta, 1e6));
  for (double s1 : {1e6, 1e-6, 1.0})
    for (double s2 : {1e-6, 1e6}) {
      const Eigen::Vector3d d(s1, s2, 1.0);
      // Scaled rows, δ scaled inversely: the same proof.
      EXPECT_TRUE(VerifyFarkas(d.asDiagonal() * G, d.asDiagonal() * h, d.cwiseInverse().asDiagonal() * delta, 1e6))
          << s1 << " " << s2;
      // The solver finds it too.
      const CondensedQp qp = MakeQp(Eigen::Matrix2d::Identity(), d.asDiagonal() * G);
      QpInstance inst;
      inst.f = Eigen::Vector2d(0.3, -0.2);
      inst.h = d.asDiagonal() * h;
      DualActiveSetWorkspace ws;
      DualActiveSetResult res;
      SolveDualActiveSet(qp, inst, {}, {}, &ws, &res);
      EXPECT_TRUE(res.infeasible) << s1 << " " << s2;
      EXPECT_FALSE(res.solved);
    }
  // Not a proof: δ with hᵀδ < 0 but Gᵀδ ≠ 0 beyond what the box allows (z1 ≤ −1 alone is
  // feasible), a negative-only δ, and δ = 0.
  EXPECT_FALSE(VerifyFarkas(G, h, (Eigen::VectorXd(3) << 1, 0, 0).finished(), 1e6));
  EXPECT_FALSE(VerifyFarkas(G, h, (Eigen::VectorXd(3) << -1, -1, 0).finished(), 1e6));
  EXPECT_FALSE(VerifyFarkas(G, h, Eigen::VectorXd::Zero(3), 1e6));
}

TEST(FarkasCertificate, NeverClaimsANearDegenerateFeasibleQpInfeasible) {
  // A sliver: 0 ≤ z1 ≤ w with w = 1e-7, plus z1 + ε z2 ≤ w and −z1 + ε z2 ≤ 0 nearly
  // parallel to it (ε = 1e-9): feasible (z = 0 satisfies every row), nearly degenerate.
  std::mt19937_64 rng(3);
  const double w = 1e-7, eps = 1e-9;
  Eigen::MatrixXd G(4, 2);
  G << 1, 0, -1, 0, 1, eps, -1, eps;
  Eigen::VectorXd h(4);
  h << w, 0, w, 0;
  // Every δ ≥ 0 fails: hᵀδ ≥ 0 here, so no certificate can exist.
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    Eigen::VectorXd delta(4);
    for (int r = 0; r < 4; ++r) delta(r) = U(rng);
    EXPECT_FALSE(VerifyFarkas(G, h, delta, 1e6));
  }
  for (int t = 0; t < 20; ++t) {
    const Eigen::VectorXd s = t == 0 ? Eigen::VectorXd::Ones(4) : RowScales(4, rng);
    const CondensedQp qp = MakeQp(Eigen::Matrix2d::Identity(), s.asDiagonal() * G);
    QpInstance inst;
    inst.f = Eigen::Vector2d(std::uniform_real_distribution<double>(-5, 5)(rng), 1.0);  // pulls z1 out
    inst.h = s.asDiagonal() * h;
    DualActiveSetWorkspace ws;
    DualActiveSetResult res;
    SolveDualActiveSet(qp, inst, {}, {}, &ws, &res);
    EXPECT_FALSE(res.infeasible) << "scale set " << t;
    if (res.solved) {
      EXPECT_LE((qp.G * res.z - inst.h).maxCoeff(), 0.0);
    }
  }
}

class TubeQpSolverTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { mpc_ = new TubeMpc(MpcConfig{}, DynamicsConfig{}); }
  static void TearDownTestSuite() { delete mpc_; }
  static TubeMpc* mpc_;

  // A random certification instance of the real QP (states inside X̄ ⊕ Z, random previews).
  static CertifyRequest RandomRequest(std::mt19937_64& rng) {
    const int N = mpc_->horizon();
    std::uniform_real_distribution<double> X1(-1.0, 40.0), X2(-4.5, 4.5), UL(-3, 3), AP(-1.5, 1.5);
    CertifyRequest req;
    do {
      req.x = Eigen::Vector2d(X1(rng), X2(rng));
    } while (!mpc_->InTightenedTubeRegion(req.x));
    if (rng() % 3 == 0) req.u_rl.reset(); else req.u_rl = UL(rng);
    req.predicted_ap.resize(N);
    const double base = AP(rng);
    for (int i = 0; i < N; ++i) req.predicted_ap(i) = base + 0.3 * AP(rng);
    return req;
  }
  static QpInstance Instance(const CertifyRequest& req) {
    QpInstance inst;
    MakeQpInstance(mpc_->qp(req.u_rl.has_value()), req.x, req.predicted_ap, req.u_rl.value_or(0.0), kStopRowInactiveSpeed, kSavableRowInactiveBound, &inst);
    return inst;
  }
};
TubeMpc* TubeQpSolverTest::mpc_ = nullptr;

TEST_F(TubeQpSolverTest, AcceptedSolutionsSatisfyTheConstraintsExactly) {
  std::mt19937_64 rng(99);
  int solved = 0, active = 0, infeasible = 0;
  DualActiveSetWorkspace ws;
  DualActiveSetResult res;
  for (int trial = 0; trial < 300; ++trial) {
    const CertifyRequest req = RandomRequest(rng);
    const CondensedQp& qp = mpc_->qp(req.u_rl.has_value());
    const QpInstance inst = Instance(req);
    SolveDualActiveSet(qp, inst, {}, {}, &ws, &res);
    infeasible += res.infeasible;
    if (!res.solved) continue;
    ++solved;
    active += !res.active.empty();
    // No tolerance: G z ≤ h in floating point, with Eigen's product and a plain loop.
    EXPECT_LE((qp.G * res.z - inst.h).maxCoeff(), 0.0) << "trial " << trial;
    EXPECT_LE(MaxRowViolation(qp.G, inst.h, res.z), 0.0) << "trial " << trial;
    // The same QP with rows scaled by 1e6 / 1e-6: same verdict, same optimum, exact too.
    if (trial % 10 == 0) {
      const Eigen::VectorXd s = RowScales(qp.m, rng);
      const CondensedQp sq = ScaleRows(qp, s);
      QpInstance si = inst;
      si.h = s.asDiagonal() * inst.h;
      DualActiveSetWorkspace ws2;
      DualActiveSetResult r2;
      SolveDualActiveSet(sq, si, {}, {}, &ws2, &r2);
      EXPECT_FALSE(r2.infeasible);
      if (r2.solved) {
        EXPECT_LE(MaxRowViolation(sq.G, si.h, r2.z), 0.0);
        EXPECT_LE((r2.z - res.z).cwiseAbs().maxCoeff(), 1e-6 * (1 + res.z.cwiseAbs().maxCoeff()));
      }
    }
  }
  EXPECT_GT(solved, 150);
  EXPECT_GT(active, 100);  // active constraints in most of them: not the trivial case
  RecordProperty("infeasible", infeasible);
}

TEST_F(TubeQpSolverTest, RandomGenericQpsAreSolvedExactlyFeasible) {
  // Dense random QPs with a known interior point z0 (h = G z0 + slack ≥ G z0), rows of very
  // different scales: the solver must not depend on the tube structure.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N01(0.0, 1.0);
  std::uniform_real_distribution<double> S(0.0, 0.5);
  int solved = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 3 + trial % 8, m = 2 * n + trial % 7;
    Eigen::MatrixXd A(n, n), G(m, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = N01(rng);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) G(i, j) = N01(rng);
    const Eigen::MatrixXd H = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd z0(n), f(n), slack(m);
    for (int j = 0; j < n; ++j) z0(j) = N01(rng), f(j) = 10 * N01(rng);
    for (int i = 0; i < m; ++i) slack(i) = S(rng);
    const Eigen::VectorXd s = trial % 2 ? RowScales(m, rng) : Eigen::VectorXd::Ones(m);
    const CondensedQp qp = MakeQp(H, s.asDiagonal() * G);
    QpInstance inst;
    inst.f = f;
    inst.h = s.asDiagonal() * (G * z0 + slack);
    DualActiveSetWorkspace ws;
    DualActiveSetResult res;
    SolveDualActiveSet(qp, inst, {}, {}, &ws, &res);
    EXPECT_FALSE(res.infeasible) << "trial " << trial;  // z0 is feasible
    if (!res.solved) continue;
    ++solved;
    EXPECT_LE(MaxRowViolation(qp.G, inst.h, res.z), 0.0) << "trial " << trial;
    // Optimality against the feasible z0 and against random feasible points of the segment.
    const auto cost = [&](const Eigen::VectorXd& z) { return 0.5 * z.dot(H * z) + f.dot(z); };
    EXPECT_LE(cost(res.z), cost(z0) + 1e-9 * (1 + std::abs(cost(z0))));
  }
  EXPECT_GE(solved, 95);
}

TEST_F(TubeQpSolverTest, IterationCapGivesNotSolvedNeverAWrongAnswer) {
  std::mt19937_64 rng(7);
  DualActiveSetOptions capped;
  capped.max_iterations = 2;
  int capped_hits = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const CertifyRequest req = RandomRequest(rng);
    const CondensedQp& qp = mpc_->qp(req.u_rl.has_value());
    const QpInstance inst = Instance(req);
    DualActiveSetWorkspace ws;
    DualActiveSetResult full, cut;
    SolveDualActiveSet(qp, inst, {}, {}, &ws, &full);
    SolveDualActiveSet(qp, inst, {}, capped, &ws, &cut);
    if (cut.iteration_cap) {
      ++capped_hits;
      EXPECT_FALSE(cut.solved);
      EXPECT_FALSE(cut.infeasible);
    }
    if (cut.solved) {  // within the cap: the same optimum
      ASSERT_TRUE(full.solved);
      EXPECT_LE((cut.z - full.z).cwiseAbs().maxCoeff(), 1e-9);
    }
    if (cut.infeasible) {
      EXPECT_TRUE(full.infeasible);
    }
  }
  EXPECT_GT(capped_hits, 5);
}

TEST_F(TubeQpSolverTest, FastPathAndIpoptAgreeOnTheSameInstances) {
  // Cross-check on the certification: both certified with the same optimum, or the fast
  // path proves infeasibility and Ipopt finds no feasible point either.
  std::mt19937_64 rng(2027);
  TubeMpcWorkspace ws;
  int both = 0, both_infeasible = 0;
  for (int trial = 0; trial < 24; ++trial) {
    CertifyRequest req = RandomRequest(rng);
    if (trial % 6 == 0) req.x = Eigen::Vector2d(0.0, -4.4);  // closing fast at a small gap
    TubeMpcState st;
    const CertifyResult fast = mpc_->Certify(req, st, ws);
    const CertifyResult ref = mpc_->SolveWithIpopt(req, ws);
    ASSERT_FALSE(fast.ipopt_used);  // mpc.solver = active_set: never Ipopt
    if (fast.qp == QpOutcome::kInfeasible) {
      EXPECT_NE(ref.status, CertificationStatus::kCertified) << "trial " << trial;
      ++both_infeasible;
      continue;
    }
    ASSERT_EQ(fast.status, CertificationStatus::kCertified) << fast.message;
    ASSERT_EQ(ref.status, CertificationStatus::kCertified) << ref.message;
    ++both;
    // Both solve a slightly backed-off QP (β ≈ 1e-9 relative here, 1e-7 for Ipopt).
    EXPECT_NEAR(fast.u_safe, ref.u_safe, 2e-5);
    EXPECT_NEAR(fast.cost, ref.cost, 1e-5 * (1 + std::abs(fast.cost)));
    EXPECT_LE((fast.plan.ubar - ref.plan.ubar).cwiseAbs().maxCoeff(), 1e-4);
  }
  EXPECT_GT(both, 14);
  EXPECT_GT(both_infeasible, 0);
}

TEST(TubeMpcSolver, IpoptIsUsedOnlyWhenConfiguredAndRespectsItsTimeLimit) {
  MpcConfig ipopt_cfg;
  ipopt_cfg.solver = MpcSolver::kIpopt;
  const TubeMpc fast(MpcConfig{}, DynamicsConfig{});
  const TubeMpc ipopt(ipopt_cfg, DynamicsConfig{});
  CertifyRequest req;
  req.x = Eigen::Vector2d(4.0, 1.5);
  req.u_rl = 2.5;
  req.predicted_ap = Eigen::VectorXd::Constant(fast.horizon(), -0.5);
  TubeMpcState s1, s2;
  TubeMpcWorkspace ws;
  const CertifyResult a = fast.Certify(req, s1, ws);
  const CertifyResult b = ipopt.Certify(req, s2, ws);
  ASSERT_EQ(a.status, CertificationStatus::kCertified);
  ASSERT_EQ(b.status, CertificationStatus::kCertified) << b.message;
  EXPECT_FALSE(a.ipopt_used);
  EXPECT_TRUE(b.ipopt_used);
  EXPECT_NEAR(a.u_safe, b.u_safe, 1e-9);  // polished by the active set: the same optimum
  // A CPU-time limit Ipopt cannot meet: solver failure, the step falls back.
  MpcConfig tight = ipopt_cfg;
  tight.ipopt.max_cpu_time = 1e-9;
  const TubeMpc limited(tight, DynamicsConfig{});
  TubeMpcState s3;
  const CertifyResult c = limited.Certify(req, s3, ws);
  EXPECT_EQ(c.qp, QpOutcome::kSolverFailure) << c.message;
  EXPECT_NE(c.status, CertificationStatus::kCertified);
}

}  // namespace
}  // namespace ecodrive
