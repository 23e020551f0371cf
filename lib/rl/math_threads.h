#pragma once
/// @file Limits the math libraries' threads. At the paper's batch of 16 the matrices are tiny;
/// extra BLAS threads only spin (sched_yield), so training runs single-threaded math per agent.

namespace ecodrive {

/// torch::set_num_threads(threads) and, if OpenBLAS is loaded, openblas_set_num_threads(threads)
/// (looked up with dlsym, so no OpenBLAS header or link dependency). Process-wide.
/// @return true if the OpenBLAS setter was found.
bool LimitMathThreads(int threads);

}  // namespace ecodrive
