#pragma once
/// @file N worker processes on this machine, without MPI (`ecodrive sweep --jobs N`): each is
/// the same program started again with its own arguments; they talk through a
/// FileCommunicator. This process only supervises: it passes a stop signal on, and when a
/// worker fails it stops the others, as mpirun does for its ranks.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace ecodrive::distributed {

struct LocalWorkerOptions {
  int workers = 2;
  /// The arguments of worker r (argv[1..]; the program is this process's executable).
  std::function<std::vector<std::string>(int r)> arguments;
  /// Polled while waiting: a signal number to pass on to every worker once (0: none yet).
  std::function<int()> stop_signal;
  std::ostream* log = nullptr;  ///< a line per failed worker
  /// The workers' FileCommunicator directory: abandoned when a worker fails, so the others
  /// stop waiting for it.
  std::string group_dir;
};

/// Starts the workers, each in its own process group (so a terminal's Ctrl-C reaches only
/// this process, which passes it on once) with OPENBLAS_NUM_THREADS=1 (the workers are the
/// parallelism), and waits for all of them. A worker fails when it exits with a code other
/// than 0 or 128 + a signal number (a graceful stop), or is killed by a signal other than
/// the stop signal passed on (a worker still starting has no handler yet); the group is
/// then abandoned and the others get SIGTERM (a training writes its checkpoint). Returns 0 when every worker exited 0, 2 after a failure, else the
/// largest stop code (128 + signal).
int RunLocalWorkers(const LocalWorkerOptions& options);

}  // namespace ecodrive::distributed
