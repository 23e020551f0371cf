#include "lib/experiment/thread_limits.h"

#include <dlfcn.h>

#include <ATen/Parallel.h>

#include <cstdlib>

namespace ecodrive {

void LimitOpenBlasThreads() {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;
  using SetThreads = void (*)(int);
  if (auto* f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

void ConfigureDeterministicThreads() {
  LimitOpenBlasThreads();
  at::set_num_threads(1);
}

}  // namespace ecodrive
