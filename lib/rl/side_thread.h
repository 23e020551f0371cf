#pragma once
/// @file A second thread that runs one task at a time for its owner (fork-join inside one TD3
/// update). Handover and join first spin briefly, since the tasks last tens of microseconds,
/// then block, so an idle side thread costs no CPU.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace ecodrive {

class SideThread {
 public:
  SideThread();
  /// Stops and joins the thread (after the running task, if any).
  ~SideThread();
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;

  /// Starts `task()` on the side thread. `task` must stay alive until Join; one task at a time.
  template <class F>
  void Start(F& task) {
    Post([](void* f) { (*static_cast<F*>(f))(); }, &task);
  }
  /// Waits for the started task; rethrows what it threw.
  void Join();

  /// Runs lane(0) on the calling thread and lane(1) on `side` at the same time (both on the
  /// calling thread, in order 0, 1, when `side` is null); returns when both are done.
  template <class Lane>
  static void RunLanes(SideThread* side, Lane& lane);

  /// CPU time the side thread has used so far, seconds (benchmarks on a loaded machine).
  double CpuSeconds();

 private:
  enum State : int { kIdle, kPosted, kDone, kQuit };
  void Post(void (*fn)(void*), void* arg);
  void Loop();
  /// Spins until `state_` satisfies `ready` or the spin budget is spent; true if it did.
  template <class Ready>
  bool SpinFor(std::chrono::microseconds budget, Ready ready) const;

  std::atomic<int> state_{kIdle};
  void (*fn_)(void*) = nullptr;
  void* arg_ = nullptr;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
};

template <class Lane>
void SideThread::RunLanes(SideThread* side, Lane& lane) {
  if (side == nullptr) {
    lane(0);
    lane(1);
    return;
  }
  auto second = [&lane] { lane(1); };
  side->Start(second);
  try {
    lane(0);
  } catch (...) {
    side->Join();  // lane 1 may use what lane 0's caller owns: never unwind under it
    throw;
  }
  side->Join();
}

}  // namespace ecodrive
