#pragma once
/// @file A packing-free single-precision matrix product for the TD3 update's small shapes
/// (one side is the batch of 16). OpenBLAS copies ("packs") both operands before every product
/// on its AVX2 kernels; at these sizes the copies and its per-call set-up cost about a quarter
/// of each product. Here one operand is read in place as vectors, the other as scalars
/// broadcast from any strides, and a block of the result stays in registers over the whole
/// inner dimension (6 × 16 with AVX2, 12 × 32 with AVX-512). No LibTorch here.

namespace ecodrive::gemm {

/// A matrix read element-wise: element (i, j) is data[i * row_stride + j * col_stride].
struct Strided {
  const float* data;
  long row_stride;
  long col_stride;
};

/// A matrix written element-wise, with the same addressing.
struct StridedOut {
  float* data;
  long row_stride;
  long col_stride;
};

/// What happens to each element of A · B on its way to C, while it is still in a register:
/// + bias[i] (bias_per_row) or + bias[j], then, with relu, max(·, 0) (NaN and −0 pass, as
/// `v < 0 ? 0 : v`). Each is one IEEE operation, so C is bitwise what adding the bias and
/// clamping afterwards would give, without a second pass over C.
struct Epilogue {
  const float* bias = nullptr;
  bool bias_per_row = false;
  bool relu = false;
};

/// C = A · B for A [m, k] (any strides), B [k, n] row-major with leading dimension ldb (rows
/// contiguous), C [m, n] (any strides; fastest with col_stride 1), then the epilogue. C is
/// overwritten. Runs BestKernel().
void Multiply(int m, int n, int k, Strided a, const float* b, long ldb, StridedOut c, const Epilogue& epilogue = {});

/// The kernels. kAvx512 and kAvx2 compute every C(i, j) as the same chain of fused
/// multiply-adds over p = 0 … k−1 in increasing order, so their results are bitwise equal, and
/// do not depend on m, n or the blocking. kPortable (CPUs without AVX2/FMA) sums in the same
/// order with separate multiplies and adds.
enum class Kernel { kPortable, kAvx2, kAvx512 };

/// The fastest kernel this CPU and OS support (AVX-512 F, else AVX2 with FMA, else portable).
Kernel BestKernel();

/// Multiply with a given kernel, which the CPU must support (for tests and benchmarks).
void MultiplyWith(Kernel kernel, int m, int n, int k, Strided a, const float* b, long ldb, StridedOut c,
                  const Epilogue& epilogue = {});

}  // namespace ecodrive::gemm
