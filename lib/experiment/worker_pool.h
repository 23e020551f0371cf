#pragma once
/// @file A fixed set of worker threads that run "for each index" jobs with a static
/// partition: index i always runs on thread i mod T. Combined with per-index state this
/// makes parallel results independent of scheduling.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ecodrive {

class WorkerPool {
 public:
  /// `threads` ≥ 1 in total; the calling thread is one of them (thread 0), so
  /// threads − 1 workers are started.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }
  /// Calls fn(index, thread) for index = 0..count−1, index on thread index mod threads();
  /// returns when all are done. Exceptions thrown by fn are rethrown here (the first one).
  void ForEach(int count, const std::function<void(int index, int thread)>& fn);

 private:
  void WorkerLoop(int thread);
  void RunShare(int thread);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace ecodrive
