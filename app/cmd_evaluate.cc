// `ecodrive evaluate CONFIG [--policy LABEL=policy.pt ...] --out DIR`: every evaluation case
// (config `eval`) for every listed controller; writes cases.csv, summary.csv, summary.md,
// timing.csv. `mpirun -n K ecodrive evaluate ...` shards the cases over K ranks (same files).
#include <iostream>
#include <sstream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/control/policy_settings.h"
#include "lib/distributed/mpi_session.h"
#include "lib/evaluate/evaluation.h"
#include "lib/evaluate/evaluation_summary.h"
#include "lib/run/progress_reporter.h"
#include "lib/rl/math_threads.h"

namespace ecodrive::app {
namespace {

struct EvaluateOptions {
  ConfigOptions config;
  std::vector<std::string> policies;
  std::string out;
  int threads = 0;
  bool quiet = false;
  bool allow_policy_mismatch = false;
};

void RunEvaluate(const EvaluateOptions& o) {
  ExperimentConfig config = o.config.Load();
  if (o.threads > 0) config.eval.threads = o.threads;
  LimitMathThreads(1);  // parallelism is over cases; one LibTorch thread per policy call
  EvaluationOptions eo;
  eo.out_dir = o.out;
  eo.policies = o.policies;
  eo.log = &std::cerr;
  if (!o.quiet) {
    eo.progress = &std::cerr;
    eo.live_progress = ProgressReporter::StderrIsTerminal();
  }
  // Under mpirun/srun the cases are sharded over the ranks; rank 0 writes every file.
  eo.communicator = &distributed::ProcessCommunicator();
  std::ostringstream ignored;  // the other ranks' warnings would repeat rank 0's
  CheckPolicySettings(ParseControllerSpecs(config, o.policies), config, ChoiceText(config.world.disturbance.predictor),
                      o.allow_policy_mismatch, eo.communicator->is_root() ? std::cerr : ignored);
  const EvaluationResult result = RunEvaluation(config, eo);
  if (!eo.communicator->is_root()) return;
  const auto summary = WriteEvaluationSummaries(result, config, o.out);
  std::cout << "evaluate: " << result.rows.size() << " episodes (" << result.cases.cases.size() << " cases) in "
            << result.wall_time_s << " s on " << result.ranks << " rank(s) x " << result.threads << " threads";
  std::cout << " (each rank's share: jobs";
  for (std::size_t n : result.rank_jobs) std::cout << " " << n;
  std::cout << ", wall";
  for (double t : result.rank_work_s) std::cout << " " << t;
  std::cout << " s, busy";
  for (double t : result.rank_busy_s) std::cout << " " << t;
  std::cout << " s, CPU";
  for (double t : result.rank_cpu_s) std::cout << " " << t;
  std::cout << " s)";
  std::cout << "\n";
  for (const auto& s : summary)
    std::cout << "  " << s.controller << " (d0 " << s.d0 << " m): holistic kJ/km least " << s.least << ", most "
              << s.most << ", mean " << s.mean << "; collisions " << s.collision_steps << ", violations "
              << s.constraint_violations << ", fallbacks " << s.fallbacks << "\n";
  std::cout << "results: " << o.out << "/cases.csv, " << o.out << "/summary.md, " << o.out << "/timing.csv\n";
}

}  // namespace

void RegisterEvaluateCommand(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Evaluate controllers on the calibrated real cases (paper Table IV)");
  o->config.AddTo(cmd, true);
  cmd->add_option("--policy", o->policies, "policy of a learning controller: --policy rmpc_rl=runs/x/policy.pt")
      ->type_name("LABEL=PATH");
  cmd->add_option("--out", o->out, "output directory (cases.csv, summary.md, trajectories/)")->required();
  cmd->add_option("--threads", o->threads, "worker threads over cases (default: eval.threads)")
      ->check(InBounds(AtLeast(1), /*integer=*/true));
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->add_flag("--allow-policy-mismatch", o->allow_policy_mismatch,
                "run policies whose settings file (X.settings.yaml) differs from this run's certifier, predictor or "
                "observation settings (a warning instead of a refusal)");
  cmd->callback([o] { RunEvaluate(*o); });
}

}  // namespace ecodrive::app
