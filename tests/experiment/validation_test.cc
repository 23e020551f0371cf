// train.validation: the validation episodes against a one-env-at-a-time reference, the
// certification invariant, and inside training: no effect on training, exact resume, the
// exported best policy scores what validation.csv says it scored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lib/config/config_loader.h"
#include "lib/run/atomic_file.h"
#include "lib/control/constraint_check.h"
#include "lib/train/run_policy_export.h"
#include "lib/train/policy_validation.h"
#include "lib/train/trainer.h"
#include "lib/train/validation_tracker.h"
#include "lib/rl/torchscript_policy.h"
#include "lib/world/leader_loaders.h"
#include "lib/world/vec_world.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

/// The trainer tests' small run, validated every 2 episodes on 7 drivers.
ExperimentConfig SmallConfig(const std::string& algorithm) {
  ExperimentConfig c = testing_support::SmallTrainingConfig(algorithm);
  c.train.validation.every_episodes = 2;
  c.train.validation.cases = 7;
  return c;
}

LeaderPoolPtr Pool(const ExperimentConfig& c) {
  return std::make_shared<const LeaderPool>(
      LoadLeaderPool(c.world.leader, ResolveDataDir(c), c.world.dynamics.tau, static_cast<std::uint64_t>(c.seed)));
}

/// A fixed smooth policy of the observation (no network): u = clip(0.1 (s_pc − 20) − 0.5 Δv).
void LinearPolicy(const float* obs, int count, float* actions, int dim) {
  for (int i = 0; i < count; ++i) {
    const float* o = obs + static_cast<std::ptrdiff_t>(i) * dim;
    const float dv = dim == 5 ? o[2] : o[1];
    actions[i] = std::clamp(0.1f * (o[0] - 20.0f) + 0.5f * dv, -3.0f, 3.0f);
  }
}

TEST(PolicyValidator, DriversAreTheTrainingPopulationsSpacing) {
  ExperimentConfig c = SmallConfig("rl");
  c.train.validation.cases = 0;
  c.world.drivers.count = 11;
  const PolicyValidator all(c, Pool(c));
  ASSERT_EQ(all.episodes(), 11);
  for (int i = 0; i < 11; ++i) EXPECT_NEAR(all.time_headways()[i], 0.5 + 0.25 * i, 1e-12);
  c.world.drivers.sample = false;
  c.world.idm.time_headway = 1.7;
  const PolicyValidator fixed(c, Pool(c));
  ASSERT_EQ(fixed.episodes(), 1);
  EXPECT_EQ(fixed.time_headways()[0], 1.7);
}

TEST(PolicyValidator, EqualsEachEpisodeRunAlone) {
  ExperimentConfig c = SmallConfig("rl");
  c.train.validation.transient_s = 4.0;  // steady from k0 = 8 of the 20 steps
  const LeaderPoolPtr pool = Pool(c);
  PolicyValidator validator(c, pool);
  const int dim = 5;
  const ValidationResult got =
      validator.Run([&](const float* o, int n, float* a) { LinearPolicy(o, n, a, dim); });

  // Reference: episode i alone in a one-env world on the same stream, summed by hand.
  double ret = 0, holistic = 0, cav = 0, steady = 0, steady_gap = 0;
  int collisions = 0;
  const int n = validator.episodes();
  for (int i = 0; i < n; ++i) {
    WorldOptions wo;
    wo.seed = static_cast<std::uint64_t>(c.train.validation.seed);
    wo.first_env_index = i;
    wo.terminate_on_collision = true;
    wo.auto_reset = false;  // the final positions stay readable
    VecWorld world(c.world, pool, wo);
    EnvResetOptions r;
    r.profile_index = i % pool->size();
    r.time_headway = validator.time_headways()[i];
    world.ResetEnv(0, r);
    StepBatch batch;
    // Steady state by hand: energy of steps k >= 8 over the distance from the positions at k = 8.
    double e_c = 0, e_h = 0, s_c8 = 0, s_h8 = 0, gaps = 0;
    int steady_steps = 0;
    for (int k = 0;; ++k) {
      std::vector<float> obs(dim);
      world.Observations(obs.data());
      float a = 0;
      LinearPolicy(obs.data(), 1, &a, dim);
      const double u = a;
      if (k == 8) {
        s_c8 = world.State(0).s_c;
        s_h8 = world.State(0).s_h;
      }
      world.Step(&u, &batch);
      if (k >= 8) {
        e_c += batch.info[0].power_c_W * c.world.dynamics.tau;
        e_h += batch.info[0].power_h_W * c.world.dynamics.tau;
        gaps += world.State(0).s_p - world.State(0).s_c;
        ++steady_steps;
      }
      if (!batch.finished.empty()) break;
    }
    ASSERT_EQ(steady_steps, 12);
    steady += e_c / (world.State(0).s_c - s_c8) + e_h / (world.State(0).s_h - s_h8);
    steady_gap += gaps / steady_steps;
    const EpisodeSummary& s = batch.finished[0];
    ret += s.return_total;
    holistic += s.holistic_kj_per_km;
    cav += s.kj_per_km_c;
    collisions += s.collisions;
  }
  EXPECT_NEAR(got.mean_return, ret / n, 1e-9 * std::abs(ret));
  EXPECT_NEAR(got.mean_holistic_kj_per_km, holistic / n, 1e-9 * std::abs(holistic));
  EXPECT_NEAR(got.mean_cav_kj_per_km, cav / n, 1e-9 * std::abs(cav));
  EXPECT_NEAR(got.mean_holistic_kj_per_km_steady, steady / n, 1e-9 * std::abs(steady));
  EXPECT_NEAR(got.mean_gap_pc_steady, steady_gap / n, 1e-9 * std::abs(steady_gap));
  EXPECT_EQ(got.collisions, collisions);
  EXPECT_EQ(got.score, got.mean_return);

  // Every call replays the same episodes.
  const ValidationResult again =
      validator.Run([&](const float* o, int m, float* a) { LinearPolicy(o, m, a, dim); });
  EXPECT_EQ(again.mean_return, got.mean_return);
}

TEST(PolicyValidator, CertifiedEpisodesNeverLeaveTheConstraintSet) {
  ExperimentConfig c = SmallConfig("rmpc_rl");
  c.world.episode_steps = 120;
  c.train.validation.metric = ValidationMetric::kHolisticKjPerKm;
  PolicyValidator validator(c, Pool(c));
  // Full throttle: every step needs the certifier to hold the gap.
  const ValidationResult r = validator.Run([](const float*, int n, float* a) { std::fill(a, a + n, 3.0f); });
  EXPECT_EQ(r.constraint_violations, 0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.score, -r.mean_holistic_kj_per_km);

  c.train.validation.metric = ValidationMetric::kHolisticKjPerKmSteady;
  c.train.validation.transient_s = 10.0;
  PolicyValidator steady(c, Pool(c));
  const ValidationResult rs = steady.Run([](const float*, int n, float* a) { std::fill(a, a + n, 3.0f); });
  EXPECT_EQ(rs.mean_holistic_kj_per_km, r.mean_holistic_kj_per_km);  // the same episodes
  EXPECT_TRUE(std::isfinite(rs.mean_holistic_kj_per_km_steady));
  EXPECT_EQ(rs.score, -rs.mean_holistic_kj_per_km_steady);
}

TrainerOptions Options(const fs::path& dir, bool resume = false) {
  return testing_support::QuietTrainerOptions(dir, resume);
}

TEST(TrainingValidation, LeavesTrainingUnchangedAndResumesExactly) {
  ExperimentConfig with = SmallConfig("rmpc_rl");
  with.train.validation.start_episode = 4;  // episode 2 is validated but cannot be the best
  with.train.validation.keep_policies = true;
  ExperimentConfig without = with;
  without.train.validation.every_episodes = 0;
  const fs::path a = testing_support::ScratchPath("val_without"), b = testing_support::ScratchPath("val_with"),
                 k = testing_support::ScratchPath("val_killed");
  std::string actor_without, actor_with;
  {
    Trainer t(without, Options(a));
    t.Run();
    actor_without = t.ActorParameterBytes();
  }
  TrainResult full;
  {
    Trainer t(with, Options(b));
    full = t.Run();
    actor_with = t.ActorParameterBytes();
  }
  EXPECT_TRUE(actor_with == actor_without);
  EXPECT_EQ(testing_support::MetricsWithoutTimings(b), testing_support::MetricsWithoutTimings(a));
  EXPECT_FALSE(fs::exists(a / "validation.csv"));
  const std::string log = testing_support::CsvWithoutLastColumns(b / "validation.csv", ValidationTracker::kTimingColumns);
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 3);  // header + episodes 2, 4, 6
  EXPECT_NE(log.find("\n2,"), std::string::npos);
  EXPECT_NE(log.find(",0\n4,"), std::string::npos) << "episode 2 is before start_episode: never the best\n" << log;
  ASSERT_GE(full.best_episode, 4);
  for (const char* name : {"ep-00000002.pt", "ep-00000004.pt", "ep-00000006.pt"}) {
    EXPECT_TRUE(fs::exists(b / "validated" / name)) << name;
  }

  // Killed after the second checkpoint, mid-episode, then resumed: same log, same best.
  {
    TrainSessionLimits limits;
    limits.abort_after_steps = 47;
    Trainer(with, Options(k)).Run(limits);
  }
  {
    Trainer t(ExperimentConfig{}, Options(k, true));
    const TrainResult r = t.Run();
    EXPECT_TRUE(t.ActorParameterBytes() == actor_with);
    EXPECT_EQ(r.best_episode, full.best_episode);
    EXPECT_EQ(r.best_score, full.best_score);
  }
  EXPECT_EQ(testing_support::CsvWithoutLastColumns(k / "validation.csv", ValidationTracker::kTimingColumns), log);

  // best_policy.pt, validated again, scores what the log recorded for its episode, and
  // `export --best` writes the same policy from the last checkpoint.
  const fs::path exported = k / "exported_best.pt";
  ExportPolicyFromRun(k, exported, /*best=*/true);
  PolicyValidator validator(with, Pool(with));
  for (const fs::path& p : {b / "best_policy.pt", k / "best_policy.pt", exported}) {
    TorchScriptPolicy policy(p.string());
    const ValidationResult r =
        validator.Run([&](const float* o, int n, float* act) { policy.Act(o, n, act); });
    EXPECT_NEAR(r.score, full.best_score, 1e-6 * std::abs(full.best_score)) << p;
  }
  EXPECT_THROW(ExportPolicyFromRun(a, a / "none.pt", /*best=*/true), std::runtime_error);
  for (const fs::path& d : {a, b, k}) fs::remove_all(d);
}

/// Column `name` of a CSV file written by the trainer, one value per row.
std::vector<double> CsvColumn(const fs::path& file, const std::string& name) {
  std::istringstream in(ReadFileBytes(file));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  int index = -1;
  for (int i = 0; std::getline(header, cell, ','); ++i) {
    if (cell == name) index = i;
  }
  EXPECT_GE(index, 0) << name;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (int i = 0; std::getline(row, cell, ','); ++i) {
      if (i == index) out.push_back(std::stod(cell));
    }
  }
  return out;
}

TEST(TrainingValidation, SteadyStateMetricAndGapBoundChooseTheBest) {
  ExperimentConfig c = SmallConfig("rmpc_rl");  // certified: no collision makes a validation ineligible
  // The run this test's premise was found on (its best return at a larger gap): the paper's
  // preview without the brake-savable row; what is tested is the selection, not the certifier.
  c.world.disturbance.predictor = PvPredictor::kNoisyTruth;
  c.mpc.brake_savable = false;
  c.train.validation.metric = ValidationMetric::kHolisticKjPerKmSteady;
  c.train.validation.transient_s = 2.0;  // k0 = 4 of 20 steps
  const fs::path a = testing_support::ScratchPath("val_steady"), b = testing_support::ScratchPath("val_gap_bound"),
                 z = testing_support::ScratchPath("val_gap_none");
  const TrainResult free = Trainer(c, Options(a)).Run();
  const fs::path log = a / "validation.csv";
  const std::vector<double> score = CsvColumn(log, "score"), episode = CsvColumn(log, "episode");
  const std::vector<double> steady = CsvColumn(log, "mean_holistic_kj_per_km_steady");
  const std::vector<double> gap = CsvColumn(log, "mean_gap_pc_steady"), ret = CsvColumn(log, "mean_return");
  ASSERT_EQ(score.size(), 3u);
  for (std::size_t i = 0; i < score.size(); ++i) EXPECT_EQ(score[i], -steady[i]);
  const auto argmax = [&](const std::vector<double>& v, double bound) {
    std::int64_t best = -1;
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (gap[i] <= bound && v[i] > top) {
        top = v[i];
        best = static_cast<std::int64_t>(episode[i]);
      }
    }
    return best;
  };
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(free.best_episode, argmax(score, inf));

  // The bound also guards the return metric. At the smallest logged mean gap (plus a relative
  // 1e-6: the CSV rounds) only that validation is eligible; training is unchanged by
  // validation, so these are the same three policies.
  const double bound = *std::min_element(gap.begin(), gap.end()) * (1.0 + 1e-6);
  ASSERT_NE(argmax(ret, bound), argmax(ret, inf)) << "this run's best return must be at a larger gap";
  ExperimentConfig bounded = c;
  bounded.train.validation.metric = ValidationMetric::kReturn;
  bounded.train.validation.max_mean_gap_pc = bound;
  EXPECT_EQ(Trainer(bounded, Options(b)).Run().best_episode, argmax(ret, bound));
  EXPECT_EQ(CsvColumn(b / "validation.csv", "mean_gap_pc_steady"), gap);

  // A bound below every gap: nothing is ever the best.
  bounded.train.validation.max_mean_gap_pc = 0.5 * bound;
  EXPECT_EQ(Trainer(bounded, Options(z)).Run().best_episode, -1);
  for (const double best : CsvColumn(z / "validation.csv", "best")) EXPECT_EQ(best, 0.0);
  for (const fs::path& d : {a, b, z}) fs::remove_all(d);
}

}  // namespace
}  // namespace ecodrive
