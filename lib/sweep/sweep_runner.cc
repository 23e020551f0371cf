#include "lib/sweep/sweep_runner.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "lib/config/config_loader.h"
#include "lib/core/child_process.h"
#include "lib/distributed/communicator.h"
#include "lib/evaluate/evaluation.h"
#include "lib/evaluate/evaluation_summary.h"
#include "lib/run/atomic_file.h"
#include "lib/run/stop_signal.h"
#include "lib/sweep/sweep_aggregate.h"
#include "lib/sweep/sweep_ledger.h"
#include "lib/train/trainer.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

bool HasCheckpoint(const fs::path& run_dir) {
  const fs::path dir = run_dir / "checkpoints";
  if (!fs::is_directory(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("ckpt-", 0) == 0 && e.path().extension() == ".bin") return true;  // not a .tmp
  return false;
}

class JobRunner {
 public:
  explicit JobRunner(const SweepOptions& o) : o_(o) {}

  ExperimentConfig Config(const SweepJob& job, const std::string& spec_data_dir) const {
    ExperimentConfig c = LoadExperimentConfig(job.config, job.overrides);
    if (!o_.data_dir.empty()) c.data_dir = o_.data_dir;
    else if (!spec_data_dir.empty()) c.data_dir = spec_data_dir;
    return c;
  }

  /// Returns 0, or 128 + signal when a stop interrupted the training.
  int Train(const SweepJob& job, const ExperimentConfig& config, std::ostream& log) const {
    const fs::path dir = o_.out_dir / job.id;
    TrainerOptions to;
    to.run_dir = dir;
    to.resume = HasCheckpoint(dir);
    // Killed before its first checkpoint: nothing worth keeping, and a new run needs an empty directory.
    if (!to.resume && fs::exists(dir)) fs::remove_all(dir);
    to.messages = &log;
    to.progress = &log;
    to.live_progress = false;
    log << "sweep: " << (to.resume ? "resuming " : "starting ") << dir.string() << "\n";
    Trainer trainer(config, to);
    return trainer.Run().ExitCode();
  }

  void Evaluate(const SweepJob& job, const ExperimentConfig& config, std::ostream& log) const {
    const fs::path dir = o_.out_dir / job.id;
    EvaluationOptions eo;
    eo.out_dir = dir.string();
    for (const auto& p : job.policies) {
      const auto eq = p.find('=');
      eo.policies.push_back(p.substr(0, eq + 1) + (o_.out_dir / p.substr(eq + 1)).string());
    }
    eo.log = &log;
    const EvaluationResult result = RunEvaluation(config, eo);
    WriteEvaluationSummaries(result, config, dir.string());
  }

  void Report(const SweepJob& job, const fs::path& log_path) const {
    ChildCommand command;
    command.argv = {o_.python, o_.report_script};
    for (const auto& a : job.report_args) command.argv.push_back(a.rfind("--", 0) == 0 ? a : (o_.out_dir / a).string());
    command.output_file = log_path.string();
    command.append_output = true;  // the log holds the sweep's other lines too
    int status = -1;
    try {
      status = RunChild(command);
    } catch (const ChildStartError& e) {
      throw std::runtime_error(std::string("report failed: ") + e.what() + " (see " + log_path.string() + ")");
    }
    if (!ExitedCleanly(status)) throw std::runtime_error("report failed (see " + log_path.string() + ")");
  }

 private:
  const SweepOptions& o_;
};

/// One whole line at once: the ranks share the terminal.
void Say(std::ostream* log, const std::string& line) {
  if (log) *log << (line + "\n") << std::flush;
}

std::string Seconds(double s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << s << " s";
  return o.str();
}

const char* KindName(SweepJob::Kind k) {
  return k == SweepJob::Kind::kTrain ? "train" : k == SweepJob::Kind::kEvaluate ? "evaluate" : "report";
}

}  // namespace

int RunSweep(const SweepSpec& spec, const SweepOptions& options) {
  distributed::SingleProcessCommunicator single;
  distributed::Communicator& comm = options.communicator ? *options.communicator : single;
  const std::string attempt = comm.Broadcast(comm.is_root() ? SweepLedger::NewAttemptId() : std::string());
  SweepLedger ledger(options.out_dir, attempt);
  if (comm.is_root()) {
    fs::create_directories(options.out_dir);
    ledger.OpenAsCoordinator();
    std::ostringstream jobs;
    jobs << "# sweep " << spec.name << " (" << spec.file << "): " << spec.jobs.size() << " jobs\n";
    for (const auto& j : spec.jobs) jobs << j.Description() << "\n";
    WriteFileAtomically(options.out_dir / "jobs.txt", jobs.str());
  }
  comm.Barrier();
  const JobRunner runner(options);
  const auto t_start = std::chrono::steady_clock::now();
  int stop_code = 0;

  for (SweepJob::Kind phase : {SweepJob::Kind::kTrain, SweepJob::Kind::kEvaluate, SweepJob::Kind::kReport}) {
    for (const SweepJob& job : spec.jobs) {
      if (job.kind != phase || stop_code != 0) continue;
      if (StopRequested()) {
        stop_code = StopSignalNumber() > 0 ? 128 + StopSignalNumber() : 130;
        continue;
      }
      if (phase == SweepJob::Kind::kReport && !comm.is_root()) continue;  // the report needs no rank but 0
      if (ledger.IsDone(job) || !ledger.Claim(job, comm.rank())) continue;
      const auto t0 = std::chrono::steady_clock::now();
      Say(options.log, "sweep: rank " + std::to_string(comm.rank()) + ": " + KindName(job.kind) + " " + job.id +
                           " (log " + ledger.LogPath(job).string() + ")");
      int code = 0;
      try {
        std::ofstream log(ledger.LogPath(job), std::ios::app);
        if (job.kind == SweepJob::Kind::kReport) {
          log.close();
          runner.Report(job, ledger.LogPath(job));
        } else {
          const ExperimentConfig config = runner.Config(job, spec.data_dir);
          if (job.kind == SweepJob::Kind::kTrain) code = runner.Train(job, config, log);
          else runner.Evaluate(job, config, log);
        }
      } catch (const std::exception& e) {
        throw std::runtime_error("sweep job '" + job.id + "' (log " + ledger.LogPath(job).string() + "): " + e.what());
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (code != 0) {
        stop_code = code;
        Say(options.log, "sweep: rank " + std::to_string(comm.rank()) + ": " + job.id + " stopped after " +
                             Seconds(s) + " (checkpoint written; rerun the sweep to continue)");
        continue;
      }
      ledger.MarkDone(job);
      Say(options.log, "sweep: rank " + std::to_string(comm.rank()) + ": " + job.id + " done in " + Seconds(s));
    }
    // Every rank finishes the phase (evaluations read the policies of every training run).
    comm.Barrier();
    int any = 0;
    for (const std::string& c : comm.AllGather(std::to_string(stop_code))) any = std::max(any, std::stoi(c));
    if (any != 0) return any;
  }
  if (comm.is_root()) {
    WriteSweepAggregate(spec, options.out_dir);
    Say(options.log, "sweep: " + std::to_string(spec.jobs.size()) + " jobs done (" +
                         Seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()) +
                         " this run); tables: " + (options.out_dir / "aggregate.md").string());
  }
  comm.Barrier();
  return 0;
}

}  // namespace ecodrive
