#include "lib/rl/side_thread.h"

#include <pthread.h>
#include <time.h>

#include <chrono>
#include <utility>

namespace ecodrive {
namespace {

// Spin budgets, shorter than a scheduler tick: the owner waits for the other lane of an update
// (lanes are balanced, ~50 µs at batch 16); the side thread waits for the next task, which in
// training comes after one step of acting, certification and the world (~70 µs).
constexpr auto kJoinSpin = std::chrono::microseconds(50);
constexpr auto kIdleSpin = std::chrono::microseconds(100);

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

template <class Ready>
bool SideThread::SpinFor(std::chrono::microseconds budget, Ready ready) const {
  const auto until = std::chrono::steady_clock::now() + budget;
  for (int i = 0;; ++i) {
    if (ready(state_.load(std::memory_order_acquire))) return true;
    CpuRelax();
    if ((i & 63) == 63 && std::chrono::steady_clock::now() > until) return false;
  }
}

SideThread::SideThread() : thread_([this] { Loop(); }) {}

SideThread::~SideThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_.store(kQuit, std::memory_order_release);
  }
  cv_.notify_all();
  thread_.join();
}

double SideThread::CpuSeconds() {
  clockid_t clock;
  timespec t{};
  if (pthread_getcpuclockid(thread_.native_handle(), &clock) != 0 || clock_gettime(clock, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void SideThread::Post(void (*fn)(void*), void* arg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = fn;
    arg_ = arg;
    state_.store(kPosted, std::memory_order_release);
  }
  cv_.notify_all();
}

void SideThread::Join() {
  const auto done = [](int s) { return s == kDone; };
  if (!SpinFor(kJoinSpin, done)) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return done(state_.load(std::memory_order_acquire)); });
  }
  state_.store(kIdle, std::memory_order_release);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void SideThread::Loop() {
  const auto wake = [](int s) { return s == kPosted || s == kQuit; };
  for (;;) {
    if (!SpinFor(kIdleSpin, wake)) {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return wake(state_.load(std::memory_order_acquire)); });
    }
    if (state_.load(std::memory_order_acquire) == kQuit) return;
    try {
      fn_(arg_);
    } catch (...) {
      error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (state_.load(std::memory_order_relaxed) == kQuit) return;  // destroyed while running
      state_.store(kDone, std::memory_order_release);
    }
    cv_.notify_all();
  }
}

}  // namespace ecodrive
