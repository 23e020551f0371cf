#pragma once
/// @file Thread settings of the numeric libraries, for speed and determinism.

namespace ecodrive {

/// Limits OpenBLAS (linked by LibTorch) to one thread unless OPENBLAS_NUM_THREADS is set:
/// its workers otherwise spin in sched_yield against our own threads (~40 % of the time
/// at batch 16). Found by dlsym, so this works whether or not OpenBLAS is loaded.
void LimitOpenBlasThreads();

/// LimitOpenBlasThreads() and torch intra-op threads = 1: the tensors are tiny (batch 16)
/// and a single thread gives bitwise reproducible reductions (needed for exact resume).
void ConfigureDeterministicThreads();

}  // namespace ecodrive
