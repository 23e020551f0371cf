// `ecodrive train CONFIG [--out RUN_DIR] [--set k=v ...]` and `ecodrive train --resume RUN_DIR`.
//
// Exit codes: 0 = every episode done (policy.pt written); 130 / 143 / 129 = stopped by SIGINT /
// SIGTERM / SIGHUP after writing a checkpoint (continue with --resume); 2 = error before or during
// training (message on stderr); 3 = the training diverged (a NaN/inf loss, parameter or
// action; nothing of the diverged state written).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/run/progress_reporter.h"
#include "lib/run/stop_signal.h"
#include "lib/train/trainer.h"
#include "lib/rl/math_threads.h"

namespace ecodrive::app {
namespace {

struct TrainOptions {
  ConfigOptions config;
  std::string out;
  std::string resume;
  bool allow_changed_data = false;
  double progress_interval_s = 30.0;
};

int RunTrain(const TrainOptions& o) {
  // One math thread: the tensors are tiny and single-threaded reductions are reproducible.
  LimitMathThreads(1);
  TrainerOptions options;
  ExperimentConfig config;
  if (!o.resume.empty()) {
    if (!o.config.path.empty() || !o.config.overrides.empty() || !o.out.empty()) {
      throw std::runtime_error("--resume takes the config from RUN_DIR/config.yaml; give no CONFIG, --set or --out");
    }
    options.resume = true;
    options.allow_changed_data = o.allow_changed_data;
    options.run_dir = o.resume;
    config.data_dir = o.config.data_dir;  // only --data-dir may change on resume
  } else {
    config = o.config.Load();  // no CONFIG: the embedded defaults (the paper's run)
    options.run_dir = o.out.empty() ? std::filesystem::path("runs") / config.name : std::filesystem::path(o.out);
  }
  options.messages = &std::cerr;
  options.progress = &std::cerr;
  options.live_progress = ProgressReporter::StderrIsTerminal();
  options.progress_interval_s = o.progress_interval_s;
  InstallStopHandlers();
  TrainResult result;
  {
    Trainer trainer(config, options);
    std::cerr << "ecodrive train: run directory " << options.run_dir.string() << " ("
              << trainer.config().train.algorithm << ", " << trainer.config().train.episodes << " episodes x "
              << trainer.config().world.episode_steps << " steps, " << trainer.config().train.num_envs
              << " envs)\n";
    result = trainer.Run();
  }
  const auto& t = result.time;
  std::cerr << "ecodrive train: " << result.episodes_done << " episodes, " << result.transitions << " transitions, "
            << result.updates << " updates; this session " << result.session_transitions << " transitions in "
            << ProgressReporter::FormatDuration(t.total) << " (act " << t.act << " s, certify " << t.certify
            << " s, world " << t.world << " s, learn " << t.learn << " s, validation " << t.validate
            << " s, checkpoints " << t.checkpoint << " s)\n";
  if (result.outcome == TrainResult::Outcome::kDiverged) {
    std::cerr << "ecodrive train: error: " << result.divergence << "\n";
  } else if (result.outcome == TrainResult::Outcome::kFinished) {
    std::cerr << "ecodrive train: done; policy " << (options.run_dir / "policy.pt").string() << "\n";
    if (result.best_episode >= 0) {
      std::cerr << "ecodrive train: best validated policy (after " << result.best_episode << " episodes, score "
                << result.best_score << ") " << (options.run_dir / "best_policy.pt").string() << "\n";
    }
  } else {
    std::cerr << "ecodrive train: stopped; continue with: ecodrive train --resume " << options.run_dir.string()
              << "\n";
  }
  return result.ExitCode();
}

}  // namespace

void RegisterTrainCommand(CLI::App& app) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train the TD3 agent (rmpc_rl: certified; rl: unfiltered) into a run directory.\n"
      "Exit code 0 when done, 130/143/129 after SIGINT/SIGTERM/SIGHUP (checkpoint written; resume with --resume), 2 on error,\n"
      "3 when the training diverged (NaN/inf losses, weights or actions).");
  o->config.AddTo(cmd);
  cmd->add_option("--out", o->out, "run directory to create (default: runs/<config name>); must not exist or be empty");
  cmd->add_option("--resume", o->resume, "continue RUN_DIR from its newest valid checkpoint")->check(CLI::ExistingDirectory);
  cmd->add_flag("--allow-changed-data", o->allow_changed_data,
                "with --resume: continue although the leader data differ from those the checkpoint was trained on");
  cmd->add_option("--progress-interval", o->progress_interval_s,
                  "seconds between progress lines when stderr is not a terminal")
      ->capture_default_str();
  cmd->callback([o] {
    const int code = RunTrain(*o);
    std::cout.flush();
    std::cerr.flush();
    if (code != 0) std::exit(code);
  });
}

}  // namespace ecodrive::app
