#include "lib/rl/small_gemm.h"

#include <immintrin.h>

#include <cmath>

#include "lib/rl/transpose.h"

namespace ecodrive::gemm {
namespace {

/// The epilogue of element (i, j) = s, in scalar code (the vector kernels' tails, the
/// portable kernel): the same operations as the vector epilogue.
inline float Finished(float s, const Epilogue& e, int i, int j) {
  if (e.bias != nullptr) s += e.bias_per_row ? e.bias[i] : e.bias[j];
  if (e.relu) s = s < 0.0f ? 0.0f : s;
  return s;
}

#pragma GCC push_options
#pragma GCC target("avx2,fma")
namespace avx2 {
struct Isa {
  using Vec = __m256;
  static constexpr int kLanes = 8;
  static constexpr int kRows = 6;  // 6 × 2 accumulators + 2 B vectors + 1 broadcast ≤ 16 registers
  static constexpr int kRowsOneVector = 8;  // a square block: a transposed result is one 8 × 8 transpose
  static constexpr int kLaneBroadcastRows = 0;  // measured: no gain with 8 lanes (LaneBroadcast unused)
  static Vec Zero() { return _mm256_setzero_ps(); }
  static Vec Load(const float* p) { return _mm256_loadu_ps(p); }
  static Vec Broadcast(const float* p) { return _mm256_broadcast_ss(p); }
  static Vec LaneBroadcast(Vec v, int q) { return _mm256_permutevar8x32_ps(v, _mm256_set1_epi32(q)); }
  static Vec Fma(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }
  static Vec Add(Vec a, Vec b) { return _mm256_add_ps(a, b); }
  static Vec Max(Vec a, Vec b) { return _mm256_max_ps(a, b); }
  static void Store(float* p, Vec v) { _mm256_storeu_ps(p, v); }
};
#include "lib/rl/small_gemm_kernel.inc"
}  // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,fma")
namespace avx512 {
struct Isa {
  using Vec = __m512;
  static constexpr int kLanes = 16;
  static constexpr int kRows = 12;  // 12 × 2 accumulators + 2 B vectors + 1 broadcast ≤ 32 registers
  static constexpr int kRowsOneVector = 16;  // square: a transposed result is four 8 × 8 transposes
  // Of 16 rows: +16–19 % on the update's [256 | 128] × 16 products (4 and 6 about equal, 8 and 12
  // slower: the shuffles then compete with the multiply-adds).
  static constexpr int kLaneBroadcastRows = 4;
  static Vec Zero() { return _mm512_setzero_ps(); }
  static Vec Load(const float* p) { return _mm512_loadu_ps(p); }
  static Vec Broadcast(const float* p) { return _mm512_set1_ps(*p); }
  static Vec LaneBroadcast(Vec v, int q) {
    return _mm512_mask_permutexvar_ps(v, static_cast<__mmask16>(0xFFFF), _mm512_set1_epi32(q), v);
  }
  static Vec Fma(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
  static Vec Add(Vec a, Vec b) { return _mm512_add_ps(a, b); }
  // Masked forms here: GCC 12's unmasked ones pass an "undefined" source that -Wall flags.
  static Vec Max(Vec a, Vec b) { return _mm512_mask_max_ps(a, static_cast<__mmask16>(0xFFFF), a, b); }
  static void Store(float* p, Vec v) { _mm512_storeu_ps(p, v); }
};
#include "lib/rl/small_gemm_kernel.inc"
}  // namespace avx512
#pragma GCC pop_options

void MultiplyPortable(int m, int n, int k, const Strided& a, const float* b, long ldb, const StridedOut& c,
                      const Epilogue& e) {
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      float s = 0.0f;
      for (int p = 0; p < k; ++p) s += a.data[i * a.row_stride + p * a.col_stride] * b[p * ldb + j];
      c.data[i * c.row_stride + j * c.col_stride] = Finished(s, e, i, j);
    }
  }
}

Kernel DetectKernel() {
  __builtin_cpu_init();  // libgcc's checks include the OS's register state (XSAVE), not only CPUID
  if (__builtin_cpu_supports("avx512f")) return Kernel::kAvx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return Kernel::kAvx2;
  return Kernel::kPortable;
}

}  // namespace

Kernel BestKernel() {
  static const Kernel best = DetectKernel();
  return best;
}

void Multiply(int m, int n, int k, Strided a, const float* b, long ldb, StridedOut c, const Epilogue& epilogue) {
  MultiplyWith(BestKernel(), m, n, k, a, b, ldb, c, epilogue);
}

void MultiplyWith(Kernel kernel, int m, int n, int k, Strided a, const float* b, long ldb, StridedOut c,
                  const Epilogue& epilogue) {
  switch (kernel) {
    case Kernel::kAvx512: {
      // 16-float vectors for the first n − n mod 16 columns, 8-float ones after them (acting
      // on 8 environments gives n = 8); both kernels give the same bits.
      const int wide = n - n % avx512::Isa::kLanes;
      avx512::MultiplyKernel(m, wide, k, a, b, ldb, c, epilogue);
      Epilogue tail = epilogue;
      if (tail.bias != nullptr && !tail.bias_per_row) tail.bias += wide;
      avx2::MultiplyKernel(m, n - wide, k, a, b + wide, ldb,
                           {c.data + wide * c.col_stride, c.row_stride, c.col_stride}, tail);
      return;
    }
    case Kernel::kAvx2: avx2::MultiplyKernel(m, n, k, a, b, ldb, c, epilogue); return;
    case Kernel::kPortable: MultiplyPortable(m, n, k, a, b, ldb, c, epilogue); return;
  }
}

}  // namespace ecodrive::gemm
