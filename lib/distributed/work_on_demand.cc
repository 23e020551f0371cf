#include "lib/distributed/work_on_demand.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace ecodrive::distributed {
namespace {

// Messages between a rank and rank 0 (text; a rank's messages arrive in order):
//   rank -> 0:  "next ITEMS UNITS WANT" (WANT more items, please; what it has finished so far),
//               then, once its workers have joined, one of
//               "finished ITEMS UNITS" (every item it got is done) or
//               "failed ITEMS UNITS" (its work threw: it took no more items)
//   0 -> rank:  the items' numbers (1 to WANT of them), or "end" (nothing left for it)
constexpr const char* kNext = "next";
constexpr const char* kFinished = "finished";
constexpr const char* kFailed = "failed";
constexpr const char* kEnd = "end";

// Items a rank other than 0 keeps in hand beyond the ones running: enough to cover a few
// round trips to rank 0 (each needs two sleeping threads to wake, which takes milliseconds
// on a loaded machine) when items take well under a millisecond (an IDM episode), few
// enough that a rank holds little work at the end that an idle rank could have run.
constexpr std::size_t kItemsInHand = 4;

using Clock = std::chrono::steady_clock;

/// The workers of one rank, with the first error of any of them.
class Workers {
 public:
  Workers(int threads, const RunItem& run) : run_(run), busy_s_(static_cast<std::size_t>(threads), 0.0) {}

  /// Runs `item` on worker `w`; false (and the error kept) if it threw.
  bool Run(std::size_t item, int w) {
    const auto t0 = Clock::now();
    try {
      units_ += run_(item, w);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!failed_.exchange(true)) error_ = std::current_exception();
    }
    busy_s_[static_cast<std::size_t>(w)] += std::chrono::duration<double>(Clock::now() - t0).count();
    ++done_;
    return !failed_;
  }
  bool failed() const { return failed_; }
  std::int64_t done() const { return done_; }
  std::int64_t units() const { return units_; }
  double busy_s() const {
    double s = 0.0;
    for (double b : busy_s_) s += b;
    return s;
  }
  void RethrowError() {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  const RunItem& run_;
  std::vector<double> busy_s_;  // one per worker, written by that worker only
  std::atomic<std::int64_t> done_{0}, units_{0};
  std::atomic<bool> failed_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

/// Worker threads that are joined however the calling thread leaves: `halt` first tells
/// them to stop taking items (an exception of the calling thread must not leave joinable
/// threads behind, which would end the process).
class WorkerThreads {
 public:
  explicit WorkerThreads(std::function<void()> halt) : halt_(std::move(halt)) {}
  ~WorkerThreads() {
    if (!threads_.empty()) {
      halt_();
      Join();
    }
  }
  template <class F>
  void Start(int first, int last, F f) {
    for (int w = first; w < last; ++w) threads_.emplace_back(f, w);
  }
  void Join() {
    for (auto& t : threads_) t.join();
    threads_.clear();
  }

 private:
  std::function<void()> halt_;
  std::vector<std::thread> threads_;
};

std::string Counts(const char* verb, const Workers& w) {
  return std::string(verb) + " " + std::to_string(w.done()) + " " + std::to_string(w.units());
}

/// Item numbers separated by spaces; false if `text` is anything else or holds none.
bool ParseItems(const std::string& text, std::vector<std::size_t>* items) {
  std::istringstream in(text);
  for (std::string word; in >> word;) {
    if (word.find_first_not_of("0123456789") != std::string::npos) return false;
    items->push_back(static_cast<std::size_t>(std::stoull(word)));
  }
  return !items->empty();
}

/// Rank 0 (or the only rank): its workers and the calling thread take items from one counter.
OnDemandShare RunAsRoot(Communicator& comm, const std::vector<std::size_t>& order, int threads, const RunItem& run,
                        const OnProgress& progress) {
  const int ranks = comm.size();
  Workers workers(threads, run);
  // Rank r > 0's first item is kept for it (order[r − 1]): every rank runs one even when it
  // starts late (slower to launch or calibrate on a loaded machine). Rank 0's workers take
  // the items after those.
  const std::size_t reserved = std::min(order.size(), static_cast<std::size_t>(ranks - 1));
  std::vector<bool> served(static_cast<std::size_t>(ranks), false);
  std::atomic<std::size_t> next{reserved};
  std::atomic<bool> stop{false};  // an error here or on another rank: hand out nothing more
  std::mutex mutex;               // the share's item list, progress, the other ranks' counts
  OnDemandShare share;
  std::vector<std::int64_t> rank_items(static_cast<std::size_t>(ranks), 0), rank_units(rank_items.size(), 0);
  auto report = [&] {  // under `mutex`
    if (!progress) return;
    rank_items[0] = workers.done();
    rank_units[0] = workers.units();
    std::int64_t items = 0, units = 0;
    for (std::size_t r = 0; r < rank_items.size(); ++r) {
      items += rank_items[r];
      units += rank_units[r];
    }
    progress(items, units);
  };
  auto take = [&]() -> std::size_t { return stop ? order.size() : std::min(order.size(), next.fetch_add(1)); };
  auto work = [&](int w) {
    for (std::size_t i; (i = take()) < order.size();) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        share.items.push_back(order[i]);
      }
      const bool ok = workers.Run(order[i], w);
      std::lock_guard<std::mutex> lock(mutex);
      report();
      if (!ok) {
        stop = true;
        return;
      }
    }
  };

  WorkerThreads pool([&] { stop = true; });
  if (ranks == 1) {
    pool.Start(1, threads, work);
    work(0);
    pool.Join();
    workers.RethrowError();
    share.busy_s = workers.busy_s();
    return share;
  }

  pool.Start(0, threads, work);
  int failed_rank = -1;
  for (int open = ranks - 1; open > 0;) {
    int from = -1;
    std::string message;
    if (!comm.TryReceive(&from, &message)) {
      std::this_thread::sleep_for(Communicator::kPollInterval);
      continue;
    }
    std::istringstream in(message);
    std::string verb;
    std::int64_t items = 0, units = 0, want = 1;
    in >> verb >> items >> units;
    if (verb == kNext) in >> want;
    if (!in || from <= 0 || from >= ranks || want < 1 || (verb != kNext && verb != kFinished && verb != kFailed))
      throw std::runtime_error("work on demand: unexpected message '" + message + "' from rank " + std::to_string(from));
    {
      std::lock_guard<std::mutex> lock(mutex);
      rank_items[static_cast<std::size_t>(from)] = items;
      rank_units[static_cast<std::size_t>(from)] = units;
      report();
    }
    if (verb != kNext) {
      if (verb == kFailed) {
        stop = true;
        if (failed_rank < 0) failed_rank = from;
      }
      --open;
      continue;
    }
    std::string reply;
    std::int64_t n = 0;
    if (!served[static_cast<std::size_t>(from)]) {
      served[static_cast<std::size_t>(from)] = true;
      const auto first = static_cast<std::size_t>(from - 1);
      if (first < reserved && !stop) {
        reply = std::to_string(order[first]);
        ++n;
      }
    }
    for (; n < want; ++n) {
      const std::size_t i = take();
      if (i >= order.size()) break;
      reply += (reply.empty() ? "" : " ") + std::to_string(order[i]);
    }
    comm.Send(from, reply.empty() ? std::string(kEnd) : reply);
  }
  pool.Join();
  workers.RethrowError();
  if (failed_rank >= 0) throw std::runtime_error("work on demand: the work failed on rank " + std::to_string(failed_rank));
  share.busy_s = workers.busy_s();
  return share;
}

/// Ranks other than 0 with one worker: the calling thread runs the items itself, asking for
/// more before it starts one and taking the reply after it (no other thread to wake: on a
/// loaded machine each wake-up can cost a time slice).
OnDemandShare RunInlineAsWorkerRank(Communicator& comm, const RunItem& run) {
  Workers workers(1, run);
  std::deque<std::size_t> ready;
  bool end = false, asked = false;
  OnDemandShare share;
  while (!workers.failed()) {
    if (!asked && !end && ready.size() < kItemsInHand) {
      comm.Send(0, Counts(kNext, workers) + " " + std::to_string(kItemsInHand - ready.size()));
      asked = true;
    }
    if (asked) {
      int from = -1;
      std::string reply;
      const bool got = ready.empty() ? (reply = comm.Receive(&from), true) : comm.TryReceive(&from, &reply);
      if (got) {
        asked = false;
        std::vector<std::size_t> items;
        if (reply == kEnd) end = true;
        else if (from != 0 || !ParseItems(reply, &items))
          throw std::runtime_error("work on demand: unexpected reply '" + reply + "' from rank " + std::to_string(from));
        ready.insert(ready.end(), items.begin(), items.end());
      }
    }
    if (ready.empty()) {
      if (end) break;
      continue;
    }
    share.items.push_back(ready.front());
    ready.pop_front();
    workers.Run(share.items.back(), 0);
  }
  comm.Send(0, Counts(workers.failed() ? kFailed : kFinished, workers));
  workers.RethrowError();
  share.busy_s = workers.busy_s();
  return share;
}

/// Ranks other than 0: the calling thread keeps kItemsInHand items from rank 0 waiting for the
/// workers.
OnDemandShare RunAsWorkerRank(Communicator& comm, int threads, const RunItem& run) {
  Workers workers(threads, run);
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::size_t> ready;  // at most kItemsInHand items
  bool end = false;
  OnDemandShare share;
  auto work = [&](int w) {
    for (;;) {
      std::size_t item = 0;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return !ready.empty() || end || workers.failed(); });
        if (workers.failed() || ready.empty()) return;
        item = ready.front();
        ready.pop_front();
        share.items.push_back(item);
      }
      changed.notify_all();  // room for the next item
      if (!workers.Run(item, w)) {
        { std::lock_guard<std::mutex> lock(mutex); }  // the calling thread sees the failure or is waiting
        changed.notify_all();
        return;
      }
    }
  };
  WorkerThreads pool([&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      end = true;
      ready.clear();
    }
    changed.notify_all();
  });
  pool.Start(0, threads, work);
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return ready.size() < kItemsInHand || workers.failed(); });
    }
    if (workers.failed()) break;
    std::size_t want = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      want = kItemsInHand - ready.size();
    }
    comm.Send(0, Counts(kNext, workers) + " " + std::to_string(want));
    int from = -1;
    const std::string reply = comm.Receive(&from);
    std::lock_guard<std::mutex> lock(mutex);
    if (reply == kEnd) {
      end = true;
      changed.notify_all();
      break;
    }
    std::vector<std::size_t> items;
    if (from != 0 || !ParseItems(reply, &items))
      throw std::runtime_error("work on demand: unexpected reply '" + reply + "' from rank " + std::to_string(from));
    ready.insert(ready.end(), items.begin(), items.end());
    changed.notify_all();
  }
  pool.Join();
  comm.Send(0, Counts(workers.failed() ? kFailed : kFinished, workers));
  workers.RethrowError();
  share.busy_s = workers.busy_s();
  return share;
}

}  // namespace

OnDemandShare RunOnDemand(Communicator& comm, const std::vector<std::size_t>& order, int threads, const RunItem& run,
                          const OnProgress& progress) {
  threads = std::max(1, threads);
  if (comm.is_root()) return RunAsRoot(comm, order, threads, run, progress);
  return threads == 1 ? RunInlineAsWorkerRank(comm, run) : RunAsWorkerRank(comm, threads, run);
}

}  // namespace ecodrive::distributed
