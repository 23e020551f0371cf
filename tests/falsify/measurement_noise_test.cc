// world.disturbance.pv_noise: in the measurement modes the PV moves exactly by its profile
// and only what the CAV measures carries the error; the default (transition) is unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "lib/config/config_loader.h"
#include "lib/world/vec_world.h"

namespace ecodrive {
namespace {

LeaderPoolPtr StopAndStandPool() {
  // 10 m/s, braking at 2 m/s² to standstill, then standing: a stopped leader must stay put.
  std::vector<double> v;
  for (int k = 0; k <= 10; ++k) v.push_back(std::max(0.0, 10.0 - 1.0 * k));
  for (int k = 0; k < 30; ++k) v.push_back(0.0);
  auto pool = std::make_shared<LeaderPool>();
  pool->profiles.push_back(LeaderProfile::FromSpeeds(0, "test", 0.5, v));
  return pool;
}

WorldConfig World(const std::string& pv_noise) {
  WorldConfig w = LoadExperimentConfig("").world;
  w.disturbance.pv_noise = ParseChoice<PvNoiseMode>(pv_noise).value();
  w.episode_steps = 40;
  return w;
}

struct Trace {
  std::vector<PhysicalState> truth;
  std::vector<Eigen::Vector2d> measured;
  std::vector<double> obs_gap;
};

Trace Drive(const WorldConfig& w) {
  WorldOptions o;
  o.seed = 11;
  o.auto_reset = false;
  VecWorld world(w, StopAndStandPool(), o);
  Trace r;
  StepBatch batch;
  const double u = -0.5;
  for (int k = 0; k < 40; ++k) {
    r.truth.push_back(world.State(0));
    r.measured.push_back(world.CarFollowingState(0));
    double obs[5];
    world.Observation(0, obs);
    r.obs_gap.push_back(obs[0]);
    world.Step(&u, &batch);
    EXPECT_TRUE(batch.info[0].x_after == world.CarFollowingState(0));  // measured, like x(k)
  }
  return r;
}

TEST(MeasurementNoise, TheLeaderMovesByItsProfileAlone) {
  for (const char* mode : {"measurement", "measurement_vertices", "measurement_optimistic"}) {
    const Trace r = Drive(World(mode));
    const LeaderPoolPtr pool = StopAndStandPool();
    const LeaderProfile& p = pool->profiles[0];
    double s = r.truth[0].s_p;
    for (int k = 0; k < 40; ++k) {
      EXPECT_DOUBLE_EQ(r.truth[k].v_p, p.Speed(k)) << mode << " k " << k;
      EXPECT_NEAR(r.truth[k].s_p, s, 1e-9) << mode << " k " << k;
      s += 0.5 * (p.Speed(k) + p.Speed(k + 1)) * 0.5;  // exact for constant acceleration per step
    }
  }
}

TEST(MeasurementNoise, TheTransitionModeMovesAStoppedLeader) {
  // The default: SPEC §3's noise enters the PV's motion (why the falsifier needs the option).
  const Trace r = Drive(World("transition"));
  double moved = 0.0;
  for (int k = 12; k < 40; ++k) moved = std::max(moved, std::abs(r.truth[k].s_p - r.truth[11].s_p));
  EXPECT_GT(moved, 0.01);
}

TEST(MeasurementNoise, TheMeasurementErrorIsAtTheChosenVertex) {
  const WorldConfig w = World("measurement_optimistic");
  const double h = w.dynamics.headway, d0 = w.dynamics.standstill_distance;
  for (const char* mode : {"measurement", "measurement_vertices", "measurement_optimistic"}) {
    const Trace r = Drive(World(mode));
    int plus_s = 0;
    for (int k = 0; k < 40; ++k) {
      const PhysicalState& t = r.truth[k];
      const double ds = r.measured[k](0) - (t.s_p - t.s_c - h * t.v_c - d0);
      const double dv = r.measured[k](1) - (t.v_p - t.v_c);
      EXPECT_NEAR(r.obs_gap[k] - (t.s_p - t.s_c), ds, 1e-9);
      if (std::string(mode) == "measurement") {
        EXPECT_LE(std::abs(ds), 0.1 + 1e-9);
        EXPECT_LE(std::abs(dv), 0.2 + 1e-9);
      } else if (std::string(mode) == "measurement_vertices") {
        EXPECT_NEAR(std::abs(ds), 0.1, 1e-9);
        EXPECT_NEAR(std::abs(dv), 0.2, 1e-9);
      } else {
        EXPECT_NEAR(ds, 0.1, 1e-9);
        EXPECT_NEAR(dv, 0.2, 1e-9);
      }
      plus_s += ds > 0 ? 1 : 0;
    }
    if (std::string(mode) == "measurement_vertices") {
      EXPECT_GT(plus_s, 5);  // both signs occur
      EXPECT_LT(plus_s, 35);
    }
  }
}

TEST(MeasurementNoise, SaveLoadContinuesBitwise) {
  const WorldConfig w = World("measurement_vertices");
  WorldOptions o;
  o.seed = 3;
  VecWorld a(w, StopAndStandPool(), o), b(w, StopAndStandPool(), o);
  StepBatch batch;
  const double u = 0.3;
  for (int k = 0; k < 5; ++k) a.Step(&u, &batch);
  std::stringstream state;
  a.Save(state);
  b.Load(state);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(a.CarFollowingState(0), b.CarFollowingState(0));
    a.Step(&u, &batch);
    b.Step(&u, &batch);
  }
}

}  // namespace
}  // namespace ecodrive
