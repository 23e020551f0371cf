// `ecodrive sweep SWEEP.yaml [--out DIR]`: every (config, overrides, seed) job of a sweep
// file — training runs, evaluations of their policies, the report — one directory per job,
// plus the tables over the seeds. Under `mpirun -n K` / `srun` the K ranks share the jobs
// (a free rank takes the next one); alone it runs them one after the other. Rerunning skips
// finished jobs and resumes interrupted training runs from their checkpoints.
//
// Exit codes: 0 = every job done; 130 / 143 = stopped by SIGINT / SIGTERM (checkpoints
// written; rerun to continue); 2 = bad sweep file or a failed job.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "lib/distributed/mpi_session.h"
#include "lib/experiment/stop_signal.h"
#include "lib/experiment/sweep_ledger.h"
#include "lib/experiment/sweep_runner.h"
#include "lib/experiment/sweep_spec.h"
#include "lib/rl/math_threads.h"

namespace ecodrive::app {
namespace {

struct SweepCommandOptions {
  std::string file;
  std::string out;
  std::string data_dir;
  std::string report_script = std::string(ECODRIVE_SOURCE_DIR) + "/scripts/make_report.py";
  bool list = false;
};

int RunSweepCommand(const SweepCommandOptions& o) {
  LimitMathThreads(1);  // as train and evaluate: reproducible, and the ranks are the parallelism
  const SweepSpec spec = LoadSweepSpec(o.file);
  SweepOptions so;
  so.out_dir = o.out.empty() ? std::filesystem::path("runs") / "sweeps" / spec.name : std::filesystem::path(o.out);
  so.data_dir = o.data_dir;
  so.communicator = &distributed::ProcessCommunicator();
  so.report_script = o.report_script;
  so.log = &std::cerr;
  if (o.list) {
    if (!so.communicator->is_root()) return 0;
    const SweepLedger ledger(so.out_dir, "");
    for (const auto& j : spec.jobs)
      std::cout << (ledger.IsDone(j) ? "done     " : "pending  ") << j.id << "\n";
    return 0;
  }
  InstallStopHandlers();
  if (so.communicator->is_root())
    std::cerr << "ecodrive sweep: " << spec.jobs.size() << " jobs of " << o.file << " into " << so.out_dir.string()
              << " on " << so.communicator->size() << " rank(s)\n";
  return RunSweep(spec, so);
}

}  // namespace

void RegisterSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a sweep file's training runs, evaluations and report (configs/sweeps/); under mpirun/srun the ranks share "
      "the jobs.\nExit code 0 when every job is done, 130/143 after SIGINT/SIGTERM (rerun to continue), 2 on error.");
  cmd->add_option("sweep", o->file, "sweep file (YAML, see configs/sweeps/)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "sweep directory (default: runs/sweeps/<name>); a rerun continues it");
  cmd->add_option("--data-dir", o->data_dir, "directory of the real data, for every job");
  cmd->add_option("--report-script", o->report_script, "make_report.py to run for the report")->capture_default_str();
  cmd->add_flag("--list", o->list, "list the jobs and whether each is done, run nothing");
  cmd->callback([o] {
    const int code = RunSweepCommand(*o);
    std::cout.flush();
    std::cerr.flush();
    if (code != 0) throw CommandExit{code};
  });
}

}  // namespace ecodrive::app
