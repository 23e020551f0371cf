#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include "lib/world/leader_loaders.h"
#include "lib/world/vec_world.h"

namespace ecodrive {
namespace {

LeaderPoolPtr SyntheticPool(const WorldConfig& c, int n = 4) {
  LeaderConfig lc = c.leader;
  lc.pool_size = n;
  return std::make_shared<LeaderPool>(LoadLeaderPool(lc, "", c.dynamics.tau, 77));
}

WorldConfig ShortEpisodes() {
  WorldConfig c;
  c.episode_steps = 120;
  return c;
}

// A simple policy of the env's own observation (C layout), so envs stay independent.
double Policy(const double* obs) { return 0.3 * (obs[0] - 18.0) + 0.8 * obs[2]; }

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameInfo(const StepInfo& a, const StepInfo& b) {
  EXPECT_TRUE(SameBits(a.reward, b.reward));
  EXPECT_TRUE(SameBits(a.x_after(0), b.x_after(0)));
  EXPECT_TRUE(SameBits(a.x_after(1), b.x_after(1)));
  EXPECT_TRUE(SameBits(a.a_h, b.a_h));
  EXPECT_TRUE(SameBits(a.T_hat, b.T_hat));
  EXPECT_EQ(a.done, b.done);
  EXPECT_EQ(a.k, b.k);
}

TEST(VecWorld, DeterministicForAFixedSeed) {
  const WorldConfig c = ShortEpisodes();
  const auto pool = SyntheticPool(c);
  WorldOptions o;
  o.num_envs = 3;
  o.seed = 5;
  VecWorld a(c, pool, o), b(c, pool, o);
  o.seed = 6;
  VecWorld other(c, pool, o);
  StepBatch ba, bb, bo;
  std::vector<double> obs(15), u(3);
  bool differs = false;
  for (int step = 0; step < 300; ++step) {
    a.Observations(obs.data());
    for (int e = 0; e < 3; ++e) u[static_cast<std::size_t>(e)] = Policy(&obs[static_cast<std::size_t>(5 * e)]);
    a.Step(u.data(), &ba);
    b.Step(u.data(), &bb);
    other.Step(u.data(), &bo);
    for (int e = 0; e < 3; ++e) ExpectSameInfo(ba.info[static_cast<std::size_t>(e)], bb.info[static_cast<std::size_t>(e)]);
    differs |= !SameBits(ba.info[0].x_after(0), bo.info[0].x_after(0));
  }
  EXPECT_TRUE(differs);
}

TEST(VecWorld, EnvThreeOfEightEqualsTheSameEnvAlone) {
  const WorldConfig c = ShortEpisodes();
  const auto pool = SyntheticPool(c);
  WorldOptions o8;
  o8.num_envs = 8;
  o8.seed = 21;
  WorldOptions o1 = o8;
  o1.num_envs = 1;
  o1.first_env_index = 3;
  VecWorld batch(c, pool, o8), alone(c, pool, o1);
  StepBatch b8, b1;
  std::vector<double> obs8(40), obs1(5), u8(8), u1(1);
  int episodes = 0;
  for (int step = 0; step < 400; ++step) {
    batch.Observations(obs8.data());
    alone.Observations(obs1.data());
    for (int j = 0; j < 5; ++j) ASSERT_TRUE(SameBits(obs8[static_cast<std::size_t>(15 + j)], obs1[static_cast<std::size_t>(j)]));
    EXPECT_EQ(batch.PredictLeaderAcceleration(3, 10), alone.PredictLeaderAcceleration(0, 10));
    for (int e = 0; e < 8; ++e) u8[static_cast<std::size_t>(e)] = Policy(&obs8[static_cast<std::size_t>(5 * e)]);
    u1[0] = Policy(obs1.data());
    batch.Step(u8.data(), &b8);
    alone.Step(u1.data(), &b1);
    ExpectSameInfo(b8.info[3], b1.info[0]);
    episodes += b1.info[0].done;
  }
  EXPECT_GE(episodes, 3);  // resets are covered
}

// Holding env 1 for some calls leaves it exactly where it was (no state change, no random
// draw): afterwards it continues as the same env of a world that never held it.
TEST(VecWorld, HeldEnvIsUntouchedAndContinuesAsIfNeverHeld) {
  const WorldConfig c = ShortEpisodes();
  const auto pool = SyntheticPool(c);
  WorldOptions o;
  o.num_envs = 2;
  o.seed = 9;
  VecWorld held(c, pool, o), reference(c, pool, o);
  StepBatch bh, br;
  std::vector<double> obs_h(10), obs_r(10), u_h(2), u_r(2);
  const std::uint8_t hold_env1[2] = {1, 0};
  int held_calls = 0;
  for (int step = 0; step < 260; ++step) {
    held.Observations(obs_h.data());
    for (int e = 0; e < 2; ++e) u_h[static_cast<std::size_t>(e)] = Policy(&obs_h[static_cast<std::size_t>(5 * e)]);
    if (step % 7 == 3) {  // env 1 held
      const std::vector<double> before(obs_h.begin() + 5, obs_h.end());
      const int k_before = held.EpisodeStep(1);
      held.Step(u_h.data(), &bh, hold_env1);
      ++held_calls;
      EXPECT_EQ(bh.info[1].k, k_before);
      EXPECT_FALSE(bh.info[1].done);
      EXPECT_EQ(held.EpisodeStep(1), k_before);
      for (int j = 0; j < 5; ++j) EXPECT_TRUE(SameBits(bh.next_observation[static_cast<std::size_t>(5 + j)], before[static_cast<std::size_t>(j)]));
      continue;
    }
    reference.Observations(obs_r.data());
    for (int j = 0; j < 5; ++j) ASSERT_TRUE(SameBits(obs_h[static_cast<std::size_t>(5 + j)], obs_r[static_cast<std::size_t>(5 + j)]));
    for (int e = 0; e < 2; ++e) u_r[static_cast<std::size_t>(e)] = Policy(&obs_r[static_cast<std::size_t>(5 * e)]);
    held.Step(u_h.data(), &bh);
    reference.Step(u_r.data(), &br);
    ExpectSameInfo(bh.info[1], br.info[1]);
  }
  EXPECT_GE(held_calls, 30);
}

TEST(VecWorld, SaveLoadContinuesBitwise) {
  WorldConfig c = ShortEpisodes();
  c.estimator.window = 20;  // the ring buffer must travel too
  const auto pool = SyntheticPool(c);
  WorldOptions o;
  o.num_envs = 4;
  o.seed = 3;
  VecWorld a(c, pool, o);
  StepBatch ba, bb;
  std::vector<double> obs(20), u(4);
  auto act = [&](VecWorld& w) {
    w.Observations(obs.data());
    for (int e = 0; e < 4; ++e) u[static_cast<std::size_t>(e)] = Policy(&obs[static_cast<std::size_t>(5 * e)]);
  };
  for (int step = 0; step < 170; ++step) {
    act(a);
    a.Step(u.data(), &ba);
  }
  std::stringstream state;
  a.Save(state);
  VecWorld b(c, pool, o);
  b.Load(state);
  for (int step = 0; step < 300; ++step) {
    act(a);
    std::vector<double> ua = u;
    act(b);
    ASSERT_EQ(ua, u);
    EXPECT_EQ(a.PredictLeaderAcceleration(1, 5), b.PredictLeaderAcceleration(1, 5));
    a.Step(u.data(), &ba);
    b.Step(u.data(), &bb);
    for (int e = 0; e < 4; ++e) ExpectSameInfo(ba.info[static_cast<std::size_t>(e)], bb.info[static_cast<std::size_t>(e)]);
    ASSERT_EQ(ba.finished.size(), bb.finished.size());
    for (std::size_t i = 0; i < ba.finished.size(); ++i) {
      EXPECT_TRUE(SameBits(ba.finished[i].holistic_kj_per_km, bb.finished[i].holistic_kj_per_km));
      EXPECT_TRUE(SameBits(ba.finished[i].return_total, bb.finished[i].return_total));
    }
  }
  WorldOptions wrong = o;
  wrong.num_envs = 2;
  VecWorld c2(c, pool, wrong);
  std::stringstream again;
  a.Save(again);
  EXPECT_THROW(c2.Load(again), std::runtime_error);
  std::stringstream full;
  a.Save(full);
  std::stringstream truncated(full.str().substr(0, full.str().size() / 2));
  VecWorld d(c, pool, o);
  EXPECT_THROW(d.Load(truncated), std::runtime_error);
}

TEST(VecWorld, OneStepByHandWithoutDisturbances) {
  WorldConfig c;
  c.disturbance.enabled = false;
  c.drivers.sample = false;
  c.idm.time_headway = 1.2;
  auto pool = std::make_shared<LeaderPool>();
  pool->profiles.push_back(LeaderProfile::FromSpeeds(7, "t", 0.5, {10.0, 11.0, 11.0}));
  VecWorld w(c, pool, WorldOptions());
  // Reset: v_p = 10, v_c = 10 − 1.6416, v_h = v_c − 0.5; s_h = 0, s_c = 20, s_p = 40.
  const PhysicalState s0 = w.State(0);
  EXPECT_DOUBLE_EQ(s0.v_c, 10.0 - 1.6416);
  EXPECT_DOUBLE_EQ(s0.v_h, 10.0 - 1.6416 - 0.5);
  EXPECT_DOUBLE_EQ(s0.s_p, 40.0);
  const double u = 0.4;
  StepBatch b;
  w.Step(&u, &b);
  const StepInfo& i = b.info[0];
  const PhysicalState s1 = w.State(0);
  EXPECT_DOUBLE_EQ(s1.s_p, 40.0 + 0.5 * 10.0 + 0.125 * 2.0);
  EXPECT_DOUBLE_EQ(s1.v_p, 11.0);
  EXPECT_DOUBLE_EQ(s1.s_c, 20.0 + 0.5 * s0.v_c + 0.125 * 0.4);
  EXPECT_DOUBLE_EQ(s1.v_c, s0.v_c + 0.2);
  const IdmModel idm;
  const double a_h = idm.Acceleration(1.2, s0.v_h, 20.0, s0.v_h - s0.v_c);
  EXPECT_DOUBLE_EQ(i.a_h, a_h);
  EXPECT_DOUBLE_EQ(s1.v_h, s0.v_h + 0.5 * a_h);
  // x = [s_pc − h v_c − d0, v_p − v_c] with d0 = 3.
  EXPECT_NEAR(i.x_before(0), 20.0 - 0.5 * s0.v_c - 3.0, 1e-12);
  EXPECT_NEAR(i.x_after(0), (s1.s_p - s1.s_c) - 0.5 * s1.v_c - 3.0, 1e-12);
  // Nominal model with the true a_p reproduces the step exactly without disturbances.
  EXPECT_NEAR((w.model().Nominal(i.x_before, u, 2.0) - i.x_after).norm(), 0.0, 1e-12);
  // Rewards: r_c from P(v_c(0), u), r_h from the T̂0 = 1 s IDM estimate, r_t/r_s after the step.
  const EnergyModel em;
  EXPECT_DOUBLE_EQ(i.terms.r_c, EnergyReward(1.0 / 30000.0, em.Power(s0.v_c, 0.4), 0.5));
  EXPECT_DOUBLE_EQ(i.terms.r_h, EnergyReward(1.0 / 30000.0,
                                             em.Power(s0.v_h, idm.Acceleration(1.0, s0.v_h, 20.0, s0.v_h - s0.v_c)), 0.5));
  EXPECT_DOUBLE_EQ(i.terms.r_t, 0.0);  // TG ≈ 2.2 s < 2.5 s
  EXPECT_DOUBLE_EQ(i.terms.r_s, 0.0);  // opening
  EXPECT_DOUBLE_EQ(i.reward, i.terms.Total());
  EXPECT_DOUBLE_EQ(i.power_c_W, em.Power(s0.v_c, 0.4));
}

TEST(VecWorld, EnergyClipOfTheConfigBoundsTheEnergyReward) {
  // Full throttle at v_c = 8.3584 m/s: P ≈ 96 kW, so −α P τ ≈ −1.6 lies beyond the paper's
  // clip of 1; with world.reward.energy_clip = 10 the reward is the energy itself.
  for (const double clip : {1.0, 10.0}) {
    WorldConfig c;
    c.disturbance.enabled = false;
    c.drivers.sample = false;
    c.reward.energy_clip = clip;
    auto pool = std::make_shared<LeaderPool>();
    pool->profiles.push_back(LeaderProfile::FromSpeeds(7, "t", 0.5, {10.0, 11.0, 11.0}));
    VecWorld w(c, pool, WorldOptions());
    const double v_c = w.State(0).v_c;
    const double u = 3.0;
    StepBatch b;
    w.Step(&u, &b);
    const double exact = -EnergyModel().Power(v_c, u) * 0.5 / 30000.0;
    ASSERT_LT(exact, -1.5);
    EXPECT_DOUBLE_EQ(b.info[0].terms.r_c, clip == 1.0 ? -1.0 : exact);
  }
}

TEST(VecWorld, ScenariosObservationLayoutAndRewards) {
  for (const char* sc : {"A", "B", "C"}) {
    WorldConfig c = ShortEpisodes();
    c.scenario = ParseChoice<WorldScenario>(sc).value();
    VecWorld w(c, SyntheticPool(c), WorldOptions());
    EXPECT_EQ(w.observation_dim(), std::string(sc) == "C" ? 5 : 3);
    std::vector<double> obs(static_cast<std::size_t>(w.observation_dim()));
    w.Observation(0, obs.data());
    const PhysicalState s = w.State(0);
    if (std::string(sc) == "A") {
      EXPECT_DOUBLE_EQ(obs[0], s.s_p - s.s_h);
      EXPECT_TRUE(std::isnan(s.s_c));
    } else {
      EXPECT_DOUBLE_EQ(obs[0], 20.0);
      EXPECT_DOUBLE_EQ(obs.back(), std::string(sc) == "C" ? s.v_h : s.v_c);
    }
    StepBatch b;
    double u = 0.5;
    for (int k = 0; k < 120; ++k) {
      w.Step(&u, &b);
      if (std::string(sc) != "C") {
        EXPECT_EQ(b.info[0].terms.r_h, 0.0);
      }
      if (std::string(sc) == "A") {
        EXPECT_EQ(b.info[0].reward, 0.0);
        // No CAV: the reported gap and x are the PV-HDV ones (from positions, by hand).
        const PhysicalState after = w.State(0);
        if (b.finished.empty()) {
          EXPECT_DOUBLE_EQ(b.info[0].gap_pc, after.s_p - after.s_h);
          EXPECT_GT(b.info[0].gap_pc, 0.0);
          EXPECT_FALSE(b.info[0].collision);
        }
      }
    }
    ASSERT_EQ(b.finished.size(), 1u);
    const EpisodeSummary& e = b.finished[0];
    EXPECT_EQ(e.steps, 120);
    EXPECT_TRUE(b.info[0].truncated);
    EXPECT_FALSE(b.info[0].terminal);
    EXPECT_NEAR(e.kj_per_km_h, e.energy_h_J / e.distance_h_m, 1e-9);
    if (std::string(sc) != "A") {
      EXPECT_NEAR(e.holistic_kj_per_km, e.kj_per_km_c + e.kj_per_km_h, 1e-9);
    }
    EXPECT_EQ(w.EpisodeStep(0), 0);  // auto reset
  }
}

TEST(VecWorld, CollisionTerminatesTheUnfilteredBaseline) {
  WorldConfig c = ShortEpisodes();
  WorldOptions o;
  o.terminate_on_collision = true;
  VecWorld w(c, SyntheticPool(c), o);
  StepBatch b;
  const double u = 3.0;  // full throttle into the leader
  int steps = 0;
  double energy = 0.0;
  for (; steps < 120; ++steps) {
    w.Step(&u, &b);
    energy += b.info[0].power_c_W * 0.5;
    if (b.info[0].done) break;
  }
  ASSERT_LT(steps, 120);
  EXPECT_TRUE(b.info[0].collision);
  EXPECT_TRUE(b.info[0].terminal);
  EXPECT_FALSE(b.info[0].truncated);
  EXPECT_DOUBLE_EQ(b.info[0].reward, -500.0);
  EXPECT_LE(b.info[0].gap_pc, 0.0);
  ASSERT_EQ(b.finished.size(), 1u);
  EXPECT_TRUE(b.finished[0].ended_by_collision);
  EXPECT_EQ(b.finished[0].collisions, 1);
  EXPECT_LE(b.finished[0].min_gap_pc, 0.0);
  EXPECT_NEAR(b.finished[0].energy_c_J, energy, 1e-6);
}

TEST(VecWorld, ResetOntoChosenProfileTAndGap) {
  WorldConfig c = ShortEpisodes();
  const auto pool = SyntheticPool(c, 5);
  VecWorld w(c, pool, WorldOptions());
  EnvResetOptions r;
  r.profile_index = 4;
  r.time_headway = 2.25;
  r.gap_pc = 15.0;
  w.ResetEnv(0, r);
  EXPECT_EQ(w.ProfileIndex(0), 4);
  EXPECT_DOUBLE_EQ(w.TrueTimeHeadway(0), 2.25);
  EXPECT_DOUBLE_EQ(w.EstimatedTimeHeadway(0), 1.0);
  double obs[5];
  w.Observation(0, obs);
  EXPECT_DOUBLE_EQ(obs[0], 15.0);
  EXPECT_DOUBLE_EQ(w.State(0).v_p, pool->profiles[4].speed[0]);
  EXPECT_THROW(w.ResetEnv(0, EnvResetOptions{9}), std::out_of_range);
  StepBatch b;
  const double bad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.Step(&bad, &b), std::invalid_argument);
}

TEST(VecWorld, DriverPopulationIsSampled) {
  WorldConfig c = ShortEpisodes();
  WorldOptions o;
  o.num_envs = 64;
  VecWorld w(c, SyntheticPool(c), o);
  double lo = 10, hi = 0;
  for (int e = 0; e < 64; ++e) {
    const double T = w.TrueTimeHeadway(e);
    lo = std::min(lo, T);
    hi = std::max(hi, T);
    const double idx = (T - 0.5) / (2.5 / 99.0);
    EXPECT_NEAR(idx, std::round(idx), 1e-9);  // one of the 100 evenly spaced values
  }
  EXPECT_LT(lo, 1.0);
  EXPECT_GT(hi, 2.5);
}

TEST(VecWorld, EstimatorTracksTheHdvInsideTheWorld) {
  WorldConfig c;
  c.drivers.sample = false;
  c.idm.time_headway = 1.8;
  VecWorld w(c, SyntheticPool(c), WorldOptions());
  StepBatch b;
  std::vector<double> obs(5);
  for (int k = 0; k < 299; ++k) {
    w.Observations(obs.data());
    const double u = Policy(obs.data());
    w.Step(&u, &b);
  }
  EXPECT_NEAR(w.EstimatedTimeHeadway(0), 1.8, 0.15);
}

}  // namespace
}  // namespace ecodrive
