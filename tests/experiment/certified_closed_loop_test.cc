// Recursive feasibility and safety of the safe formulation in closed loop through the real
// world (VecWorld: stop clamps, PV measurement noise in the PV transition, the noisy
// per-(k, i) predictor, HDV noise) and the trainer's certification stage, stepped as training
// steps (lib/loop's ClosedLoopStep), behind adversarial leaders inside the stated bounds
// (lib/safety/README.md), and the brake backup behind a leader outside them.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "lib/config/experiment_config.h"
#include "lib/loop/closed_loop_step.h"
#include "lib/safety/tube_mpc.h"
#include "lib/world/vec_world.h"

namespace ecodrive {
namespace {

// Piecewise-constant accelerations in [a_lo, a_hi] held 2–10 s, speeds kept in [0, 30] m/s,
// standstills held 3–8 s; a(k) = (v(k+1) − v(k))/τ stays in [min(a_lo, −v/τ), a_hi].
LeaderProfile AdversarialLeader(int id, double a_lo, double a_hi, int steps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> A(a_lo, a_hi), hold(2.0, 10.0), wait(3.0, 8.0);
  const double tau = 0.5;
  std::vector<double> v{12.0};
  while (static_cast<int>(v.size()) < steps) {
    const double a = A(rng);
    const int n = static_cast<int>(hold(rng) / tau);
    for (int i = 0; i < n && static_cast<int>(v.size()) < steps; ++i) {
      v.push_back(std::clamp(v.back() + tau * a, 0.0, 30.0));
      if (v.back() == 0.0) {
        const int w = static_cast<int>(wait(rng) / tau);
        for (int j = 0; j < w; ++j) v.push_back(0.0);
        break;
      }
    }
  }
  v.resize(steps);
  return LeaderProfile::FromSpeeds(id, "adversarial", tau, v);
}

struct ClosedLoopCounts {
  int steps = 0, not_certified = 0, backups = 0, flags = 0, violations = 0, collisions = 0;
  int backup_at_spike = 0;
};

ClosedLoopCounts RunClosedLoop(const ExperimentConfig& cfg, LeaderPoolPtr pool, int episodes, bool rl, int spike_step = -1) {
  WorldOptions opt;
  opt.num_envs = pool->size();
  opt.seed = 11;
  opt.auto_reset = true;
  VecWorld world(cfg.world, pool, opt);
  const int E = opt.num_envs;
  for (int e = 0; e < E; ++e) {
    EnvResetOptions r;
    r.profile_index = e;
    world.ResetEnv(e, r);
  }
  ClosedLoopStep step(cfg, E, /*certify=*/true);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  std::vector<double> u_rl(E);
  std::vector<std::uint8_t> active(E, 1);
  ClosedLoopCounts c;
  for (int k = 0; k < episodes * cfg.world.episode_steps; ++k) {
    for (int e = 0; e < E; ++e) u_rl[e] = rl ? U(rng) : 0.0;
    const int k_episode = world.EpisodeStep(0);
    step.Step(world, u_rl.data(), active.data(), InactiveLanes::kStepWithZero, nullptr);
    const StepBatch& batch = step.batch();
    for (int e = 0; e < E; ++e) {
      const StepInfo& info = batch.info[e];
      const StepRecord& r = step.record(e);
      ++c.steps;
      c.not_certified += r.status != CertificationStatus::kCertified;
      const bool backup = r.status == CertificationStatus::kBackupBrake;
      c.backups += backup;
      if (backup && e == 0 && k_episode == spike_step) ++c.backup_at_spike;
      c.flags += !r.w_in_W.value();
      // X from the world's own state, not from the record's verdict.
      c.violations += info.x_after(0) < cfg.mpc.x1_min - 1e-9 || info.x_after(1) < cfg.mpc.x2_min - 1e-9;
      c.collisions += info.collision;
    }
    for (const EpisodeSummary& s : batch.finished) {
      EnvResetOptions r;
      r.profile_index = s.env;
      world.ResetEnv(s.env, r);
      step.ResetLane(s.env);
    }
  }
  return c;
}

TEST(CertifiedClosedLoop, AdversarialLeadersInsideTheBoundsAreCertifiedAtEveryStep) {
  // The tube layer's recursive feasibility (lib/safety/README.md part 2): the paper's preview
  // and no brake-savable row, whose bound the shifted candidate need not meet.
  ExperimentConfig cfg;  // safe formulation, d0 = 3 m, paper disturbances
  cfg.world.episode_steps = 600;
  cfg.mpc.threads = 1;
  cfg.world.disturbance.predictor = PvPredictor::kNoisyTruth;
  cfg.mpc.brake_savable = false;
  // Newly previewed values ≥ −(1.5 − n_p): the true leader brakes at most 1.3 m/s².
  auto pool = std::make_shared<LeaderPool>();
  for (int i = 0; i < 4; ++i) pool->profiles.push_back(AdversarialLeader(i, -1.3, 2.5, 600, 100 + i));
  for (const bool rl : {false, true}) {
    const ClosedLoopCounts c = RunClosedLoop(cfg, pool, 2, rl);
    EXPECT_EQ(c.steps, 2 * 600 * 4);
    EXPECT_EQ(c.not_certified, 0) << "rl=" << rl;
    EXPECT_EQ(c.flags, 0) << "rl=" << rl;
    EXPECT_EQ(c.violations, 0) << "rl=" << rl;
    EXPECT_EQ(c.collisions, 0) << "rl=" << rl;
  }
  // The default (the invariant on, a constant-speed predictor the CAV can run): fallbacks may
  // happen, collisions may not.
  ExperimentConfig dflt;
  dflt.world.episode_steps = 600;
  dflt.mpc.threads = 1;
  for (const bool rl : {false, true}) {
    const ClosedLoopCounts c = RunClosedLoop(dflt, pool, 2, rl);
    EXPECT_EQ(c.collisions, 0) << "rl=" << rl;
  }
}

TEST(CertifiedClosedLoop, HighwaySpikeLeaderGetsTheBackupAndNoCollision) {
  // 24 m/s, up to 35 m/s at 1.1 m/s², −9.6 m/s² for one 0.5 s step, then −2.8 m/s² to 16 m/s.
  std::vector<double> v(20, 24.0);
  while (v.back() < 35.0) v.push_back(std::min(35.0, v.back() + 0.55));
  for (int i = 0; i < 10; ++i) v.push_back(35.0);
  const int spike = static_cast<int>(v.size()) - 1;
  v.push_back(35.0 - 4.8);
  while (v.back() > 16.0) v.push_back(std::max(16.0, v.back() - 1.4));
  for (int i = 0; i < 40; ++i) v.push_back(16.0);
  auto pool = std::make_shared<LeaderPool>();
  pool->profiles.push_back(LeaderProfile::FromSpeeds(1, "spike", 0.5, v));
  ExperimentConfig cfg;
  cfg.world.episode_steps = static_cast<int>(v.size());
  cfg.world.initial.gap_pc = 15.0;
  cfg.mpc.threads = 1;
  cfg.world.disturbance.predictor = PvPredictor::kNoisyTruth;  // the spike is seen in the preview
  for (const bool rl : {false, true}) {
    const ClosedLoopCounts c = RunClosedLoop(cfg, pool, 1, rl, spike);
    EXPECT_EQ(c.collisions, 0) << "rl=" << rl;
    EXPECT_EQ(c.backup_at_spike, 1) << "rl=" << rl;
  }
}

}  // namespace
}  // namespace ecodrive
