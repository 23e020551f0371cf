#pragma once
/// @file Out-of-place transpose of a small row-major float matrix (the TD3 update's batch-side
/// operands: 16 rows of up to a few hundred columns), in 8 × 8 register blocks with AVX2 where
/// the CPU has it. Pure data movement: the result is exact. No LibTorch here.

namespace ecodrive {

/// dst [cols, rows] (row-major, leading dimension rows) = srcᵀ for row-major src [rows, cols].
/// src and dst must not overlap.
void Transpose(const float* src, int rows, int cols, float* dst);

}  // namespace ecodrive
