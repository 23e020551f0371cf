#include "lib/control/controller_registry.h"
#include "lib/train/trainer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lib/config/config_error.h"
#include "lib/config/config_loader.h"
#include "lib/run/checkpoint_store.h"
#include "lib/train/out_of_memory.h"
#include "lib/train/episode_record.h"
#include "lib/train/fallback_event.h"
#include "lib/run/metrics_log.h"
#include "lib/train/policy_export.h"
#include "lib/run/progress_reporter.h"
#include "lib/run/run_directory.h"
#include "lib/run/stop_signal.h"
#include "lib/train/training_checkpoint.h"
#include "lib/train/training_counters.h"
#include "lib/train/validation_tracker.h"
#include "lib/loop/closed_loop_step.h"
#include "lib/rl/math_threads.h"
#include "lib/rl/side_thread.h"
#include "lib/rl/td3_agent.h"
#include "lib/world/leader_loaders.h"
#include "lib/world/random.h"
#include "lib/world/vec_world.h"

namespace ecodrive {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/// Index of the last env running an episode (−1: none).
int LastActive(const std::vector<std::uint8_t>& active) {
  for (int e = static_cast<int>(active.size()); e-- > 0;) {
    if (active[e]) return e;
  }
  return -1;
}

// Independent streams of one run, all derived from config.seed (world envs use
// StreamSeed(seed, env) inside VecWorld; these indices are far from any env index).
constexpr std::uint64_t kAgentStream = 1000001;
constexpr std::uint64_t kTrainerStream = 1000002;

}  // namespace

int TrainResult::ExitCode() const {
  if (outcome == Outcome::kStopped && stop_signal > 0) return 128 + stop_signal;
  if (outcome == Outcome::kDiverged) return kDivergedExitCode;
  return 0;
}

/// The loop's counters (TrainingCounters, checkpointed) and the parts it drives.
struct Trainer::State : TrainingCounters {
  ExperimentConfig config;
  TrainerOptions options;
  TrainSessionLimits limits;  // of the session that Run is in
  std::optional<RunDirectory> run;
  std::unique_ptr<CheckpointStore> store;
  std::unique_ptr<MetricsLog> metrics;
  std::unique_ptr<MetricsLog> events;  // fallbacks.csv: every fallback or violating step
  std::uint64_t config_hash = 0;

  LeaderPoolPtr pool;
  std::unique_ptr<VecWorld> world;
  std::unique_ptr<Td3Agent> agent;
  std::unique_ptr<ClosedLoopStep> loop;  // certify (rmpc_rl) → step → tally
  std::unique_ptr<ValidationTracker> validation;  // train.validation (nullptr: off)

  int E = 1, obs_dim = 5;
  bool certify = true, store_safe_action = false;
  double action_max = 3.0;

  double wall_offset = 0.0;  // the run's wall time before this session

  // Buffers reused by every step (no allocation in the loop).
  std::vector<float> obs, actions_f, next_obs_f;
  std::vector<double> u_rl;
  Clock::time_point session_start;
  /// Set when a loss, a parameter or an action became non-finite (what and where): the run
  /// stops and never writes that state.
  std::string divergence;

  void Build();
  void StartFresh();
  void Restore(const Checkpoint& checkpoint);
  TrainingParts Parts();
  std::string WriteCheckpoint(TrainTimeSplit* time);
  void StartEpisode(int env);
  void FinishEpisode(int env, const EpisodeSummary& summary);
  double WallTime() const { return wall_offset + Seconds(session_start, Clock::now()); }
  void Note(const std::string& text) const {
    if (options.messages) *options.messages << "ecodrive train: " << text << "\n";
  }
  void Diverged(const std::string& what) {
    if (divergence.empty()) divergence = what + " after " + std::to_string(updates) + " updates (" +
                                         std::to_string(episodes_done) + " episodes done)";
  }
  /// Adds one update's losses to the run sums (a non-finite one marks the divergence).
  void CountUpdate(const std::vector<MetricRecord>& records);

  // Overlapped learning (TrainerOptions::overlap_learning): the last update of a step, when it
  // is a critic-only update (it leaves the actor as it is), runs on `learner` while the next
  // step acts, certifies and steps the world; JoinUpdate before anything else reads the agent.
  struct PendingUpdate {
    State* s;
    std::vector<MetricRecord> metrics;
    void operator()() { metrics = s->agent->Update(); }
  };
  PendingUpdate pending{this, {}};
  bool update_pending = false;
  void JoinUpdate() {
    if (!update_pending) return;
    update_pending = false;
    learner->Join();
    CountUpdate(pending.metrics);
  }
  std::unique_ptr<SideThread> learner;  // last member: joined before the agent is destroyed
};

void Trainer::State::CountUpdate(const std::vector<MetricRecord>& records) {
  for (const MetricRecord& m : records) {
    if (!std::isfinite(m.value)) Diverged("TD3 " + m.name + " is " + std::to_string(m.value));
    if (m.name == "critic_loss") {
      critic_sum += m.value;
      ++critic_n;
    } else if (m.name == "actor_loss") {
      actor_sum += m.value;
      ++actor_n;
    } else if (m.name == "q_mean") {
      q_sum += m.value;
    }
  }
  ++updates;
}

namespace {

// What the agent's allocation is sized by, with estimates: the replay buffer stores
// (obs, next_obs, action, reward, done) as floats; each network is held with its target,
// gradients and two Adam moments (5 copies of the float parameters).
std::string AgentSizes(const Td3Config& c, int obs_dim) {
  const double replay = static_cast<double>(c.replay_capacity) * (2.0 * obs_dim + 3.0) * sizeof(float);
  double parameters = 0.0;
  for (const int critic_input : {obs_dim, obs_dim + 1}) {  // actor, then each of the twin critics
    double in = critic_input, layer_sum = 0.0;
    for (const int h : c.hidden) {
      layer_sum += (in + 1.0) * h;
      in = h;
    }
    layer_sum += in + 1.0;
    parameters += critic_input == obs_dim ? layer_sum : 2.0 * layer_sum;
  }
  std::string hidden;
  for (const int h : c.hidden) hidden += (hidden.empty() ? "" : ", ") + std::to_string(h);
  return "replay buffer td3.replay_capacity = " + std::to_string(c.replay_capacity) + ", ~" + GiB(replay) +
         "; networks td3.hidden = [" + hidden + "], ~" + GiB(5.0 * sizeof(float) * parameters);
}

}  // namespace

void Trainer::State::Build() {
  const auto& tc = config.train;
  if (config.world.scenario == WorldScenario::kA) {
    throw ConfigError("world.scenario: training needs a CAV; expected B or C, got A");
  }
  E = tc.num_envs;
  certify = FindController(ChoiceText(tc.algorithm)).certified;
  store_safe_action = tc.stored_action == StoredAction::kUs;
  action_max = config.td3.action_max;
  pool = std::make_shared<const LeaderPool>(LoadLeaderPool(config.world.leader, ResolveDataDir(config),
                                                           config.world.dynamics.tau,
                                                           static_cast<std::uint64_t>(config.seed)));
  WorldOptions wo;
  wo.num_envs = E;
  wo.seed = static_cast<std::uint64_t>(config.seed);
  wo.terminate_on_collision = !certify;  // unfiltered RL: a collision ends the episode
  wo.auto_reset = true;
  const std::string envs = "train.num_envs = " + std::to_string(E);
  world = AllocatingFor("the worlds", envs, [&] { return std::make_unique<VecWorld>(config.world, pool, wo); });
  obs_dim = world->observation_dim();
  agent = AllocatingFor("the TD3 agent", AgentSizes(config.td3, obs_dim), [&] {
    return std::make_unique<Td3Agent>(config.td3, obs_dim, StreamSeed(static_cast<std::uint64_t>(config.seed), kAgentStream));
  });
  loop = AllocatingFor(certify ? "the certifiers" : "the closed loop",
                       envs + ", mpc.horizon = " + std::to_string(config.mpc.horizon),
                       [&] { return std::make_unique<ClosedLoopStep>(config, E, certify); });
  rng.seed(StreamSeed(static_cast<std::uint64_t>(config.seed), kTrainerStream));

  obs.assign(static_cast<std::size_t>(E) * obs_dim, 0.0f);
  next_obs_f.assign(static_cast<std::size_t>(E) * obs_dim, 0.0f);
  actions_f.assign(E, 0.0f);
  u_rl.assign(E, 0.0);
  active.assign(E, 0);
  exploration_index.assign(E, 0);
  acc.assign(E, EnvAccumulator{});
  tallies.assign(E, StepTally{});
}

void Trainer::State::StartEpisode(int env) {
  const auto e = static_cast<std::size_t>(env);
  if (episodes_started >= config.train.episodes) {
    active[e] = 0;
    return;
  }
  active[e] = 1;
  exploration_index[e] = episodes_started++;
  acc[e] = EnvAccumulator{};
  tallies[e] = StepTally{};
  acc[e].critic_sum0 = critic_sum;
  acc[e].critic_n0 = critic_n;
  acc[e].actor_sum0 = actor_sum;
  acc[e].actor_n0 = actor_n;
  acc[e].q_sum0 = q_sum;
}

void Trainer::State::StartFresh() {
  for (int e = 0; e < E; ++e) StartEpisode(e);
  metrics->Start();
  events->Start();
  if (validation) validation->Start();
}

void Trainer::State::FinishEpisode(int env, const EpisodeSummary& s) {
  const auto e = static_cast<std::size_t>(env);
  const EnvAccumulator& a = acc[e];
  const StepTally& t = tallies[e];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EpisodeRecord r;
  r.episode = episodes_done;
  r.env = env;
  r.exploration_index = exploration_index[e];
  r.exploration_std = agent->ExplorationStd(static_cast<int>(exploration_index[e]));
  r.env_steps = transitions;
  r.steps = s.steps;
  r.driver_T = s.time_headway;
  r.return_total = s.return_total;
  r.r_c = a.r_c;
  r.r_h = a.r_h;
  r.r_t = a.r_t;
  r.r_s = a.r_s;
  r.cav_kj_per_km = s.kj_per_km_c;
  r.hdv_kj_per_km = s.kj_per_km_h;
  r.holistic_kj_per_km = s.holistic_kj_per_km;
  r.min_gap_pc = s.min_gap_pc;
  r.collisions = s.collisions;
  r.collisions_ch = s.collisions_ch;
  r.constraint_violations = t.violation_steps;
  r.fallbacks = t.fallbacks;
  r.tube_flags = t.tube_flags;
  r.preview_flags = t.preview_flags;
  const InterventionStats iv = t.Interventions();
  r.mean_abs_rl_correction = iv.mean;
  r.p95_abs_rl_correction = iv.p95;
  r.frac_rl_correction_above = iv.frac_above;
  r.cert_ms_mean = t.certify_ms_mean();
  r.cert_ms_max = t.certify_ms_max;
  const std::int64_t cn = critic_n - a.critic_n0, an = actor_n - a.actor_n0;
  r.critic_loss = cn > 0 ? (critic_sum - a.critic_sum0) / static_cast<double>(cn) : nan;
  r.q_mean = cn > 0 ? (q_sum - a.q_sum0) / static_cast<double>(cn) : nan;
  r.actor_loss = an > 0 ? (actor_sum - a.actor_sum0) / static_cast<double>(an) : nan;
  r.updates = updates;
  r.T_hat_abs_error = s.mean_abs_T_error;
  r.final_T_hat = s.final_T_hat;
  r.wall_time_s = WallTime();
  metrics->Append(r.Values());
  ++episodes_done;
}

TrainingParts Trainer::State::Parts() {
  return {agent.get(), world.get(), loop.get(), validation.get(), metrics.get(), events.get(),
          this, pool.get(), E};
}

void Trainer::State::Restore(const Checkpoint& c) {
  wall_offset = RestoreTraining(c, Parts(), {options.run_dir, ResolveDataDir(config), options.allow_changed_data});
}

std::string Trainer::State::WriteCheckpoint(TrainTimeSplit* time) {
  if (!limits.write_checkpoints) return {};
  // Never replace finite checkpoints by a diverged state (the store prunes the oldest).
  if (!agent->ParametersFinite()) {
    Diverged("a network parameter is not finite");
    return {};
  }
  const auto t0 = Clock::now();
  last_checkpoint_episodes = episodes_done;
  // A checkpoint holds a copy of the agent, its replay buffer included.
  const auto path = AllocatingFor("a checkpoint (it holds the agent)", AgentSizes(config.td3, obs_dim),
                                  [&] { return store->Write(SnapshotTraining(Parts(), config_hash, WallTime())); });
  if (time) time->checkpoint += Seconds(t0, Clock::now());
  return path.string();
}

Trainer::Trainer(const ExperimentConfig& config, const TrainerOptions& options)
    : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.options = options;
  // Single-threaded math (process-wide): batch-16 tensors gain nothing from more threads, and
  // one thread keeps every reduction in a fixed order (bitwise reproducible runs).
  LimitMathThreads(1);
  if (options.run_dir.empty()) throw std::runtime_error("no run directory given (--out RUN_DIR)");
  if (options.resume) {
    s.run = RunDirectory::Open(options.run_dir, RunDirectory::Access::kTrain);
    s.config = s.run->LoadConfig();
    if (!config.data_dir.empty() && config.data_dir != s.config.data_dir) s.config.data_dir = config.data_dir;
  } else {
    s.config = config;
  }
  // Everything that can fail on bad input (data files, sets of the MPC) is built before the
  // run directory is touched, so a bad config leaves no half-created run behind.
  s.Build();
  if (options.overlap_learning) s.learner = std::make_unique<SideThread>();
  if (!options.resume) s.run = RunDirectory::Create(options.run_dir, s.config);
  s.config_hash = s.run->ConfigFileHash();
  s.store = std::make_unique<CheckpointStore>(s.run->checkpoints_dir(), s.config.train.checkpoint.keep);
  s.metrics = std::make_unique<MetricsLog>(s.run->metrics_path(), EpisodeRecord::Columns());
  s.events = std::make_unique<MetricsLog>(s.run->root() / "fallbacks.csv", FallbackEvent::Columns());
  if (s.config.train.validation.enabled()) {
    const ValidationConfig& vc = s.config.train.validation;
    LeaderPoolPtr pool = s.pool;
    if (vc.own_leader)
      pool = std::make_shared<const LeaderPool>(LoadLeaderPool(vc.leader, ResolveDataDir(s.config), s.config.world.dynamics.tau,
                                                               static_cast<std::uint64_t>(s.config.seed)));
    s.validation = std::make_unique<ValidationTracker>(s.config, pool, s.run->root());
  }
  if (!options.resume) {
    s.StartFresh();
    return;
  }
  auto loaded = s.store->LoadNewestValid(s.config_hash);
  for (const auto& m : loaded.messages) s.Note(m);
  if (!loaded.checkpoint) {
    s.Note("no valid checkpoint in " + options.run_dir.string() + "; starting the run from the beginning");
    s.StartFresh();
    return;
  }
  s.Restore(*loaded.checkpoint);
  s.store->RemoveNewerThan(loaded.checkpoint->episode);
  s.Note("resuming " + options.run_dir.string() + " from " + loaded.path.filename().string() + " (" +
         std::to_string(s.episodes_done) + " of " + std::to_string(s.config.train.episodes) + " episodes done)");
}

Trainer::~Trainer() = default;

const ExperimentConfig& Trainer::config() const { return s_->config; }
std::int64_t Trainer::episodes_done() const { return s_->episodes_done; }

std::string Trainer::ActorParameterBytes() const {
  const std::vector<float> p = s_->agent->ActorParameters();
  return std::string(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(float));
}

void Trainer::ExportPolicy(const std::filesystem::path& path) const {
  ExportTrainedPolicy(*s_->agent, s_->config, path);
}

TrainResult Trainer::Run(const TrainSessionLimits& limits) {
  State& s = *s_;
  s.limits = limits;
  TrainResult result;
  s.session_start = Clock::now();
  const auto& td3 = s.config.td3;
  const std::int64_t total = s.config.train.episodes;
  std::optional<ProgressReporter> progress;
  if (s.options.progress) {
    progress.emplace(total, *s.options.progress, s.options.live_progress, s.options.progress_interval_s);
    progress->Update(s.episodes_done, s.transitions, "");
  }
  std::string summary;
  auto finish_result = [&](TrainResult::Outcome outcome) {
    s.JoinUpdate();
    result.outcome = outcome;
    result.episodes_done = s.episodes_done;
    result.transitions = s.transitions;
    result.updates = s.updates;
    result.time.total = Seconds(s.session_start, Clock::now());
    if (s.validation && s.validation->has_best()) {
      result.best_episode = s.validation->best_episode();
      result.best_score = s.validation->best_score();
    }
    const bool ended_early = outcome == TrainResult::Outcome::kAborted || outcome == TrainResult::Outcome::kDiverged;
    if (progress && !ended_early) progress->Finish(s.episodes_done, s.transitions, summary);
    return result;
  };
  // The state is not finite: stop without writing it. Checkpoints hold finite states only.
  auto diverged = [&] {
    s.JoinUpdate();
    result.divergence = "training diverged: " + s.divergence + ". Nothing of the diverged state was written";
    if (s.last_checkpoint_episodes > 0) {
      result.divergence += "; the newest checkpoint (" + std::to_string(s.last_checkpoint_episodes) +
                           " episodes) is finite";
    }
    std::ostringstream hint;
    hint << ". Lower td3.actor_lr / td3.critic_lr (now " << td3.actor_lr << " / " << td3.critic_lr
         << ") or check the reward scale (world.reward)";
    result.divergence += hint.str();
    return finish_result(TrainResult::Outcome::kDiverged);
  };

  while (s.episodes_done < total) {
    if (limits.abort_after_steps >= 0 && result.session_steps >= limits.abort_after_steps) {
      return finish_result(TrainResult::Outcome::kAborted);
    }
    if (limits.max_steps >= 0 && result.session_steps >= limits.max_steps) {
      return finish_result(TrainResult::Outcome::kStopped);
    }
    if (StopRequested() || (limits.stop_after_steps >= 0 && result.session_steps >= limits.stop_after_steps)) {
      result.stop_signal = StopSignalNumber();
      s.JoinUpdate();
      result.last_checkpoint = s.WriteCheckpoint(&result.time);
      if (!s.divergence.empty()) return diverged();
      s.Note("stopped by request; checkpoint " + result.last_checkpoint + " (resume with --resume)");
      return finish_result(TrainResult::Outcome::kStopped);
    }

    // 1. Act: deterministic actor on all envs, exploration noise on the active ones.
    auto t0 = Clock::now();
    s.world->Observations(s.obs.data());
    s.agent->Act(s.obs.data(), s.E, s.actions_f.data());
    for (int e = 0; e < s.E; ++e) {
      if (!std::isfinite(s.actions_f[e])) {
        s.Diverged("the actor's action for env " + std::to_string(e) + " is " + std::to_string(s.actions_f[e]));
        return diverged();
      }
    }
    for (int e = 0; e < s.E; ++e) {
      if (!s.active[e]) {
        s.u_rl[e] = 0.0;
        continue;
      }
      const double sigma = s.agent->ExplorationStd(static_cast<int>(s.exploration_index[e]));
      const double noisy = static_cast<double>(s.actions_f[e]) + sigma * StandardNormal(s.rng);
      s.actions_f[e] = static_cast<float>(std::clamp(noisy, -s.action_max, s.action_max));
      s.u_rl[e] = s.actions_f[e];
    }
    auto t1 = Clock::now();
    result.time.act += Seconds(t0, t1);

    // 2.-3. Certify, step the world, tally each active env's step.
    s.loop->Step(*s.world, s.u_rl.data(), s.active.data(), InactiveLanes::kStepWithZero, s.tallies.data());
    ++s.vec_steps;
    ++result.session_steps;
    const StepBatch& batch = s.loop->batch();
    for (int e = 0; e < s.E; ++e) {
      if (!s.active[e]) continue;
      const StepInfo& info = batch.info[e];
      EnvAccumulator& a = s.acc[e];
      a.r_c += info.terms.r_c;
      a.r_h += info.terms.r_h;
      a.r_t += info.terms.r_t;
      a.r_s += info.terms.r_s;
      const StepRecord& step = s.loop->record(e);
      const bool violation = step.Violation();
      if (!IsFallback(step.status) && !violation) continue;
      FallbackEvent event;  // fallbacks.csv: every fallback or violating step
      event.exploration_index = s.exploration_index[e];
      event.env = e;
      event.k = info.k;
      if (s.loop->certifies()) event.certification = s.loop->certified(e);
      event.x = info.x_before;
      event.u_rl = step.u_L;
      event.u_safe = step.u_s;
      event.x_next = info.x_after;
      event.violation = violation;
      event.tube_flag = step.TubeFlag();
      s.events->Append(event.Values());
    }
    for (std::size_t i = 0; i < batch.next_observation.size(); ++i) {
      s.next_obs_f[i] = static_cast<float>(batch.next_observation[i]);
    }
    auto t3 = Clock::now();
    result.time.certify += s.loop->certify_seconds();
    result.time.world += Seconds(t1, t3) - s.loop->certify_seconds();

    // 4. Store and learn: one update per stored transition (after warmup).
    s.JoinUpdate();
    if (!s.divergence.empty()) return diverged();  // the overlapped update: nothing stored since
    const int last_active = LastActive(s.active);
    for (int e = 0; e < s.E; ++e) {
      if (!s.active[e]) continue;
      const StepInfo& info = batch.info[e];
      const float stored = s.store_safe_action ? static_cast<float>(s.loop->u_s()[e]) : s.actions_f[e];
      s.agent->Observe(&s.obs[static_cast<std::size_t>(e) * s.obs_dim], stored, static_cast<float>(info.reward),
                       &s.next_obs_f[static_cast<std::size_t>(e) * s.obs_dim], info.terminal);
      ++s.transitions;
      ++result.session_transitions;
      if (!s.agent->CanUpdate()) continue;
      for (int u = 0; u < td3.updates_per_transition; ++u) {
        // The step's last update may overlap the next step when the actor stays as it is and
        // no episode ends (whose metrics row, validation or checkpoint would read the update).
        if (s.learner && e == last_active && u + 1 == td3.updates_per_transition && batch.finished.empty() &&
            !s.agent->NextUpdateIsPolicyUpdate() && s.divergence.empty()) {
          s.learner->Start(s.pending);
          s.update_pending = true;
          ++result.overlapped_updates;
        } else {
          s.CountUpdate(s.agent->Update());
        }
      }
    }
    auto t4 = Clock::now();
    result.time.learn += Seconds(t3, t4);
    if (!s.divergence.empty()) return diverged();

    // 5. Finished episodes (world summaries come in env order).
    for (const EpisodeSummary& summary_e : batch.finished) {
      const int e = summary_e.env;
      if (s.active[e]) {
        s.FinishEpisode(e, summary_e);
        char buf[160];
        std::snprintf(buf, sizeof buf, "return %.1f  holistic %.0f kJ/km  collisions %d", summary_e.return_total,
                      summary_e.holistic_kj_per_km, summary_e.collisions);
        summary = buf;
      }
      s.loop->ResetLane(e);
      s.StartEpisode(e);
    }
    // 6. Validation of the deterministic policy (its own world and certifier: the training
    // state is untouched, so a run with validation trains exactly as one without).
    const auto t5 = Clock::now();
    if (s.validation && s.validation->Due(s.episodes_done)) {
      s.JoinUpdate();
      const ValidationResult v = s.validation->Validate(*s.agent, s.episodes_done, s.WallTime());
      char buf[160];
      std::snprintf(buf, sizeof buf, "  | validation %.1f (best %.1f at %lld)", v.score, s.validation->best_score(),
                    static_cast<long long>(s.validation->best_episode()));
      summary += buf;
    }
    const auto t6 = Clock::now();
    result.time.validate += Seconds(t5, t6);
    // 7. Periodic checkpoint.
    const int every = s.config.train.checkpoint.every_episodes;
    if (s.episodes_done / every > s.last_checkpoint_episodes / every && s.episodes_done < total) {
      s.JoinUpdate();
      result.last_checkpoint = s.WriteCheckpoint(nullptr);  // timed just below
      if (!s.divergence.empty()) return diverged();
    }
    result.time.checkpoint += Seconds(t4, t5) + Seconds(t6, Clock::now());
    if (progress) progress->Update(s.episodes_done, s.transitions, summary);
  }

  s.JoinUpdate();
  result.last_checkpoint = s.WriteCheckpoint(&result.time);
  if (!s.divergence.empty() || (s.options.export_policy && !s.agent->ParametersFinite())) {
    s.Diverged("a network parameter is not finite");
    return diverged();
  }
  if (s.options.export_policy) ExportPolicy(s.run->policy_path());
  return finish_result(TrainResult::Outcome::kFinished);
}

}  // namespace ecodrive
