#pragma once
/// @file The training loop (SPEC §7–§8, ARCHITECTURE "data flow of one training step"):
/// E envs stepped together, actions certified in one batch (rmpc_rl), one TD3 update per
/// stored transition, metrics per finished episode, atomic checkpoints, exact resume.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>

#include "lib/config/experiment_config.h"

namespace ecodrive {

struct TrainerOptions {
  std::filesystem::path run_dir;  ///< created (new run) or continued (resume)
  bool resume = false;            ///< continue run_dir from its newest valid checkpoint
  /// Resume even when the leader data differ from the checkpoint's fingerprint (else refused).
  bool allow_changed_data = false;
  std::ostream* messages = nullptr;  ///< notes (resume, corrupt checkpoints); nullptr: none
  std::ostream* progress = nullptr;  ///< progress bar / lines; nullptr: none
  bool live_progress = false;     ///< redraw in place (a terminal) instead of periodic lines
  double progress_interval_s = 30.0;  ///< seconds between plain progress lines
  bool export_policy = true;      ///< write RUN_DIR/policy.pt at the end
  /// Runs a step's last TD3 update on a second thread during the next step's acting,
  /// certification and world step whenever the loop allows it: the update is critic-only
  /// (the actor that acts next is the same either way) and no episode ends in the step. The
  /// run is bitwise the one without overlap (the paper's loop); only a divergence in that
  /// update is reported one step later. Off by default: measured slower on 2 cores
  /// (TRAINING.md, "Speed"; train_pipeline_benchmark).
  bool overlap_learning = false;
};

/// Where one session of Run ends early, for tests (a kill or a stop at a chosen step) and
/// benchmarks (a fixed number of steps, no checkpoint). The defaults end nothing early.
struct TrainSessionLimits {
  /// Run returns kAborted after this many vectorised steps of this session, writing nothing
  /// more (what SIGKILL leaves behind). −1: off.
  std::int64_t abort_after_steps = -1;
  /// Behave as if SIGINT arrived after this many vectorised steps of this session
  /// (checkpoint, kStopped with stop_signal 0). −1: off.
  std::int64_t stop_after_steps = -1;
  /// Stop (kStopped, no checkpoint) after this many vectorised steps of this session. −1: off.
  std::int64_t max_steps = -1;
  /// false: no checkpoint is written.
  bool write_checkpoints = true;
};

/// Wall time of the phases of the loop, seconds (this session).
struct TrainTimeSplit {
  double act = 0.0;        ///< actor forward + exploration noise
  double certify = 0.0;    ///< batch certification (rmpc_rl)
  double world = 0.0;      ///< world step + predictions + transition bookkeeping
  double learn = 0.0;      ///< replay insertion + TD3 updates
  double checkpoint = 0.0; ///< checkpoints + metrics
  double validate = 0.0;   ///< train.validation episodes
  double total = 0.0;      ///< whole Run
};

struct TrainResult {
  /// kDiverged: a TD3 loss, a network parameter or an action became NaN/±inf; the run
  /// stopped without writing that state (no checkpoint, no policy), see `divergence`.
  enum class Outcome { kFinished, kStopped, kAborted, kDiverged };
  Outcome outcome = Outcome::kFinished;
  int stop_signal = 0;            ///< SIGINT/SIGTERM number when stopped by a signal
  std::int64_t episodes_done = 0; ///< run totals (including before a resume)
  std::int64_t transitions = 0;
  std::int64_t updates = 0;
  std::int64_t session_steps = 0;        ///< vectorised steps of this session
  std::int64_t session_transitions = 0;  ///< stored transitions of this session
  std::int64_t overlapped_updates = 0;   ///< updates of this session run beside the next step
  TrainTimeSplit time;
  std::string last_checkpoint;    ///< path, empty if none was written
  /// train.validation: the best validated policy so far (episode −1: none).
  std::int64_t best_episode = -1;
  double best_score = 0.0;
  /// kDiverged: what became non-finite, where, and what to change.
  std::string divergence;
  /// Exit code of the process exits with after Run.
  static constexpr int kDivergedExitCode = 3;
  /// 0 when finished; 128 + signal after a signal stop (130 SIGINT, 143 SIGTERM);
  /// kDivergedExitCode (3) when the training diverged.
  int ExitCode() const;
};

/// Owns the world, the agent, the certification stage and the run directory for one run.
///
/// Order of one vectorised step (all E envs; "active" envs are those running an episode the
/// run still needs):
///  1. u_L = π(s) for all envs (deterministic actor, one batched forward), then
///     u_L ← clip(u_L + σ_i ε, ±action_max), ε ~ N(0, 1) from the trainer's stream, in env
///     order, for active envs; σ_i = initial · decay^i with i = the number of episodes the
///     run had started before this env's episode (0 for the first E).
///  2. rmpc_rl: u_s = certify(x, u_L, ā_p) for the E envs in one batch call; rl: u_s = u_L.
///  3. The world steps with u_s.
///  4. For each active env in env order: store (s, u_L or u_s, r, s', terminal) — the
///     bootstrap mask is the terminal flag only (a collision end in rl), never the time
///     limit — then, once the buffer holds warmup_transitions, run updates_per_transition
///     TD3 updates per stored transition (so E updates per vectorised step). With E = 1
///     this is exactly the paper's act → store → update loop; with E > 1 the E actions of
///     a step come from the same parameters.
///  5. Finished episodes become metrics rows; the env starts the next episode of the run or
///     becomes idle once `train.episodes` have been started (idle envs step with u = 0 and
///     are not certified, stored or reported).
///  6. With train.validation: when the finished-episode count reaches a multiple of
///     validation.every_episodes, validate the deterministic policy on its own world and
///     certifier (ValidationTracker: validation.csv, best_policy.pt); training state is not
///     touched, so the run trains exactly as without validation.
///  7. Checkpoint when the finished-episode count reaches a multiple of
///     checkpoint.every_episodes; on SIGINT/SIGTERM (see stop_signal.h) checkpoint and return.
/// Everything random is seeded from config.seed, so a run is a pure function of its config;
/// a checkpoint holds every mutable piece, so stop + resume continues bitwise identically.
class Trainer {
 public:
  /// Validates everything (config, data files, run directory) before any training: a new
  /// run refuses a non-empty run_dir; a resume reads RUN_DIR/config.yaml (the `config`
  /// argument is ignored then) and restores the newest valid checkpoint.
  /// Throws std::runtime_error / ConfigError with a clear message. Sets the process's math
  /// libraries to one thread (LimitMathThreads(1)) for reproducibility.
  Trainer(const ExperimentConfig& config, const TrainerOptions& options);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  /// Trains until train.episodes are finished (or a stop, or one of `limits`). Writes the
  /// final checkpoint and, when finished, policy.pt (the final actor; best_policy.pt is the
  /// best validated one).
  TrainResult Run(const TrainSessionLimits& limits = {});

  const ExperimentConfig& config() const;
  /// Episodes finished so far (after construction: those restored from the checkpoint).
  std::int64_t episodes_done() const;
  /// The online actor's parameters, concatenated as raw float32 bytes (tests compare them).
  std::string ActorParameterBytes() const;
  /// Writes the TorchScript policy of the current actor to `path`.
  void ExportPolicy(const std::filesystem::path& path) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace ecodrive
