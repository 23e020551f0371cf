#include "lib/rl/transpose.h"

#include <immintrin.h>

namespace ecodrive {
namespace {

/// Rows i0 … rows−1, columns j0 … cols−1.
void TransposeScalar(const float* src, int rows, int cols, long ld_src, float* dst, long ld_dst, int i0, int j0) {
  for (int i = i0; i < rows; ++i) {
    for (int j = j0; j < cols; ++j) dst[j * ld_dst + i] = src[i * ld_src + j];
  }
}

#pragma GCC push_options
#pragma GCC target("avx2")
/// The 8 × 8 block at (i0, j0): rows interleaved pairwise, then in fours, then 128-bit halves.
void TransposeBlock8(const float* src, long ld_src, float* dst, long ld_dst, int i0, int j0) {
  __m256 r[8], t[8], s[8];
  for (int k = 0; k < 8; ++k) r[k] = _mm256_loadu_ps(src + (i0 + k) * ld_src + j0);
  for (int k = 0; k < 8; k += 2) {
    t[k] = _mm256_unpacklo_ps(r[k], r[k + 1]);      // a0 b0 a1 b1 | a4 b4 a5 b5
    t[k + 1] = _mm256_unpackhi_ps(r[k], r[k + 1]);  // a2 b2 a3 b3 | a6 b6 a7 b7
  }
  for (int k = 0; k < 8; k += 4) {
    for (int h = 0; h < 2; ++h) {
      s[k + 2 * h] = _mm256_shuffle_ps(t[k + h], t[k + h + 2], _MM_SHUFFLE(1, 0, 1, 0));
      s[k + 2 * h + 1] = _mm256_shuffle_ps(t[k + h], t[k + h + 2], _MM_SHUFFLE(3, 2, 3, 2));
    }
  }
  for (int k = 0; k < 4; ++k) {
    float* lo = dst + (j0 + k) * ld_dst + i0;
    float* hi = dst + (j0 + k + 4) * ld_dst + i0;
    _mm256_storeu_ps(lo, _mm256_permute2f128_ps(s[k], s[k + 4], 0x20));
    _mm256_storeu_ps(hi, _mm256_permute2f128_ps(s[k], s[k + 4], 0x31));
  }
}

void TransposeAvx2(const float* src, int rows, int cols, long ld_src, float* dst, long ld_dst) {
  const int rows8 = rows - rows % 8, cols8 = cols - cols % 8;
  for (int i = 0; i < rows8; i += 8) {
    for (int j = 0; j < cols8; j += 8) TransposeBlock8(src, ld_src, dst, ld_dst, i, j);
  }
  // The edges: the last cols mod 8 columns of the blocked rows, then the last rows mod 8 rows.
  TransposeScalar(src, rows8, cols, ld_src, dst, ld_dst, 0, cols8);
  TransposeScalar(src, rows, cols, ld_src, dst, ld_dst, rows8, 0);
}
#pragma GCC pop_options

bool HasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

}  // namespace

void Transpose(const float* src, int rows, int cols, long ld_src, float* dst, long ld_dst) {
  static const bool avx2 = HasAvx2();
  if (avx2) {
    TransposeAvx2(src, rows, cols, ld_src, dst, ld_dst);
  } else {
    TransposeScalar(src, rows, cols, ld_src, dst, ld_dst, 0, 0);
  }
}

}  // namespace ecodrive
