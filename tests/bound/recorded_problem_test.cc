// The bound behind a recorded car-following segment: the leader rebuilt from its speeds and
// the recorded CAV replayed from its accelerations give the recorded gaps; the replay's
// measures against a hand calculation; the CAV-only bound is feasible, ends at the recorded
// speed, and is below the recorded CAV where that CAV is inside the bound's set.
#include "lib/bound/recorded_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "lib/config/experiment_config.h"
#include "lib/world/energy.h"

namespace ecodrive::bound {
namespace {

// A leader at 20 + 2 sin(0.1 t) m/s and a CAV driving the leader's speed of 1 s earlier,
// starting 30 m behind; gaps from the trapezoid positions (SUMO's ballistic update).
CarFollowingPair Following(int n, double tau) {
  CarFollowingPair p;
  p.event_id = 7;
  double s_p = 30.0, s_c = 0.0;
  auto v_lead = [](double t) { return 20.0 + 2.0 * std::sin(0.1 * t); };
  for (int k = 0; k <= n; ++k) {
    const double t = 100.0 + k * tau;
    const double vp = v_lead(t), vc = v_lead(t - 1.0);
    if (k > 0) {
      s_p += 0.5 * tau * (p.v_leader.back() + vp);
      s_c += 0.5 * tau * (p.v_follower.back() + vc);
    }
    p.t_s.push_back(t);
    p.v_leader.push_back(vp);
    p.v_follower.push_back(vc);
    p.gap_m.push_back(s_p - s_c);
  }
  return p;
}

TEST(RecordedProblem, ReplaysTheRecordedGapsAndMeasuresByHand) {
  const ExperimentConfig config;
  const double tau = config.world.dynamics.tau;
  const CarFollowingPair seg = Following(120, tau);
  TimeGapBand band;
  band.time_gap_max = 2.5;
  band.standstill_gap = 3.0;
  const BoundProblem p = ProblemBehindRecorded(seg, config.world, config.mpc, band);
  ASSERT_EQ(p.steps(), 120);
  EXPECT_EQ(p.follower_weight, 0.0);
  const CavReplay r = ReplayCav(p, RecordedInputs(seg, tau));
  double tg = 0.0, e = 0.0, d = 0.0;
  const EnergyModel energy(config.world.energy);
  for (int k = 0; k <= 120; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_NEAR(p.s_p[i] - r.s_c[i], seg.gap_m[i], 1e-9) << k;
    EXPECT_NEAR(r.v_c[i], seg.v_follower[i], 1e-9) << k;
    if (k == 120) break;
    tg += seg.gap_m[i] / seg.v_follower[i];
    const double a = (seg.v_follower[i + 1] - seg.v_follower[i]) / tau;
    e += tau * energy.Power(seg.v_follower[i], a);
    d += 0.5 * tau * (seg.v_follower[i] + seg.v_follower[i + 1]);
  }
  EXPECT_NEAR(r.mean_time_gap_s, tg / 120, 1e-12);
  EXPECT_NEAR(r.energy_J, e, 1e-6);
  EXPECT_NEAR(r.kj_per_km, e / d, 1e-9);
  // Kinetic-neutral: K(v) = p01 v + p11 v²/2 + p21 v³/3 of the default map, by hand.
  auto K = [](double v) { return 1213.0 * v + 2484.0 * v * v / 2 + 1.374 * v * v * v / 3; };
  EXPECT_NEAR(r.kj_per_km_kinetic_neutral, (e - (K(seg.v_follower.back()) - K(seg.v_follower.front()))) / d, 1e-9);
  EXPECT_EQ(r.steps_outside_bound_set, 0);
  EXPECT_LT(r.max_band_excess_m, 0.0);

  // The recorded CAV is in the bound's set: the bound is at or below it, and in the set itself.
  const BoundSolution sol = SolveClairvoyantBound(p);
  ASSERT_TRUE(sol.solved) << sol.status;
  const CavReplay b = ReplayCav(p, sol.u);
  EXPECT_LE(b.kj_per_km, r.kj_per_km);
  EXPECT_NEAR(b.v_c.back(), seg.v_follower.back(), 1e-6);  // ends at the recorded speed
  EXPECT_NEAR(b.kj_per_km, sol.objective_kj_per_km, 1e-6);
  EXPECT_EQ(b.steps_outside_bound_set, 0);
  EXPECT_LE(b.max_band_excess_m, 0.0);
  EXPECT_GT(b.min_gap_m, 0.0);
}

TEST(RecordedProblem, MeanTimeGapAndBadSegments) {
  CarFollowingPair a, b;
  a.t_s = {0, 0.5};
  a.gap_m = {20, 30};
  a.v_follower = {10, 0.5};  // the second sample is below 1 m/s: not counted
  a.v_leader = {10, 10};
  b.t_s = {0, 0.5};
  b.gap_m = {40, 45};
  b.v_follower = {20, 15};
  b.v_leader = {20, 20};
  EXPECT_NEAR(RecordedMeanTimeGap({a, b}), (2.0 + 2.0 + 3.0) / 3, 1e-12);
  const ExperimentConfig config;
  CarFollowingPair coarse = b;
  coarse.t_s = {0, 1.0};
  EXPECT_THROW(ProblemBehindRecorded(coarse, config.world, config.mpc, TimeGapBand()), std::invalid_argument);
  EXPECT_THROW(ReplayCav(ProblemBehindRecorded(b, config.world, config.mpc, TimeGapBand()), {0.0, 0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ecodrive::bound
