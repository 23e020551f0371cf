#include "lib/rl/math_threads.h"

#include <dlfcn.h>

#include <torch/torch.h>

namespace ecodrive {

bool LimitMathThreads(int threads) {
  torch::set_num_threads(threads);
  using SetThreads = void (*)(int);
  bool found = false;
  for (const char* name : {"openblas_set_num_threads", "goto_set_num_threads"}) {
    if (void* sym = dlsym(RTLD_DEFAULT, name)) {
      reinterpret_cast<SetThreads>(sym)(threads);
      found = true;
      break;
    }
  }
  return found;
}

}  // namespace ecodrive
