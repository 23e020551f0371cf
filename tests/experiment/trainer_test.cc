// The training loop: resume equals uninterrupted (bitwise), graceful stop, corrupt
// checkpoint fallback, both algorithms, scenario B, certified training never violates.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "lib/config/config_loader.h"
#include "lib/run/atomic_file.h"
#include "lib/run/checkpoint_store.h"
#include "lib/train/episode_record.h"
#include "lib/control/certified_controller.h"
#include "lib/control/policy_controller.h"
#include "lib/train/policy_export.h"
#include "lib/train/run_policy_export.h"
#include "lib/rl/td3_agent.h"
#include "lib/rl/torchscript_policy.h"
#include "tests/experiment/test_paths.h"
#include "lib/control/policy_settings.h"
#include "lib/train/trainer.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

fs::path TempRun(const std::string& name) { return testing_support::ScratchPath("trainer_" + name); }

ExperimentConfig SmallConfig(const std::string& algorithm, const std::string& scenario = "C") {
  return testing_support::SmallTrainingConfig(algorithm, scenario);
}

TrainerOptions Options(const fs::path& dir, bool resume = false) {
  return testing_support::QuietTrainerOptions(dir, resume);
}

std::string MetricsWithoutWallTime(const fs::path& run) { return testing_support::MetricsWithoutTimings(run); }

struct RunOutput {
  std::string actor;
  std::string metrics;
};

RunOutput Uninterrupted(const ExperimentConfig& c, const fs::path& dir) {
  Trainer t(c, Options(dir));
  const TrainResult r = t.Run();
  EXPECT_EQ(r.outcome, TrainResult::Outcome::kFinished);
  EXPECT_EQ(r.episodes_done, c.train.episodes);
  return {t.ActorParameterBytes(), MetricsWithoutWallTime(dir)};
}

/// Kills (abort: nothing written after the last checkpoint) after `steps`, then resumes.
RunOutput KilledAndResumed(const ExperimentConfig& c, const fs::path& dir, std::int64_t steps) {
  {
    TrainSessionLimits limits;
    limits.abort_after_steps = steps;
    Trainer t(c, Options(dir));
    EXPECT_EQ(t.Run(limits).outcome, TrainResult::Outcome::kAborted);
  }
  Trainer resumed(ExperimentConfig{}, Options(dir, /*resume=*/true));
  EXPECT_EQ(resumed.config().train.episodes, c.train.episodes);  // read from config.yaml
  EXPECT_EQ(resumed.Run().outcome, TrainResult::Outcome::kFinished);
  return {resumed.ActorParameterBytes(), MetricsWithoutWallTime(dir)};
}

/// The certified small run, uninterrupted, computed once for the resume tests.
class CertifiedResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = TempRun("reference");
    ref_ = Uninterrupted(SmallConfig("rmpc_rl"), dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  static RunOutput ref_;
};
fs::path CertifiedResume::dir_;
RunOutput CertifiedResume::ref_;

TEST_F(CertifiedResume, KilledAnywhereAndResumedEqualsUninterrupted) {
  const ExperimentConfig c = SmallConfig("rmpc_rl");
  const fs::path b = TempRun("kill");
  const RunOutput& ref = ref_;
  // 3 pairs of episodes x 20 steps = 60 vectorised steps: kill before the first checkpoint,
  // just after one, and mid-episode after two.
  for (std::int64_t steps : {7, 20, 47}) {
    fs::remove_all(b);
    const RunOutput got = KilledAndResumed(c, b, steps);
    EXPECT_TRUE(got.actor == ref.actor) << "actor parameters differ after a kill at step " << steps;
    EXPECT_EQ(got.metrics, ref.metrics) << "kill at step " << steps;
  }
  // Six rows, one per episode, with the header.
  EXPECT_EQ(std::count(ref.metrics.begin(), ref.metrics.end(), '\n'), 7);
  fs::remove_all(b);
}

// The reference ran with the defaults: the plain sequential loop, one update thread. With the
// overlap of learning and acting, and with two update threads, the run is
// bitwise the same; the overlap did happen (a run where it never triggers would prove nothing).
TEST_F(CertifiedResume, OverlappedLearningAndUpdateThreadsLeaveTheRunBitwiseUnchanged) {
  ASSERT_EQ(SmallConfig("rmpc_rl").td3.update_threads, 1);
  const fs::path b = TempRun("overlap");
  for (const auto& [overlap, threads] : {std::pair{true, 1}, std::pair{false, 2}, std::pair{true, 2}}) {
    fs::remove_all(b);
    ExperimentConfig c = SmallConfig("rmpc_rl");
    c.td3.update_threads = threads;
    TrainerOptions o = Options(b);
    o.overlap_learning = overlap;
    Trainer t(c, o);
    const TrainResult r = t.Run();
    EXPECT_EQ(r.outcome, TrainResult::Outcome::kFinished);
    if (overlap) {
      EXPECT_GT(r.overlapped_updates, r.updates / 4) << "the overlap never ran";
    } else {
      EXPECT_EQ(r.overlapped_updates, 0);
    }
    EXPECT_TRUE(t.ActorParameterBytes() == ref_.actor) << "overlap " << overlap << ", threads " << threads;
    EXPECT_EQ(MetricsWithoutWallTime(b), ref_.metrics) << "overlap " << overlap << ", threads " << threads;
  }
  fs::remove_all(b);
}

TEST_F(CertifiedResume, GracefulStopWritesACheckpointAndResumesExactly) {
  const ExperimentConfig c = SmallConfig("rmpc_rl");
  const fs::path b = TempRun("stop");
  const RunOutput& ref = ref_;
  {
    TrainSessionLimits limits;
    limits.stop_after_steps = 33;  // mid-episode: the checkpoint holds a running episode
    Trainer t(c, Options(b));
    const TrainResult r = t.Run(limits);
    EXPECT_EQ(r.outcome, TrainResult::Outcome::kStopped);
    EXPECT_EQ(r.ExitCode(), 0);  // programmatic stop; a SIGINT gives 130
    EXPECT_FALSE(r.last_checkpoint.empty());
  }
  Trainer resumed(ExperimentConfig{}, Options(b, true));
  EXPECT_EQ(resumed.episodes_done(), 2);
  resumed.Run();
  EXPECT_TRUE(resumed.ActorParameterBytes() == ref.actor);
  EXPECT_EQ(MetricsWithoutWallTime(b), ref.metrics);
  fs::remove_all(b);
}

TEST_F(CertifiedResume, CorruptNewestCheckpointFallsBackAndStillMatches) {
  const ExperimentConfig c = SmallConfig("rmpc_rl");
  const fs::path b = TempRun("corrupt");
  const RunOutput& ref = ref_;
  {
    TrainSessionLimits limits;
    limits.abort_after_steps = 45;  // checkpoints at 2 and 4 episodes exist
    Trainer(c, Options(b)).Run(limits);
  }
  const fs::path newest = b / "checkpoints" / "ckpt-00000004.bin";
  ASSERT_TRUE(fs::exists(newest));
  std::string bytes = ReadFileBytes(newest);
  bytes[bytes.size() / 2] ^= 0x04;
  WriteFileAtomically(newest, bytes);
  std::ostringstream messages;
  TrainerOptions o = Options(b, true);
  o.messages = &messages;
  Trainer resumed(ExperimentConfig{}, o);
  EXPECT_NE(messages.str().find("checkpoint ckpt-00000004.bin is corrupt (checksum mismatch); using ckpt-00000002.bin"),
            std::string::npos)
      << messages.str();
  EXPECT_EQ(resumed.episodes_done(), 2);
  resumed.Run();
  EXPECT_TRUE(resumed.ActorParameterBytes() == ref.actor);
  EXPECT_EQ(MetricsWithoutWallTime(b), ref.metrics);
  fs::remove_all(b);
}

TEST(Trainer, UnfilteredRlResumesExactlyToo) {
  ExperimentConfig c = SmallConfig("rl");
  const fs::path a = TempRun("rl_ref"), b = TempRun("rl_kill");
  const RunOutput ref = Uninterrupted(c, a);
  const RunOutput got = KilledAndResumed(c, b, 31);
  EXPECT_TRUE(got.actor == ref.actor);
  EXPECT_EQ(got.metrics, ref.metrics);
  fs::remove_all(a);
  fs::remove_all(b);
}

/// Column `name` of a metrics text (header + rows), as numbers.
std::vector<double> Column(const std::string& metrics, const std::string& name) {
  std::istringstream in(metrics);
  std::string line;
  std::getline(in, line);
  int index = -1, i = 0;
  std::istringstream header(line);
  for (std::string cell; std::getline(header, cell, ','); ++i) {
    if (cell == name) index = i;
  }
  EXPECT_GE(index, 0) << name;
  std::vector<double> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (int j = 0; j <= index; ++j) std::getline(row, cell, ',');
    out.push_back(std::stod(cell));
  }
  return out;
}

TEST(Trainer, CertifiedTrainingHasNoConstraintViolationOrCollision) {
  ExperimentConfig c = SmallConfig("rmpc_rl");
  c.train.episodes = 4;
  c.td3.exploration_initial = 3.0;  // wild actions: the certifier has to work
  const fs::path a = TempRun("safe");
  const RunOutput out = Uninterrupted(c, a);
  for (double v : Column(out.metrics, "constraint_violations")) EXPECT_EQ(v, 0.0);
  for (double v : Column(out.metrics, "collisions")) EXPECT_EQ(v, 0.0);
  for (double v : Column(out.metrics, "steps")) EXPECT_EQ(v, 20.0);
  // One TD3 update per stored transition once the buffer holds warmup_transitions.
  const auto steps = Column(out.metrics, "env_steps"), updates = Column(out.metrics, "updates");
  EXPECT_EQ(steps.back(), 4 * 20);
  EXPECT_EQ(updates.back(), steps.back() - (c.td3.warmup_transitions - 1));
  // Exploration std of the i-th started episode: initial * decay^i.
  const auto index = Column(out.metrics, "exploration_index"), sigma = Column(out.metrics, "exploration_std");
  for (std::size_t i = 0; i < index.size(); ++i) {
    EXPECT_NEAR(sigma[i], 3.0 * std::pow(0.9992, index[i]), 1e-9);
  }
  const auto corr = Column(out.metrics, "mean_abs_rl_correction");
  EXPECT_GT(*std::max_element(corr.begin(), corr.end()), 0.0) << "the certifier never changed an action";
  // Per episode: some step is above 0.1 m/s² whenever p95 is, and none is when the mean
  // exceeds 0.1 only if one does.
  const auto p95 = Column(out.metrics, "p95_abs_rl_correction"), frac = Column(out.metrics, "frac_rl_correction_above_0.1");
  ASSERT_EQ(p95.size(), corr.size());
  for (std::size_t i = 0; i < corr.size(); ++i) {
    EXPECT_GE(frac[i], 0.0);
    EXPECT_LE(frac[i], 1.0);
    if (p95[i] > 0.1) {
      EXPECT_GT(frac[i], 0.0);
    }
    if (frac[i] == 0.0) {
      EXPECT_LE(corr[i], 0.1);
    }
  }
  fs::remove_all(a);
}

TEST(Trainer, ScenarioBTrains) {
  ExperimentConfig c = SmallConfig("rmpc_rl", "B");
  c.train.episodes = 2;
  const fs::path a = TempRun("scenario_b");
  const RunOutput out = Uninterrupted(c, a);
  for (double v : Column(out.metrics, "r_h")) EXPECT_EQ(v, 0.0);
  fs::remove_all(a);
}

TEST(Trainer, BadInputFailsBeforeTheRunDirectoryIsCreated) {
  ExperimentConfig c = SmallConfig("rmpc_rl");
  c.world.leader.source = LeaderSource::kDriveCycle;
  c.world.leader.file = "drive_cycles/no_such_cycle.csv";
  const fs::path a = TempRun("bad");
  EXPECT_ANY_THROW(Trainer(c, Options(a)));
  EXPECT_FALSE(fs::exists(a));
  // Resuming something that is not a run.
  EXPECT_THROW(Trainer(SmallConfig("rl"), Options(a, true)), std::runtime_error);
  // A new run never overwrites an existing one.
  const ExperimentConfig ok = SmallConfig("rl");
  fs::create_directories(a);
  WriteFileAtomically(a / "something", "x");
  EXPECT_THROW(Trainer(ok, Options(a)), std::runtime_error);
  fs::remove_all(a);
}

/// Whether the agent stored in checkpoint file `ckpt` has finite networks.
bool CheckpointAgentFinite(const ExperimentConfig& c, const fs::path& ckpt) {
  const ParsedCheckpoint parsed = ParseCheckpoint(ReadFileBytes(ckpt));
  EXPECT_EQ(parsed.status, CheckpointStatus::kOk) << ckpt;
  Td3Agent agent(c.td3, 5, 1);
  std::istringstream in(parsed.checkpoint.Get("agent"));
  agent.Load(in);
  return agent.ParametersFinite();
}

// D3: huge learning rates make TD3 diverge; the run stops with kDiverged (exit code 3), keeps
// its finite checkpoints, writes no diverged one and exports no policy.
TEST(Trainer, DivergedTrainingStopsAndNeverWritesTheDivergedState) {
  for (const char* algorithm : {"rmpc_rl", "rl"}) {
    ExperimentConfig c = SmallConfig(algorithm);
    c.td3.actor_lr = 1e30;
    c.td3.critic_lr = 1e30;
    c.td3.warmup_transitions = 100;  // first update after >= 5 episodes: checkpoints exist
    c.train.episodes = 60;           // rl episodes end at a collision: enough to reach it
    c.train.validation.every_episodes = 1;
    const fs::path run = TempRun(std::string("diverged_") + algorithm);
    TrainerOptions o = Options(run);
    o.export_policy = true;
    TrainResult r;
    {
      Trainer t(c, o);
      r = t.Run();
    }
    EXPECT_EQ(r.outcome, TrainResult::Outcome::kDiverged) << algorithm;
    EXPECT_EQ(r.ExitCode(), TrainResult::kDivergedExitCode);
    EXPECT_NE(r.divergence.find("td3.actor_lr"), std::string::npos) << r.divergence;
    EXPECT_LT(r.episodes_done, c.train.episodes);
    EXPECT_FALSE(fs::exists(run / "policy.pt"));
    std::vector<fs::path> checkpoints;
    for (const auto& e : fs::directory_iterator(run / "checkpoints")) checkpoints.push_back(e.path());
    ASSERT_FALSE(checkpoints.empty()) << algorithm;
    for (const fs::path& ckpt : checkpoints) EXPECT_TRUE(CheckpointAgentFinite(c, ckpt)) << ckpt;
    // Every best validated policy came from a finite agent (validated before any update).
    if (fs::exists(run / "best_policy.pt")) {
      EXPECT_NO_THROW(TorchScriptPolicy((run / "best_policy.pt").string()));
    }
    // Resuming restores the newest finite checkpoint and diverges again, the same way.
    Trainer resumed(ExperimentConfig{}, Options(run, /*resume=*/true));
    EXPECT_GE(resumed.episodes_done(), 4);
    const TrainResult again = resumed.Run();
    EXPECT_EQ(again.outcome, TrainResult::Outcome::kDiverged);
    EXPECT_EQ(again.divergence, r.divergence);
    fs::remove_all(run);
  }
}

// D6: a resume on changed data (a drive cycle's speeds halved) is refused unless asked for.
TEST(Trainer, ResumeOnChangedLeaderDataIsRefusedUnlessAllowed) {
  const fs::path run = TempRun("data_changed"), data = TempRun("data_dir");
  fs::create_directories(data / "drive_cycles");
  auto write_cycle = [&](double scale) {
    std::string csv = "time_s,speed_mps\n";
    for (int t = 0; t <= 60; ++t) csv += std::to_string(t) + "," + std::to_string(scale * (8.0 + 0.1 * t)) + "\n";
    WriteFileAtomically(data / "drive_cycles" / "cycle.csv", csv);
  };
  write_cycle(1.0);
  ExperimentConfig c = SmallConfig("rmpc_rl");
  c.data_dir = data.string();
  c.world.leader.source = LeaderSource::kDriveCycle;
  c.world.leader.file = "drive_cycles/cycle.csv";
  {
    TrainSessionLimits limits;
    limits.abort_after_steps = 45;  // checkpoints at 2 and 4 episodes
    Trainer(c, Options(run)).Run(limits);
  }
  ExperimentConfig resume_with;  // only data_dir is taken on resume
  resume_with.data_dir = data.string();
  write_cycle(0.5);
  try {
    Trainer resumed(resume_with, Options(run, /*resume=*/true));
    FAIL() << "resumed on changed data";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("leader data changed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--allow-changed-data"), std::string::npos) << msg;
  }
  TrainerOptions allowed = Options(run, /*resume=*/true);
  allowed.allow_changed_data = true;
  EXPECT_EQ(Trainer(resume_with, allowed).Run().outcome, TrainResult::Outcome::kFinished);
  // The original data resume without any flag.
  fs::remove_all(run);
  write_cycle(1.0);
  {
    TrainSessionLimits limits;
    limits.abort_after_steps = 45;
    Trainer(c, Options(run)).Run(limits);
  }
  EXPECT_EQ(Trainer(resume_with, Options(run, true)).Run().outcome, TrainResult::Outcome::kFinished);
  fs::remove_all(run);
  fs::remove_all(data);
}

// D3: a non-finite policy cannot be exported or loaded (evaluate, simulate).
TEST(Trainer, NonFinitePoliciesAreNeitherExportedNorLoaded) {
  ExperimentConfig c = SmallConfig("rmpc_rl");
  const fs::path dir = TempRun("nan_policy");
  fs::create_directories(dir);
  Td3Agent agent(c.td3, 5, 3);
  ExportTrainedPolicy(agent, c, dir / "finite.pt");
  EXPECT_NO_THROW(TorchScriptPolicy((dir / "finite.pt").string()));
  std::vector<float> nan_actor = agent.ActorParameters();
  nan_actor[nan_actor.size() / 2] = std::nanf("");
  EXPECT_THROW(ExportTrainedPolicy(agent, nan_actor, c, dir / "nan.pt"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "nan.pt"));
  // A file written by another tool (here: the module builder, bypassing the export check).
  {
    torch::NoGradGuard no_grad;
    Actor copy(agent.actor()->obs_dim(), agent.actor()->hidden(), agent.actor()->action_max());
    copy->parameters()[0].fill_(std::numeric_limits<float>::infinity());
    ExportPolicy(copy, agent.normalizer(), MakePolicyMetadata(5, "rmpc_rl", "x"), (dir / "inf.pt").string());
  }
  try {
    TorchScriptPolicy((dir / "inf.pt").string());
    FAIL() << "loaded a policy with infinite weights";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite weights"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Trainer, ExportedPolicyActsLikeTheCheckpointedActor) {
  ExperimentConfig c = SmallConfig("rmpc_rl");
  c.train.episodes = 2;
  const fs::path run = TempRun("export");
  TrainerOptions o = Options(run);
  o.export_policy = true;
  Trainer(c, o).Run();
  ASSERT_TRUE(fs::exists(run / "policy.pt"));
  const fs::path ckpt = run / "checkpoints" / "ckpt-00000002.bin";
  const fs::path from_run = run / "from_run.pt", from_ckpt = run / "from_ckpt.pt";
  EXPECT_EQ(ExportPolicyFromRun(run, from_run), ckpt);
  EXPECT_EQ(ExportPolicyFromRun(ckpt, from_ckpt), ckpt);

  // Reference: an agent restored from the checkpoint's own bytes.
  const ParsedCheckpoint parsed = ParseCheckpoint(ReadFileBytes(ckpt));
  ASSERT_EQ(parsed.status, CheckpointStatus::kOk);
  Td3Agent agent(c.td3, 5, 999);
  std::istringstream in(parsed.checkpoint.Get("agent"));
  agent.Load(in);
  std::vector<float> states;
  for (int i = 0; i < 32; ++i) {
    for (float v : {5.0f + i, 30.0f - 0.5f * i, -3.0f + 0.2f * i, 2.0f + 0.5f * i, 15.0f - 0.3f * i}) states.push_back(v);
  }
  std::vector<float> want(32), got(32);
  agent.Act(states.data(), 32, want.data());
  for (const fs::path& p : {run / "policy.pt", from_run, from_ckpt}) {
    TorchScriptPolicy policy(p.string());
    EXPECT_EQ(policy.metadata().algorithm, "rmpc_rl");
    policy.Act(states.data(), 32, got.data());
    for (int i = 0; i < 32; ++i) EXPECT_NEAR(got[i], want[i], 1e-6) << p << " row " << i;
    // Beside each policy, the settings it was trained with (issue 24 item 3).
    const PolicySettings trained = ReadPolicySettings(PolicySettingsPath(p.string()));
    const PolicySettings expected = PolicySettingsOf(c, ChoiceText(c.world.disturbance.predictor));
    ASSERT_EQ(trained.size(), expected.size()) << p;
    for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(trained[i].value, expected[i].value) << expected[i].key;
  }

  // The simulate controllers built on it.
  LeaderPool pool;
  pool.profiles.push_back(LeaderProfile::FromSpeeds(0, "test", 0.5, std::vector<double>(100, 10.0)));
  WorldOptions wo;
  VecWorld world(c.world, std::make_shared<const LeaderPool>(pool), wo);
  std::vector<double> obs(5), ap(static_cast<std::size_t>(c.mpc.horizon), 0.0);
  world.Observation(0, obs.data());
  ControllerInput input;
  input.world = &world;
  input.observation = obs.data();
  input.observation_dim = 5;
  input.x = world.CarFollowingState(0);
  input.a_p_prediction = ap.data();
  input.horizon = c.mpc.horizon;
  const KeepUpGuard no_guard(KeepUpGuardConfig(), c.mpc.u_max);
  PolicyController rl(from_run.string(), 5, no_guard);
  const ControllerOutput a = rl.Act(input);
  EXPECT_EQ(a.u, a.u_rl);
  CertifiedController certified("certified_policy", std::make_unique<PolicyController>(from_run.string(), 5, no_guard),
                                std::make_shared<const TubeMpc>(c.mpc, c.world.dynamics));
  const ControllerOutput b = certified.Act(input);
  EXPECT_EQ(b.u_rl, a.u_rl);
  EXPECT_GE(b.u, c.mpc.u_min);
  EXPECT_LE(b.u, c.mpc.u_max);
  EXPECT_EQ(b.status, CertificationStatus::kCertified);
  EXPECT_THROW(PolicyController(from_run.string(), 3, no_guard), std::runtime_error);

  // A damaged checkpoint is refused with its status.
  std::string bytes = ReadFileBytes(ckpt);
  bytes[bytes.size() / 2] ^= 1;
  WriteFileAtomically(ckpt, bytes);
  EXPECT_THROW(ExportPolicyFromRun(ckpt, run / "x.pt"), std::runtime_error);
  // D16: a YAML file given as the source is named as such (it said "cannot resume <checkout>").
  try {
    ExportPolicyFromRun(run / "config.yaml", run / "y.pt");
    ADD_FAILURE() << "exported from a YAML file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("neither a run directory nor a checkpoint"), std::string::npos) << e.what();
  }
  fs::remove_all(run);
}

}  // namespace
}  // namespace ecodrive
