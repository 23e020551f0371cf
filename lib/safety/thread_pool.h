#pragma once
/// @file A persistent pool of worker threads for data-parallel loops.

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ecodrive {

/// `threads` − 1 workers created once; the calling thread is worker 0. Run() blocks until
/// every index is done. Not re-entrant (one Run at a time).
class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  /// Calls fn(index, worker) for index in [0, n); worker ∈ [0, size()). Index i goes to
  /// worker i mod size() (a fixed assignment). The first exception thrown by fn is
  /// rethrown here after all workers finish.
  void Run(int n, const std::function<void(int index, int worker)>& fn);

 private:
  void WorkerLoop(int worker);
  void RunShare(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int, int)>* job_ = nullptr;
  int n_ = 0;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace ecodrive
