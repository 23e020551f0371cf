#include "lib/distributed/local_workers.h"

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "lib/core/child_process.h"
#include "lib/distributed/file_communicator.h"

namespace ecodrive::distributed {
namespace {

/// This process's environment with OPENBLAS_NUM_THREADS=1 (each worker runs one math thread).
std::vector<std::string> WorkerEnvironment() {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, "OPENBLAS_NUM_THREADS=", 21) != 0) env.emplace_back(*e);
  env.emplace_back("OPENBLAS_NUM_THREADS=1");
  return env;
}

// Each worker leads its own process group, so a signal reaches the worker and its children.
pid_t Spawn(const std::string& program, std::vector<std::string> args, const std::vector<std::string>& env) {
  ChildCommand command;
  command.argv = std::move(args);
  command.argv.insert(command.argv.begin(), program);
  command.environment = env;
  command.own_process_group = true;
  try {
    return StartChild(command);
  } catch (const ChildStartError& e) {
    throw std::runtime_error(std::string("local workers: ") + e.what());
  }
}

bool IsStopCode(int code) { return code > 128 && code < 128 + 65; }

}  // namespace

int RunLocalWorkers(const LocalWorkerOptions& o) {
  const std::string program = std::filesystem::read_symlink("/proc/self/exe").string();
  std::vector<std::string> env = WorkerEnvironment();
  std::vector<pid_t> pids;
  for (int r = 0; r < o.workers; ++r) pids.push_back(Spawn(program, o.arguments(r), env));

  auto signal_all = [&](int sig) {
    for (pid_t p : pids)
      if (p > 0) ::kill(-p, sig);
  };
  bool failed = false;
  int forwarded = 0;  // the stop signal passed on
  int stop_code = 0;
  for (std::size_t running = pids.size(); running > 0;) {
    if (!forwarded && o.stop_signal) {
      if (const int sig = o.stop_signal(); sig > 0) {
        signal_all(sig);
        forwarded = sig;
      }
    }
    int status = 0;
    const pid_t done = ::waitpid(-1, &status, WNOHANG);
    if (done <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const auto it = std::find(pids.begin(), pids.end(), done);
    if (it == pids.end()) continue;  // not a worker
    const int rank = static_cast<int>(it - pids.begin());
    *it = -1;
    --running;
    // Killed by the stop signal passed on (before its handler was installed): stopped too.
    const int code = WIFEXITED(status)                                        ? WEXITSTATUS(status)
                     : forwarded > 0 && WIFSIGNALED(status) && WTERMSIG(status) == forwarded ? 128 + forwarded
                                                                              : -1;
    if (code == 0) continue;
    if (IsStopCode(code)) {
      stop_code = std::max(stop_code, code);
      continue;
    }
    if (!failed && o.log)
      *o.log << ("local workers: worker " + std::to_string(rank) + " failed (" + DescribeWaitStatus(status) +
                 "); stopping the others\n");
    if (!failed) {
      if (!o.group_dir.empty()) FileCommunicator::Abandon(o.group_dir);
      signal_all(SIGTERM);
    }
    failed = true;
  }
  return failed ? 2 : stop_code;
}

}  // namespace ecodrive::distributed
