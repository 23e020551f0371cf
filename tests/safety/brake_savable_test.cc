// The brake-savability bound (mpc.brake_savable) against a hand calculation and a grid
// search, and its invariant in closed loop: a CAV whose certified inputs respect it stays
// brake-savable, and never collides, behind leaders braking at up to leader_decel_max with
// no preview, where the same certifier without the row collides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lib/safety/brake_backup.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {
namespace {

constexpr double kTau = 0.5, kUmin = -3.0, kUmax = 3.0, kLeaderDecel = 4.5;

TEST(BrakeSavableBound, FromStandstillBehindAStoppedLeaderIsTheHandCalculation) {
  // v_c = v_p = 0: u ∈ [0, 3] gives v_c = τu after one step, then braking at −v/τ stops the
  // CAV in one more step; each step covers τ²u/2, so the smallest gap is gap − τ²u and
  // gap − τ²u > m holds for u < (gap − m)/τ² = (1 − 0.5)/0.25 = 2.
  const SavableInputBound b = BrakeSavableInputBound(1.0, 0.0, 0.0, kUmin, kUmax, kLeaderDecel, kTau, 0.5);
  EXPECT_TRUE(b.savable);
  EXPECT_NEAR(b.u_bound, 2.0, 1e-11);
  EXPECT_LE(b.u_bound, 2.0);
  // Closer than the margin: nothing saves it; the bound is the backup input (0 at standstill).
  const SavableInputBound none = BrakeSavableInputBound(0.4, 0.0, 0.0, kUmin, kUmax, kLeaderDecel, kTau, 0.5);
  EXPECT_FALSE(none.savable);
  EXPECT_EQ(none.u_bound, 0.0);
}

TEST(BrakeSavableBound, IsTheLargestSavingInputOfAGridSearch) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> gap_d(0.0, 90.0), speed_d(0.0, 35.0);
  int interior = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double gap = gap_d(rng), v_c = speed_d(rng), v_p = speed_d(rng), margin = 0.5;
    const SavableInputBound b = BrakeSavableInputBound(gap, v_c, v_p, kUmin, kUmax, kLeaderDecel, kTau, margin);
    auto saves = [&](double u) { return BrakeBackupMinGapAfter(u, gap, v_c, v_p, kUmin, kLeaderDecel, kTau) > margin; };
    const double u_b = BrakeBackupInput(v_c, kUmin, kTau);
    // Grid over [u_b, u_max] in steps of 1e-3: the largest saving grid point.
    double grid_best = -1e9;
    for (double u = u_b; u <= kUmax + 1e-12; u += 1e-3)
      if (saves(u)) grid_best = u;
    ASSERT_EQ(b.savable, saves(u_b)) << gap << " " << v_c << " " << v_p;
    if (!b.savable) {
      EXPECT_EQ(b.u_bound, u_b);
      continue;
    }
    EXPECT_TRUE(saves(b.u_bound));
    EXPECT_GE(b.u_bound, grid_best - 1e-12);
    EXPECT_LE(b.u_bound, grid_best + 1e-3 + 1e-9);
    if (b.u_bound < kUmax) {
      EXPECT_FALSE(saves(b.u_bound + 1e-9));
      ++interior;
    }
  }
  EXPECT_GT(interior, 15);  // the bound is inside (u_b, u_max) in a good share of the states
}

/// The exact discrete double integrators of SPEC §2 with the world's stop clamps.
struct Plant {
  double gap, v_c, v_p;
  void Step(double u, double a_p) {
    const double a_c = std::max(u, -v_c / kTau);
    a_p = std::max(a_p, -v_p / kTau);
    gap += kTau * (v_p - v_c) + 0.5 * kTau * kTau * (a_p - a_c);
    v_c = std::max(0.0, v_c + kTau * a_c);
    v_p = std::max(0.0, v_p + kTau * a_p);
  }
};

/// Leader accelerations: piecewise-constant segments in [−leader_decel_max, 2] m/s², each
/// episode with one full stop at −leader_decel_max from cruising speed.
std::vector<double> LeaderAccelerations(std::mt19937_64& rng, int steps) {
  std::uniform_real_distribution<double> accel(-kLeaderDecel, 2.0);
  std::uniform_int_distribution<int> length(2, 12);
  std::vector<double> a;
  while (static_cast<int>(a.size()) < steps / 2) {
    const double value = accel(rng);
    for (int n = length(rng); n > 0; --n) a.push_back(value);
  }
  a.resize(steps / 2);
  a.resize(steps, 0.0);  // cruise, then the hard stop
  for (int k = steps / 2 + 20; k < steps; ++k) a[k] = -kLeaderDecel;
  return a;
}

struct ClosedLoopCounts {
  int collisions = 0;         // episodes whose gap reached collision_gap (0)
  int unsavable_steps = 0;    // steps whose state the certifier found not brake-savable
  int above_bound = 0;        // applied inputs above u_sav (other than the backup)
  double min_gap = 1e9;
};

/// The certifier of these tests: a minimal-intervention filter, with or without the row.
MpcConfig SavableFilterConfig(bool brake_savable) {
  MpcConfig mpc;
  mpc.objective = MpcObjective::kMinIntervention;
  mpc.brake_savable = brake_savable;
  return mpc;
}

/// An RL action of u_max on every step (the most aggressive request) behind random leaders
/// that start and drive at 15–30 m/s, certified with no preview (ā_p = 0), as in SUMO.
ClosedLoopCounts RunClosedLoop(bool brake_savable) {
  const DynamicsConfig dyn;
  const TubeMpc certifier(SavableFilterConfig(brake_savable), dyn);
  TubeMpcWorkspace ws;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> speed(15.0, 30.0);
  ClosedLoopCounts counts;
  for (int episode = 0; episode < 12; ++episode) {
    const double v0 = speed(rng);
    // Start brake-savable: far enough for the worst case (v0²/(2·3) − v0²/(2·4.5) ≈ v0²/18).
    Plant p{v0 * v0 / 18.0 + 10.0, v0, v0};
    TubeMpcState state;
    bool collided = false;
    for (double a_p : LeaderAccelerations(rng, 240)) {
      if (p.v_p >= 33.0) a_p = std::min(a_p, 0.0);
      CertifyRequest req;
      req.x = Eigen::Vector2d(p.gap - dyn.headway * p.v_c - dyn.standstill_distance, p.v_p - p.v_c);
      req.v_c = p.v_c;
      req.u_rl = kUmax;
      const CertifyResult r = certifier.Certify(req, state, ws);
      if (brake_savable) {
        if (!r.savable) ++counts.unsavable_steps;
        if (r.status != CertificationStatus::kBackupBrake && r.u_safe > r.u_savable) ++counts.above_bound;
      }
      p.Step(r.u_safe, a_p);
      counts.min_gap = std::min(counts.min_gap, p.gap);
      if (p.gap <= dyn.collision_gap) collided = true;
    }
    counts.collisions += collided ? 1 : 0;
  }
  return counts;
}

TEST(BrakeSavableClosedLoop, TheRowKeepsEveryStateSavableAndTheGapAboveTheMargin) {
  const ClosedLoopCounts with_row = RunClosedLoop(true);
  EXPECT_EQ(with_row.collisions, 0);
  EXPECT_EQ(with_row.unsavable_steps, 0);
  EXPECT_EQ(with_row.above_bound, 0);
  EXPECT_GT(with_row.min_gap, MpcConfig{}.brake_savable_margin);
  // The reference: the same certifier and leaders without the row collide.
  const ClosedLoopCounts without_row = RunClosedLoop(false);
  EXPECT_GT(without_row.collisions, 0);
}

TEST(BrakeSavableRow, IpoptAndTheFastPathAgreeWhereTheRowBinds) {
  const DynamicsConfig dyn;
  const TubeMpc certifier(SavableFilterConfig(true), dyn);
  TubeMpcWorkspace ws;
  int binding = 0;
  for (double gap : {40.0, 45.0, 50.0, 60.0}) {
    const double v = 25.0;
    CertifyRequest req;
    req.x = Eigen::Vector2d(gap - dyn.headway * v - dyn.standstill_distance, 0.0);
    req.v_c = v;
    req.u_rl = kUmax;
    TubeMpcState state;
    const CertifyResult fast = certifier.Certify(req, state, ws);
    const CertifyResult ipopt = certifier.SolveWithIpopt(req, ws);
    ASSERT_EQ(fast.status, CertificationStatus::kCertified) << gap;
    ASSERT_EQ(ipopt.qp, QpOutcome::kOptimal) << gap;
    EXPECT_TRUE(fast.savable);
    EXPECT_LE(fast.u_safe, fast.u_savable);
    EXPECT_NEAR(fast.u_safe, ipopt.u_safe, 1e-5) << gap;
    if (fast.u_savable < kUmax && std::abs(fast.u_safe - fast.u_savable) < 1e-6) ++binding;
  }
  EXPECT_GE(binding, 3);  // the RL action u_max is cut to u_sav (to the solver's back-off)
}

TEST(BrakeSavableRow, NeedsTheBrakeBackup) {
  MpcConfig mpc;
  mpc.brake_savable = true;
  mpc.backup = BackupPolicy::kLinearFeedback;
  // The config visitor's check is what the YAML loader reports; here the model refuses too.
  EXPECT_THROW(TubeMpc(mpc, DynamicsConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace ecodrive
