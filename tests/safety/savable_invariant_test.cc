// The safety invariant of the default formulation (lib/safety/README.md "What is
// guaranteed", part 1): every mode of the certifier (certified, shifted plan, brake backup,
// leader beyond its bound, invalid input) applies at most the upper row's bound or the brake
// input, so a brake-savable true state stays brake-savable whatever the prediction says.
// Also the pieces the proofs use: the shifted plan only inside its tube, the speed-limit row,
// and the flag of a newly previewed stage beyond the terminal set's bound (A3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "lib/safety/brake_backup.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const DynamicsConfig& Dyn() {
  static const DynamicsConfig d;
  return d;
}

// A request for a CAV at v_c with the given gap and leader speed (measured), no preview.
CertifyRequest Request(const TubeMpc& mpc, double gap, double v_c, double v_p) {
  CertifyRequest r;
  r.x = {gap - Dyn().headway * v_c - Dyn().standstill_distance, v_p - v_c};
  r.v_c = v_c;
  r.predicted_ap = Eigen::VectorXd::Zero(mpc.horizon());
  return r;
}

// Whether braking from the next step saves the TRUE state after u (stop-clamped) against
// every leader braking at most leader_decel_max: what "brake-savable" means.
bool SavesAfter(const TubeMpc& mpc, double u, double gap, double v_c, double v_p) {
  const MpcConfig& c = mpc.config();
  return BrakeBackupMinGapAfter(u, gap, v_c, v_p, c.u_min, c.leader_decel_max, Dyn().tau) >
         Dyn().collision_gap + c.brake_savable_margin;
}

TEST(SavableInvariant, InvalidInputObeysTheUpperBound) {
  const TubeMpc mpc(MpcConfig{}, Dyn());
  TubeMpcWorkspace ws;
  // 50 m behind an equally fast leader at 25 m/s: savable (from ≈ 38 m), but not at u_max
  // (up to ≈ 63 m).
  CertifyRequest r = Request(mpc, 50.0, 25.0, 25.0);
  r.u_rl = 3.0;
  TubeMpcState st;
  const CertifyResult ok = mpc.Certify(r, st, ws);
  ASSERT_TRUE(ok.savable);
  ASSERT_LT(ok.u_upper, 3.0);
  // A NaN preview: K x is far above the bound here (x1 ≫ 0); the invalid path caps it.
  CertifyRequest bad = r;
  bad.predicted_ap(7) = kNaN;
  st.Reset();
  const CertifyResult inv = mpc.Certify(bad, st, ws);
  EXPECT_EQ(inv.status, CertificationStatus::kInvalidInput);
  EXPECT_LE(inv.u_safe, ok.u_upper);
  EXPECT_GE(inv.u_safe, BrakeBackupInput(25.0, -3.0, Dyn().tau));
  EXPECT_DOUBLE_EQ(inv.u_upper, ok.u_upper);  // the bound needs no prediction
  // A NaN state: the bound cannot be evaluated, the CAV brakes with the backup input.
  bad = r;
  bad.x(1) = kNaN;
  EXPECT_DOUBLE_EQ(mpc.Certify(bad, st, ws).u_safe, BrakeBackupInput(25.0, -3.0, Dyn().tau));
  // No speed: nothing to evaluate; u_min (the world's stop clamp ends it at standstill).
  bad.x = r.x;
  bad.v_c = kNaN;
  EXPECT_DOUBLE_EQ(mpc.Certify(bad, st, ws).u_safe, -3.0);
  // The paper's formulation keeps its K x clipped to U.
  const TubeMpc paper(MpcConfig::PaperFormulation(), Dyn());
  bad = r;
  bad.predicted_ap(7) = kNaN;
  TubeMpcState pst;
  const CertifyResult pinv = paper.Certify(bad, pst, ws);
  EXPECT_DOUBLE_EQ(pinv.u_safe, std::clamp(static_cast<double>(paper.K() * bad.x), -3.0, 3.0));
}

TEST(SavableInvariant, ShiftedPlanIsOnlyUsedInsideItsTube) {
  MpcConfig failing = MpcConfig{};
  failing.solver = MpcSolver::kIpopt;
  failing.ipopt.max_cpu_time = 1e-12;  // every QP times out: the fallbacks decide
  const TubeMpc mpc(MpcConfig{}, Dyn());
  const TubeMpc no_qp(failing, Dyn());
  TubeMpcWorkspace ws;
  TubeMpcState st;
  const CertifyRequest first = Request(mpc, 150.0, 20.0, 21.0);  // savable at u_max all along
  const CertifyResult c = mpc.Certify(first, st, ws);
  ASSERT_EQ(c.status, CertificationStatus::kCertified);
  const NominalPlan plan = c.plan;
  // On the plan's nominal states x − x̄_j = 0 ∈ Z: the shifted plan, for N − 1 steps.
  for (int j = 1; j < mpc.horizon(); ++j) {
    CertifyRequest r = first;
    r.x = plan.xbar.row(j).transpose();
    const CertifyResult s = no_qp.Certify(r, st, ws);
    ASSERT_EQ(s.status, CertificationStatus::kFallbackShiftedPlan) << j;
    EXPECT_EQ(s.plan_age, j);
    EXPECT_NEAR(s.u_safe, std::clamp(plan.ubar(j), -3.0, 3.0), 1e-12);
    EXPECT_LE(s.u_safe, s.u_upper);
  }
  CertifyRequest r = first;
  r.x = plan.xbar.row(mpc.horizon()).transpose();
  EXPECT_EQ(no_qp.Certify(r, st, ws).status, CertificationStatus::kBackupBrake);  // exhausted
  // A fresh plan, then a state 2 m off its tube (Z is much smaller): the brake backup.
  st.Reset();
  ASSERT_EQ(mpc.Certify(first, st, ws).status, CertificationStatus::kCertified);
  r.x = st.plan().xbar.row(1).transpose() + Eigen::Vector2d(2.0, 0.0);
  ASSERT_FALSE(mpc.sets().Z.Contains(r.x - st.plan().xbar.row(1).transpose(), 1e-9));
  const CertifyResult off = no_qp.Certify(r, st, ws);
  EXPECT_EQ(off.status, CertificationStatus::kBackupBrake);
  EXPECT_DOUBLE_EQ(off.u_safe, -3.0);
}

TEST(SavableInvariant, SpeedLimitRowIsTheHandCalculation) {
  const TubeMpc mpc(MpcConfig{}, Dyn());
  TubeMpcWorkspace ws;
  // Free road far behind a faster leader, asking for u_max 0.1 m/s below a 30 m/s limit:
  // at most (30 − 29.9)/τ = 0.2 m/s².
  CertifyRequest r = Request(mpc, 200.0, 29.9, 35.0);
  r.u_rl = 3.0;
  r.v_limit = 30.0;
  TubeMpcState st;
  const CertifyResult below = mpc.Certify(r, st, ws);
  ASSERT_EQ(below.status, CertificationStatus::kCertified);
  EXPECT_NEAR(below.u_upper, 0.2, 1e-12);
  EXPECT_LE(below.u_safe, 0.2);
  EXPECT_GT(below.u_safe, 0.2 - 1e-6);  // the row binds (the pull is towards u_max)
  // 5 m/s above the limit: (30 − 35)/τ = −10 is below u_min; the bound is the brake input.
  r = Request(mpc, 200.0, 35.0, 35.0);
  r.u_rl = 3.0;
  r.v_limit = 30.0;
  st.Reset();
  const CertifyResult above = mpc.Certify(r, st, ws);
  EXPECT_DOUBLE_EQ(above.u_upper, -3.0);
  EXPECT_DOUBLE_EQ(above.u_safe, -3.0);
  // mpc.speed_limit is used when the request gives none; the paper's formulation has no row.
  MpcConfig limited;
  limited.speed_limit = 30.0;
  const TubeMpc configured(limited, Dyn());
  r = Request(configured, 200.0, 29.9, 35.0);
  r.u_rl = 3.0;
  st.Reset();
  EXPECT_NEAR(configured.Certify(r, st, ws).u_upper, 0.2, 1e-12);
  const TubeMpc paper(MpcConfig::PaperFormulation(), Dyn());
  r.v_limit = 30.0;
  st.Reset();
  EXPECT_TRUE(std::isnan(paper.Certify(r, st, ws).u_upper));
}

TEST(SavableInvariant, NewPreviewBeyondTheTerminalBoundIsFlagged) {
  const TubeMpc mpc(MpcConfig{}, Dyn());
  TubeMpcWorkspace ws;
  TubeMpcState st;
  CertifyRequest r = Request(mpc, 60.0, 20.0, 20.0);
  const double bound = mpc.config().terminal_leader_decel;
  r.predicted_ap(mpc.horizon() - 1) = -bound + 0.01;
  EXPECT_FALSE(mpc.Certify(r, st, ws).preview_beyond_bound);
  r.predicted_ap(mpc.horizon() - 1) = -bound - 0.01;  // the one stage the memory takes anew
  EXPECT_TRUE(mpc.Certify(r, st, ws).preview_beyond_bound);
}

// Every mode, from random brake-savable TRUE states with the measurement error inside the
// box the bound assumes (gap and leader speed each up to c_w too high: the CAV sees more
// than there is) and random requests of every kind: the applied input leaves a true state
// from which braking still saves, with the full margin (the certifier lowers the measured
// values by c_w, and the bound is monotone in both).
TEST(SavableInvariant, EveryModeKeepsASavableTrueStateSavable) {
  MpcConfig failing = MpcConfig{};
  failing.solver = MpcSolver::kIpopt;
  failing.ipopt.max_cpu_time = 1e-12;
  const TubeMpc mpc(MpcConfig{}, Dyn());
  const TubeMpc no_qp(failing, Dyn());
  const double c_w = mpc.config().disturbance_bound;
  TubeMpcWorkspace ws;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> speed(0.0, 35.0), gap_d(0.5, 120.0), unit(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 5);
  int tried = 0, by_status[6] = {0, 0, 0, 0, 0, 0};
  for (int trial = 0; trial < 3000; ++trial) {
    const double v_c = speed(rng), v_p = speed(rng), gap = gap_d(rng);
    // The true state must be savable (otherwise nothing is claimed).
    if (!SavesAfter(mpc, BrakeBackupInput(v_c, -3.0, Dyn().tau), gap, v_c, v_p)) continue;
    ++tried;
    // The CAV measures up to c_w more gap and leader speed than there is.
    const double gap_m = gap + c_w * unit(rng), v_p_m = v_p + c_w * unit(rng);
    CertifyRequest r = Request(mpc, gap_m, v_c, v_p_m);
    r.u_rl = -3.0 + 6.0 * unit(rng);
    for (int i = 0; i < mpc.horizon(); ++i) r.predicted_ap(i) = -1.4 + 4.0 * unit(rng);  // any nominal
    const TubeMpc* model = &mpc;
    switch (kind(rng)) {
      case 0: break;                                      // a certified step (if feasible)
      case 1: r.predicted_ap(3) = kNaN; break;            // invalid prediction
      case 2: r.u_rl = kNaN; break;                       // invalid RL action: pure RMPC
      case 3: r.predicted_ap(0) = -6.0; break;            // leader beyond its bound: backup
      case 4: model = &no_qp; break;                      // no QP: shifted plan or backup
      default: r.u_rl.reset(); break;                     // pure RMPC
    }
    TubeMpcState st;
    if (model == &no_qp) mpc.Certify(Request(mpc, gap_m, v_c, v_p_m), st, ws);  // a plan to shift
    const CertifyResult res = model->Certify(r, st, ws);
    by_status[static_cast<int>(res.status)]++;
    ASSERT_TRUE(SavesAfter(mpc, res.u_safe, gap, v_c, v_p))
        << "status " << ToString(res.status) << " gap " << gap << " v_c " << v_c << " v_p " << v_p << " u "
        << res.u_safe << " u_upper " << res.u_upper;
  }
  EXPECT_GT(tried, 1000);
  EXPECT_GT(by_status[static_cast<int>(CertificationStatus::kCertified)], 100);
  EXPECT_GT(by_status[static_cast<int>(CertificationStatus::kBackupBrake)], 100);
  EXPECT_GT(by_status[static_cast<int>(CertificationStatus::kInvalidInput)], 100);
}

}  // namespace
}  // namespace ecodrive
