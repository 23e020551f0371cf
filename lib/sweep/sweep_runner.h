#pragma once
/// @file Runs a sweep's jobs on every rank of a communicator (one job per rank at a time).
///
/// Scheduling is dynamic and file based (sweep_ledger.h): a free rank takes the next job
/// that is neither finished nor claimed in this attempt, so ranks never wait for a
/// coordinator and one process runs the same sweep sequentially. Phases: every train job,
/// then (after a barrier) every evaluation, then the report; rank 0 then writes the
/// aggregate tables (sweep_aggregate.h). A rerun skips finished jobs and resumes an
/// interrupted training run from its newest checkpoint (bitwise as if never stopped).

#include <filesystem>
#include <iosfwd>
#include <string>

#include "lib/sweep/sweep_spec.h"

namespace ecodrive {
namespace distributed {
class Communicator;
}

struct SweepOptions {
  std::filesystem::path out_dir;  ///< OUT: one directory per job, the tables, logs/, .sweep/
  std::string data_dir;           ///< overrides the sweep's and the configs' data_dir (empty: no)
  distributed::Communicator* communicator = nullptr;  ///< nullptr: this process alone
  std::ostream* log = nullptr;    ///< one line per job start and end
  std::string report_script;      ///< scripts/make_report.py
  std::string python = "/usr/bin/python3";
};

/// Returns the exit code: 0 when every job is done, 128 + signal after SIGINT/SIGTERM
/// (running trainings wrote their checkpoints; rerun to continue). Throws on a failed job.
int RunSweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace ecodrive
