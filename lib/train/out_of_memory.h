#pragma once
/// @file Running out of memory with a message that names what was being allocated and the
/// config keys that size it, instead of a bare std::bad_alloc or LibTorch's stack trace.

#include <c10/util/Exception.h>

#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace ecodrive {

/// Out of memory while allocating something the message names (exit code 4 in the CLI).
class OutOfMemoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True for LibTorch's allocation failures ("DefaultCPUAllocator: can't allocate memory").
inline bool IsTorchOutOfMemory(const c10::Error& e) {
  if (dynamic_cast<const c10::OutOfMemoryError*>(&e) != nullptr) return true;
  const std::string m = e.what_without_backtrace();
  return m.find("can't allocate memory") != std::string::npos || m.find("Out of Memory") != std::string::npos;
}

/// "1.3 GiB" (bytes in binary gigabytes, two significant digits).
inline std::string GiB(double bytes) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return s;
}

/// Runs `allocate` and returns its result; a std::bad_alloc or a LibTorch allocation
/// failure inside becomes OutOfMemoryError "out of memory while allocating <what> (<sizes>)",
/// `sizes` naming the config keys and an estimate, e.g. "td3.replay_capacity = 10000000, ~0.48 GiB".
template <class F>
auto AllocatingFor(const std::string& what, const std::string& sizes, F&& allocate) -> decltype(allocate()) {
  const auto fail = [&] {
    return OutOfMemoryError("out of memory while allocating " + what + " (" + sizes +
                            "); lower these keys or run on a machine with more memory");
  };
  try {
    return std::forward<F>(allocate)();
  } catch (const std::bad_alloc&) {
    throw fail();
  } catch (const c10::Error& e) {
    if (IsTorchOutOfMemory(e)) throw fail();
    throw;
  }
}

}  // namespace ecodrive
