#pragma once
/// @file The one way the project starts a child process (SUMO's tools, the sweep's report
/// script, the local workers): posix_spawnp with an argument vector, never a shell, so no
/// argument needs quoting and a program that cannot start is an error naming it rather
/// than a shell's exit code 127.

#include <fcntl.h>
#include <spawn.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace ecodrive {

/// A child process to start.
struct ChildCommand {
  /// argv[0] is the program: looked up in this process's PATH unless it holds a '/'.
  std::vector<std::string> argv;
  /// The child's whole environment ("NAME=value" each); nullopt: this process's.
  std::optional<std::vector<std::string>> environment;
  /// Not empty: the child's stdout and stderr both go to this file (created with mode 0644).
  std::string output_file;
  bool append_output = false;  ///< append to output_file instead of truncating it
  /// The child leads a new process group (its pgid is its pid, set before it runs), so one
  /// kill(-pid, sig) reaches it and everything it starts.
  bool own_process_group = false;
};

/// The program could not be started (not found, not executable, output file not openable).
struct ChildStartError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Starts `command` and returns its pid (wait for it with WaitForChild).
/// @throws ChildStartError "<argv[0]>: cannot start (<reason>)".
inline pid_t StartChild(const ChildCommand& command) {
  if (command.argv.empty()) throw std::invalid_argument("StartChild: no program given");
  auto pointers = [](const std::vector<std::string>& strings) {
    std::vector<char*> p;
    for (const auto& s : strings) p.push_back(const_cast<char*>(s.c_str()));
    p.push_back(nullptr);
    return p;
  };
  const std::vector<char*> argv = pointers(command.argv);
  std::vector<char*> envp;
  if (command.environment) envp = pointers(*command.environment);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!command.output_file.empty()) {
    const int mode = O_WRONLY | O_CREAT | (command.append_output ? O_APPEND : O_TRUNC);
    posix_spawn_file_actions_addopen(&actions, 1, command.output_file.c_str(), mode, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  if (command.own_process_group) {
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
  }
  pid_t pid = 0;
  const int rc =
      posix_spawnp(&pid, argv[0], &actions, &attributes, argv.data(), command.environment ? envp.data() : environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw ChildStartError(command.argv[0] + ": cannot start (" + std::strerror(rc) + ")");
  return pid;
}

/// Blocks until child `pid` ends and returns its wait status (WIFEXITED, WEXITSTATUS, ...);
/// -1 when it cannot be waited for (not a child of this process).
inline int WaitForChild(pid_t pid) {
  int status = 0;
  for (;;) {
    if (::waitpid(pid, &status, 0) >= 0) return status;
    if (errno != EINTR) return -1;
  }
}

/// True when a wait status says the child exited with code 0.
inline bool ExitedCleanly(int status) { return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0; }

/// A wait status in words: "exit code 3", "killed by signal 9".
inline std::string DescribeWaitStatus(int status) {
  if (status == -1) return "not waitable";
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

/// Starts `command` and waits for it; its wait status.
/// @throws ChildStartError as StartChild.
inline int RunChild(const ChildCommand& command) { return WaitForChild(StartChild(command)); }

}  // namespace ecodrive
