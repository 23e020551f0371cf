#pragma once
/// @file Out-of-place transpose of a small row-major float matrix (the TD3 update's batch-side
/// operands: 16 rows of up to a few hundred columns), in 8 × 8 register blocks with AVX2 where
/// the CPU has it. Pure data movement: the result is exact. No LibTorch here.

namespace ecodrive {

/// dst [cols, rows] = srcᵀ for src [rows, cols], both row-major with leading dimensions (row
/// strides) ld_src ≥ cols and ld_dst ≥ rows. src and dst must not overlap.
void Transpose(const float* src, int rows, int cols, long ld_src, float* dst, long ld_dst);

/// The same with contiguous rows: ld_src = cols, ld_dst = rows.
inline void Transpose(const float* src, int rows, int cols, float* dst) { Transpose(src, rows, cols, cols, dst, rows); }

}  // namespace ecodrive
