#pragma once
/// @file A packing-free single-precision matrix product for the TD3 update's small shapes
/// (one side is the batch of 16). OpenBLAS copies ("packs") both operands before every product
/// on its AVX2 kernels; at these sizes the copies and its per-call set-up cost about a quarter
/// of each product. Here one operand is read in place as 8-float vectors, the other as scalars
/// broadcast from any strides, and a 6 × 16 block of the result stays in registers over the
/// whole inner dimension. No LibTorch here.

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

/// C = A · B for A [m, k] (any strides), B [k, n] row-major with leading dimension ldb (rows
/// contiguous), C [m, n] (any strides; fastest with col_stride 1). C is overwritten. Every
/// C(i, j) is the sum over p = 0 … k−1 in increasing order, in single precision with fused
/// multiply-adds where the CPU has them, so results do not depend on m, n or the blocking.
void Multiply(int m, int n, int k, Strided a, const float* b, long ldb, StridedOut c);

/// True if Multiply runs the AVX2/FMA kernel on this CPU (else a portable loop of the same
/// order of operations, without fused multiply-adds).
bool HasVectorKernel();

}  // namespace ecodrive::gemm
