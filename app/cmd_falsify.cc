// `ecodrive falsify CONFIG --out DIR [--policy rmpc_rl.pt]`: searches leader profiles within
// the stated bounds (config `falsify`) for a collision or a certified step that leaves X with
// w in W (lib/falsify/README.md); writes config.yaml, candidates.csv, summary.md and the worst
// profiles as drive-cycle files that `ecodrive evaluate` replays (DIR/drive_cycles/).
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/control/adversarial_proposal.h"
#include "lib/run/atomic_file.h"
#include "lib/run/progress_reporter.h"
#include "lib/falsify/falsifier.h"
#include "lib/falsify/falsify_report.h"
#include "lib/rl/math_threads.h"

namespace ecodrive::app {
namespace {

namespace fs = std::filesystem;

struct FalsifyOptions {
  ConfigOptions config;
  std::string policy;
  std::string out;
  bool quiet = false;
};

std::string CommandLine(const FalsifyOptions& o) {
  std::ostringstream s;
  s << "ecodrive falsify " << o.config.path << " --out " << o.out;
  for (const auto& set : o.config.overrides) s << " --set '" << set << "'";
  if (!o.policy.empty()) s << " --policy " << o.policy;
  return s.str();
}

void RunFalsify(const FalsifyOptions& o) {
  const ExperimentConfig config = o.config.Load();
  LimitMathThreads(1);
  // Every arm and controller is built (and rmpc_rl's policy loaded) before anything is written.
  Falsifier falsifier(config, o.policy);
  const fs::path out(o.out);
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw std::runtime_error("falsify: --out " + o.out + " exists and is not an empty directory (choose a new one)");
  fs::create_directories(out / "drive_cycles");
  WriteFileAtomically(out / "config.yaml", ToYaml(config));

  std::cerr << "falsify: " << falsifier.arms().size() << " arms, " << falsifier.planned_candidates()
            << " candidates planned; leader acceleration in [-" << falsifier.bounds().decel_max << ", "
            << falsifier.bounds().accel_max << "] m/s^2 (falsify.leader_accel_max), speed in [0, "
            << falsifier.bounds().speed_max << "] m/s\n";
  std::unique_ptr<ProgressReporter> progress;
  if (!o.quiet)
    progress = std::make_unique<ProgressReporter>(falsifier.planned_candidates(), std::cerr,
                                                  ProgressReporter::StderrIsTerminal(), 30.0,
                                                  ProgressUnits{"falsify", "candidates", "steps"});
  std::int64_t steps = 0;
  double worst = std::numeric_limits<double>::infinity();
  int collisions = 0;
  auto status = [&] {
    std::ostringstream s;
    s << "worst gap robustness " << worst << " m, collisions " << collisions;
    return s.str();
  };
  const FalsifyOutcome outcome = falsifier.Run([&](const FalsifyCandidate& c, int done) {
    steps += c.result.steps;
    worst = std::min(worst, c.result.gap_robustness);
    collisions += c.result.collision ? 1 : 0;
    if (progress) progress->Update(done, steps, status());
  });
  if (progress) progress->Finish(static_cast<std::int64_t>(outcome.candidates.size()), steps, status());

  WriteFileAtomically(out / "candidates.csv", CandidatesCsv(outcome));
  std::string replay;
  for (const auto& [name, index] : {std::pair<std::string, int>{"worst_gap", outcome.worst_gap},
                                    std::pair<std::string, int>{"worst_x", outcome.worst_x}}) {
    if (index < 0) continue;
    const FalsifyCandidate& c = outcome.candidates[static_cast<std::size_t>(index)];
    const std::string file = "drive_cycles/" + name + ".csv";
    WriteFileAtomically(out / file, LeaderProfileCsv(falsifier.ProfileOf(c)));
    const std::string controller = outcome.arms[static_cast<std::size_t>(c.arm)].controller;
    std::string run_overrides;  // this run's own (e.g. mpc.brake_savable=false); falsify.* do not matter there
    for (const auto& set : o.config.overrides)
      if (set.rfind("falsify.", 0) != 0) run_overrides += " --set '" + set + "'";
    replay += "- `" + file + "` (candidate " + std::to_string(c.index) + ", " + controller + "): `ecodrive evaluate " +
              o.config.path + " --data-dir " + o.out + " --out EVAL_DIR" + run_overrides + " " +
              ReplayOverrides(falsifier, c, file) + " --set 'eval.controllers=[" + controller + "]'" +
              "`" +
              (controller == kAdversarialRandom
                   ? " (evaluate draws adversarial_random's u_L from the config's seed, not this candidate's stream)"
                   : "") +
              "\n";
  }
  std::string summary = SummaryMarkdown(falsifier, outcome, CommandLine(o));
  if (!replay.empty())
    summary += "\n## Replay\nThe worst profiles, in the drive-cycle format (`eval.leader_files`); the start "
               "state and the arm as overrides (the measurement_vertices signs depend on the world seed):\n" +
               replay;
  WriteFileAtomically(out / "summary.md", summary);

  std::cout << "falsify: " << outcome.candidates.size() << " candidates in " << outcome.seconds << " s over "
            << outcome.arms.size() << " arms; collisions in " << collisions << " candidates\n";
  if (outcome.worst_gap >= 0) {
    const FalsifyCandidate& c = outcome.candidates[static_cast<std::size_t>(outcome.worst_gap)];
    std::cout << "  worst gap robustness " << c.result.gap_robustness << " m (min gap " << c.result.min_gap
              << " m; " << outcome.arms[static_cast<std::size_t>(c.arm)].Label() << ", " << c.family << ")\n";
  }
  if (outcome.worst_x >= 0) {
    const FalsifyCandidate& c = outcome.candidates[static_cast<std::size_t>(outcome.worst_x)];
    std::cout << "  largest X excursion on certified steps with w in W " << c.result.x_excursion << " ("
              << outcome.arms[static_cast<std::size_t>(c.arm)].Label() << ", " << c.family << ")\n";
  } else {
    std::cout << "  no certified step with w in W\n";
  }
  std::cout << "results: " << o.out << "/summary.md, " << o.out << "/candidates.csv, " << o.out << "/drive_cycles/\n";
}

}  // namespace

void RegisterFalsifyCommand(CLI::App& app) {
  auto o = std::make_shared<FalsifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "falsify",
      "Search leader profiles within the stated bounds for a collision or a certified step leaving X (config "
      "`falsify`: controllers, predictors, noise modes, d0, families, budget)");
  o->config.AddTo(cmd, true);
  cmd->add_option("--policy", o->policy, "TorchScript policy of the rmpc_rl controller (if falsify.controllers has it)");
  cmd->add_option("--out", o->out,
                  "new output directory: config.yaml, candidates.csv, summary.md, drive_cycles/worst_*.csv")
      ->required();
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { RunFalsify(*o); });
}

}  // namespace ecodrive::app
