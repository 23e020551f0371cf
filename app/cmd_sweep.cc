// `ecodrive sweep SWEEP.yaml [--out DIR]`: every (config, overrides, seed) job of a sweep
// file — training runs, evaluations of their policies, the report — one directory per job,
// plus the tables over the seeds. Under `mpirun -n K` / `srun` the K ranks share the jobs
// (a free rank takes the next one); with `--jobs N` (no MPI) N local worker processes do the
// same; alone it runs them one after the other. Rerunning skips finished jobs and resumes
// interrupted training runs from their checkpoints.
//
// Exit codes: 0 = every job done; 130 / 143 = stopped by SIGINT / SIGTERM (checkpoints
// written; rerun to continue); 2 = bad sweep file or a failed job.
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "lib/distributed/file_communicator.h"
#include "lib/distributed/local_workers.h"
#include "lib/distributed/mpi_session.h"
#include "lib/run/stop_signal.h"
#include "lib/sweep/sweep_ledger.h"
#include "lib/sweep/sweep_runner.h"
#include "lib/sweep/sweep_spec.h"
#include "lib/rl/math_threads.h"

namespace ecodrive::app {
namespace {

struct SweepCommandOptions {
  std::string file;
  std::string out;
  std::string data_dir;
  std::string report_script = std::string(ECODRIVE_SOURCE_DIR) + "/scripts/make_report.py";
  bool list = false;
  int jobs = 1;  ///< local worker processes (without MPI)
  /// Set by the supervisor of --jobs N for each worker it starts (hidden options).
  int worker = -1, workers = 0;
  std::string group;
};

/// --jobs N: this process starts N workers (this command again, with --local-worker R) and
/// waits for them; they share the jobs through the ledger as MPI ranks do.
int SuperviseLocalWorkers(const SweepCommandOptions& o, const std::filesystem::path& out_dir) {
  if (distributed::LaunchedByMpiLauncher())
    throw std::invalid_argument("sweep: --jobs starts local worker processes; under mpirun/srun the ranks are the workers (drop --jobs)");
  const std::filesystem::path group = out_dir / ".sweep" / "local" / SweepLedger::NewAttemptId();
  std::filesystem::create_directories(group);
  distributed::LocalWorkerOptions lo;
  lo.workers = o.jobs;
  lo.group_dir = group.string();
  lo.log = &std::cerr;
  lo.stop_signal = [] { return StopRequested() ? (StopSignalNumber() > 0 ? StopSignalNumber() : SIGINT) : 0; };
  lo.arguments = [&](int r) {
    std::vector<std::string> a = {"sweep", o.file, "--out", out_dir.string(), "--report-script", o.report_script};
    if (!o.data_dir.empty()) a.insert(a.end(), {"--data-dir", o.data_dir});
    a.insert(a.end(), {"--local-worker", std::to_string(r), "--local-workers", std::to_string(o.jobs), "--local-group",
                       group.string()});
    return a;
  };
  std::cerr << "ecodrive sweep: " << o.jobs << " local worker processes\n";
  const int code = distributed::RunLocalWorkers(lo);
  std::error_code ec;
  if (code == 0) std::filesystem::remove_all(group, ec);  // kept after a failure, for its files
  return code;
}

int RunSweepCommand(const SweepCommandOptions& o) {
  LimitMathThreads(1);  // as train and evaluate: reproducible, and the ranks are the parallelism
  const SweepSpec spec = LoadSweepSpec(o.file);
  SweepOptions so;
  so.out_dir = o.out.empty() ? std::filesystem::path("runs") / "sweeps" / spec.name : std::filesystem::path(o.out);
  so.data_dir = o.data_dir;
  std::unique_ptr<distributed::FileCommunicator> local;
  if (o.workers > 0) {
    local = std::make_unique<distributed::FileCommunicator>(o.group, o.worker, o.workers);
    so.communicator = local.get();
  } else {
    so.communicator = &distributed::ProcessCommunicator();
  }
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
  if (o.jobs > 1 && o.workers == 0) return SuperviseLocalWorkers(o, so.out_dir);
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
      "the jobs, as do N local processes with --jobs N.\nExit code 0 when every job is done, 130/143 after SIGINT/SIGTERM (rerun to continue), 2 on error.");
  cmd->add_option("sweep", o->file, "sweep file (YAML, see configs/sweeps/)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "sweep directory (default: runs/sweeps/<name>); a rerun continues it");
  cmd->add_option("--data-dir", o->data_dir, "directory of the real data, for every job");
  cmd->add_option("--report-script", o->report_script, "make_report.py to run for the report")->capture_default_str();
  cmd->add_flag("--list", o->list, "list the jobs and whether each is done, run nothing");
  cmd->add_option("--jobs", o->jobs,
                  "local worker processes sharing the jobs (without MPI; one LibTorch/OpenBLAS thread each)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  // Hidden: how the supervisor of --jobs N starts each worker.
  cmd->add_option("--local-worker", o->worker)->group("");
  cmd->add_option("--local-workers", o->workers)->group("");
  cmd->add_option("--local-group", o->group)->group("");
  cmd->callback([o] {
    const int code = RunSweepCommand(*o);
    std::cout.flush();
    std::cerr.flush();
    if (code != 0) throw CommandExit{code};
  });
}

}  // namespace ecodrive::app
