#include "lib/run/stop_signal.h"

#include <signal.h>

#include <atomic>
#include <csignal>

namespace ecodrive {
namespace {

// Lock-free atomics are async-signal-safe.
std::atomic<int> g_stop{0};        // 0: running; otherwise signal number, or -1 programmatic
std::atomic<bool> g_installed{false};

void OnSignal(int sig) {
  if (g_stop.load() != 0) {
    // Second signal: the user insists; fall back to the default action.
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  g_stop.store(sig);
}

}  // namespace

void InstallStopHandlers() {
  if (g_installed.exchange(true)) return;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // slow system calls (writes) continue instead of failing
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  // A closed terminal or ssh session (SIGHUP) stops as gracefully as Ctrl-C, with a checkpoint.
  ::sigaction(SIGHUP, &sa, nullptr);
}

bool StopRequested() { return g_stop.load() != 0; }
int StopSignalNumber() {
  const int s = g_stop.load();
  return s > 0 ? s : 0;
}
void RequestStop(int signal) { g_stop.store(signal > 0 ? signal : -1); }
void ClearStopRequest() { g_stop.store(0); }

}  // namespace ecodrive
