// The safe formulation of the certification layer (lib/safety/README.md): large gaps and any
// speed difference inside X are certified, the stop row keeps a standing CAV from being told
// to reverse, the preview memory, the brake backup and its labels; the paper's formulation
// stays reproducible beside it.
#include <gtest/gtest.h>

#include <cmath>

#include "lib/safety/brake_backup.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {
namespace {

class SafeFormulationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    safe_ = new TubeMpc(MpcConfig{}, DynamicsConfig{});
    paper_ = new TubeMpc(MpcConfig::PaperFormulation(), DynamicsConfig{});
  }
  static void TearDownTestSuite() {
    delete safe_;
    delete paper_;
  }
  static CertifyResult Once(const TubeMpc& mpc, const CertifyRequest& r) {
    TubeMpcState st;
    TubeMpcWorkspace ws;
    return mpc.Certify(r, st, ws);
  }
  static TubeMpc* safe_;
  static TubeMpc* paper_;
};
TubeMpc* SafeFormulationTest::safe_ = nullptr;
TubeMpc* SafeFormulationTest::paper_ = nullptr;

TEST_F(SafeFormulationTest, RobustTerminalSetIsVerifiedAndUnboundedTowardsLargeGaps) {
  const TubeSets& s = safe_->sets();
  EXPECT_LE(s.xf_invariance_violation, 1e-9);
  EXPECT_LE(s.xf_constraint_violation, 1e-9);
  EXPECT_FALSE(s.Xf.IsBounded());
  EXPECT_TRUE(std::isinf(s.Xf.Support({1, 0})));
  EXPECT_TRUE(s.Xf.Contains(Eigen::Vector2d::Zero()));
  // The paper's X_f bounds x1 (SPEC §11: 7.47 m).
  EXPECT_NEAR(paper_->sets().Xf.Support({1, 0}), 7.47, 0.01);
}

TEST_F(SafeFormulationTest, LargeGapsAndEverySpeedDifferenceInXAreCertified) {
  // From x1 = 0 the CAV cannot shed a 4.9 m/s closing speed with Ū inside x1 ≥ −2, so the
  // closing rows start at 102 m (where the paper's X_f made every state infeasible). The
  // terminal set's statement: without the brake-savable row (at 13 m and 20 m/s the state is
  // not savable, and the invariant brakes instead of solving).
  MpcConfig tube_only;
  tube_only.brake_savable = false;
  const TubeMpc tube(tube_only, DynamicsConfig{});
  for (const double x1 : {0.0, 102.0, 500.0}) {
    for (const double x2 : {-4.9, 0.0, 4.9, 12.0}) {
      if (x1 == 0.0 && x2 < 0.0) continue;
      CertifyRequest r;
      r.x = {x1, x2};
      r.v_c = 20.0;
      const CertifyResult res = Once(tube, r);
      EXPECT_EQ(res.status, CertificationStatus::kCertified) << x1 << " " << x2 << " " << res.message;
      const CertifyResult with_row = Once(*safe_, r);
      EXPECT_EQ(with_row.status, with_row.savable ? CertificationStatus::kCertified : CertificationStatus::kBackupBrake)
          << x1 << " " << x2 << " " << with_row.message;
      EXPECT_GE(res.u_safe, -3.0);
      EXPECT_LE(res.u_safe, 3.0);
    }
  }
  CertifyRequest far;
  far.x = {500.0, 0.0};
  EXPECT_NE(Once(*paper_, far).status, CertificationStatus::kCertified);  // the hole this closes
}

TEST_F(SafeFormulationTest, StopRowKeepsAStandingCavFromReversing) {
  // Standing behind a standing leader, 0.5 m closer than the spacing policy wants: the
  // linear model's optimum reverses; the stop row forbids it.
  CertifyRequest r;
  r.x = {-0.5, 0.0};
  r.u_rl = -3.0;
  r.v_c = 0.0;
  const CertifyResult paper = Once(*paper_, r);
  ASSERT_EQ(paper.status, CertificationStatus::kCertified);
  EXPECT_LT(paper.u_safe, -0.1);
  const CertifyResult safe = Once(*safe_, r);
  ASSERT_EQ(safe.status, CertificationStatus::kCertified) << safe.message;
  EXPECT_GE(safe.u_safe, -1e-9);
  // Slowly rolling: u_s ≥ −v_c/τ exactly as the row says.
  r.v_c = 0.2;
  const CertifyResult rolling = Once(*safe_, r);
  ASSERT_EQ(rolling.status, CertificationStatus::kCertified);
  EXPECT_GE(rolling.u_safe, -0.2 / 0.5 - 1e-9);
}

TEST_F(SafeFormulationTest, StoppedLeaderIsNeverPredictedToReverse) {
  CertifyRequest r;
  r.x = {0.0, 0.0};
  r.v_c = 0.0;  // leader speed v_c + x2 = 0
  r.predicted_ap = Eigen::VectorXd::Constant(safe_->horizon(), -2.0);
  const CertifyResult res = Once(*safe_, r);
  EXPECT_EQ(res.ap0, 0.0);
  // Rolling at 1 m/s: ā_p(0) = max(−2, −1/τ) = −2, then the leader stands: ā_p(1) ≥ 0.
  r.x = {0.0, 1.0};
  TubeMpcState st;
  TubeMpcWorkspace ws;
  EXPECT_EQ(safe_->Certify(r, st, ws).ap0, -2.0);
}

TEST_F(SafeFormulationTest, PreviewMemoryKeepsTheFirstValueOfEachFutureTime) {
  const int N = safe_->horizon();
  TubeMpcState st;
  TubeMpcWorkspace ws;
  CertifyRequest r;
  r.x = {1.0, 0.5};
  r.v_c = 15.0;
  r.predicted_ap = Eigen::VectorXd::LinSpaced(N, 0.0, 0.49);  // value of time k+i: 0.01 i
  safe_->Certify(r, st, ws);
  r.predicted_ap = Eigen::VectorXd::Constant(N, 0.9);  // a changed preview one step later
  const CertifyResult second = safe_->Certify(r, st, ws);
  EXPECT_DOUBLE_EQ(second.ap0, 0.01);                 // time k+1 as first received
  EXPECT_DOUBLE_EQ(st.preview()(N - 2), 0.49);
  EXPECT_DOUBLE_EQ(st.preview()(N - 1), 0.9);         // the one new time
  st.Reset();
  EXPECT_DOUBLE_EQ(safe_->Certify(r, st, ws).ap0, 0.9);
}

TEST_F(SafeFormulationTest, LeaderBeyondTheStatedDecelerationGetsTheBrakeBackup) {
  CertifyRequest r;
  r.x = {0.0, 0.0};
  r.v_c = 20.0;
  r.u_rl = 1.0;
  r.predicted_ap = Eigen::VectorXd::Zero(safe_->horizon());
  r.predicted_ap(0) = -9.6;
  const CertifyResult res = Once(*safe_, r);
  EXPECT_EQ(res.status, CertificationStatus::kBackupBrake);
  EXPECT_TRUE(res.leader_outside_bounds);
  EXPECT_DOUBLE_EQ(res.u_safe, -3.0);
  // gap = x1 + h v_c + d0 = 13 m at equal speeds; the condition is the worst case's gap.
  const double b_L = safe_->config().leader_decel_max;
  EXPECT_EQ(res.backup_guaranteed, BrakeBackupMinGap(13.0 - 0.3, 20.0, 20.0 - 0.3, -3.0, b_L, 0.5) > 0.0);
  r.x = {60.0, 0.0};  // 73 m: enough even against a leader braking at b_L
  EXPECT_TRUE(Once(*safe_, r).backup_guaranteed);
  r.v_c = 1.0;
  EXPECT_DOUBLE_EQ(Once(*safe_, r).u_safe, -2.0);  // brakes to a stop, never reverses
}

TEST_F(SafeFormulationTest, StateOutsideThePlansTubeGetsTheBrakeBackupNotTheShiftedPlan) {
  TubeMpcState st;
  TubeMpcWorkspace ws;
  CertifyRequest ok;
  ok.x = {40.0, 1.0};
  ok.v_c = 2.0;  // slow, so that the state outside X below is still brake-savable
  ASSERT_EQ(safe_->Certify(ok, st, ws).status, CertificationStatus::kCertified);
  CertifyRequest bad = ok;
  bad.x = {-2.5, 0.5};  // outside X: infeasible, and far outside the last plan's tube x̄_1 ⊕ Z
  const CertifyResult last = safe_->Certify(bad, st, ws);
  ASSERT_TRUE(last.savable);
  EXPECT_EQ(last.status, CertificationStatus::kBackupBrake);
  EXPECT_DOUBLE_EQ(last.u_safe, -3.0);
  EXPECT_EQ(last.message, "shifted plan: x - xbar_j outside Z");
  // gap = −2.5 + 0.5·2 + 3 = 1.5 m, leader 0.5 m/s faster.
  const double gap = -2.5 + 0.5 * 2.0 + 3.0;
  EXPECT_EQ(last.backup_guaranteed, BrakeBackupMinGap(gap - 0.3, 2.0, 2.5 - 0.3, -3.0,
                                                      safe_->config().leader_decel_max, 0.5) > 0.0);
  // The paper's formulation still applies the shifted plan there (its fallback has no guarantee).
  TubeMpcState pst;
  CertifyRequest near = ok;
  near.x = {1.0, 0.5};  // inside the paper's bounded terminal set
  ASSERT_EQ(paper_->Certify(near, pst, ws).status, CertificationStatus::kCertified);
  EXPECT_EQ(paper_->Certify(bad, pst, ws).status, CertificationStatus::kFallbackShiftedPlan);
}

}  // namespace
}  // namespace ecodrive
