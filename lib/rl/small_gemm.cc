#include "lib/rl/small_gemm.h"

#include <immintrin.h>

#include <cmath>

namespace ecodrive::gemm {
namespace {

constexpr int kRows = 6;  // 6 rows × 2 vectors = 12 accumulators + 2 B vectors + 1 broadcast ≤ 16 ymm

/// C(i0 … i0+MR−1, j0 … j0+8·V−1) = A(rows, :) · B(:, cols), kept in registers over all of k.
template <int MR, int V>
__attribute__((target("avx2,fma"))) inline void VectorBlock(int k, const Strided& a, int i0, const float* b,
                                                             long ldb, int j0, const StridedOut& c) {
  // Fully unrolled, so that the accumulators live in registers (an indexed array would spill).
  __m256 acc[MR][V];
#pragma GCC unroll 8
  for (int r = 0; r < MR; ++r) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) acc[r][v] = _mm256_setzero_ps();
  }
  const float* bp = b + j0;
  const float* ap = a.data + i0 * a.row_stride;
  for (int p = 0; p < k; ++p, bp += ldb, ap += a.col_stride) {
    __m256 bv[V];
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) bv[v] = _mm256_loadu_ps(bp + 8 * v);
#pragma GCC unroll 8
    for (int r = 0; r < MR; ++r) {
      const __m256 ar = _mm256_broadcast_ss(ap + r * a.row_stride);
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) acc[r][v] = _mm256_fmadd_ps(ar, bv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 8
  for (int r = 0; r < MR; ++r) {
    float* out = c.data + (i0 + r) * c.row_stride + j0 * c.col_stride;
    if (c.col_stride == 1) {
      for (int v = 0; v < V; ++v) _mm256_storeu_ps(out + 8 * v, acc[r][v]);
    } else {  // a transposed result: scattered, once per block (k products per element)
      alignas(32) float row[8 * V];
      for (int v = 0; v < V; ++v) _mm256_store_ps(row + 8 * v, acc[r][v]);
      for (int j = 0; j < 8 * V; ++j) out[j * c.col_stride] = row[j];
    }
  }
}

template <int V>
__attribute__((target("avx2,fma"))) void VectorColumns(int m, int k, const Strided& a, const float* b, long ldb,
                                                       int j0, const StridedOut& c) {
  int i = 0;
  for (; i + kRows <= m; i += kRows) VectorBlock<kRows, V>(k, a, i, b, ldb, j0, c);
  switch (m - i) {
    case 5: VectorBlock<5, V>(k, a, i, b, ldb, j0, c); break;
    case 4: VectorBlock<4, V>(k, a, i, b, ldb, j0, c); break;
    case 3: VectorBlock<3, V>(k, a, i, b, ldb, j0, c); break;
    case 2: VectorBlock<2, V>(k, a, i, b, ldb, j0, c); break;
    case 1: VectorBlock<1, V>(k, a, i, b, ldb, j0, c); break;
    default: break;
  }
}

/// Column j of C (one of the last n mod 8), eight rows at a time: eight independent chains of
/// fused multiply-adds, in the same order of operations as the vector blocks.
__attribute__((target("avx2,fma"))) void ScalarColumn(int m, int k, const Strided& a, const float* b, long ldb, int j,
                                                      const StridedOut& c) {
  constexpr int kChains = 8;
  int i = 0;
  for (; i + kChains <= m; i += kChains) {
    float s[kChains] = {};
    for (int p = 0; p < k; ++p) {
      const float bp = b[p * ldb + j];
#pragma GCC unroll 8
      for (int r = 0; r < kChains; ++r) s[r] = std::fma(a.data[(i + r) * a.row_stride + p * a.col_stride], bp, s[r]);
    }
#pragma GCC unroll 8
    for (int r = 0; r < kChains; ++r) c.data[(i + r) * c.row_stride + j * c.col_stride] = s[r];
  }
  for (; i < m; ++i) {
    float s = 0.0f;
    for (int p = 0; p < k; ++p) s = std::fma(a.data[i * a.row_stride + p * a.col_stride], b[p * ldb + j], s);
    c.data[i * c.row_stride + j * c.col_stride] = s;
  }
}

__attribute__((target("avx2,fma"))) void MultiplyAvx2(int m, int n, int k, const Strided& a, const float* b,
                                                      long ldb, const StridedOut& c) {
  int j = 0;
  for (; j + 16 <= n; j += 16) VectorColumns<2>(m, k, a, b, ldb, j, c);
  for (; j + 8 <= n; j += 8) VectorColumns<1>(m, k, a, b, ldb, j, c);
  for (; j < n; ++j) ScalarColumn(m, k, a, b, ldb, j, c);
}

void MultiplyPortable(int m, int n, int k, const Strided& a, const float* b, long ldb, const StridedOut& c) {
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      float s = 0.0f;
      for (int p = 0; p < k; ++p) s += a.data[i * a.row_stride + p * a.col_stride] * b[p * ldb + j];
      c.data[i * c.row_stride + j * c.col_stride] = s;
    }
  }
}

}  // namespace

bool HasVectorKernel() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  }();
  return has;
}

void Multiply(int m, int n, int k, Strided a, const float* b, long ldb, StridedOut c) {
  if (HasVectorKernel()) {
    MultiplyAvx2(m, n, k, a, b, ldb, c);
  } else {
    MultiplyPortable(m, n, k, a, b, ldb, c);
  }
}

}  // namespace ecodrive::gemm
