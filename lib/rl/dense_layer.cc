#include "lib/rl/dense_layer.h"

#include <cblas.h>

#include <vector>

#include "lib/rl/small_gemm.h"
#include "lib/rl/transpose.h"

namespace ecodrive::dense {
namespace {

using gemm::Strided;
using gemm::StridedOut;

/// Row-major [rows, cols] storage read or written as itself.
Strided RowMajor(const float* data, int cols) { return {data, cols, 1}; }
StridedOut RowMajorOut(float* data, int cols) { return {data, cols, 1}; }

/// srcᵀ [cols, rows] of row-major src [rows, cols], in a per-thread scratch buffer: the vector
/// operand of gemm::Multiply must have contiguous rows, and the batch side is the small one.
const float* Transposed(const float* src, int rows, int cols) {
  thread_local std::vector<float> scratch;
  scratch.resize(static_cast<std::size_t>(rows) * cols);
  Transpose(src, rows, cols, scratch.data());
  return scratch.data();
}

/// C [m, n] = Pᵀ Q (row-major) for row-major P [batch, m] and Q [batch, n]: the batch is the inner
/// dimension, so the transposed operand is read in place, column-wise. The kernels vectorise
/// along C's columns; when n is narrower than a vector (a first layer's inputs, a last layer's
/// single output) and m is wider, Cᵀ = Qᵀ P is computed instead and stored transposed. Each
/// element is the same chain of multiply-adds over the batch either way (a · b = b · a), so
/// the bits are the same, without the scalar loop over narrow columns.
void BatchSumOfOuterProducts(const float* p, int m, const float* q, int n, int batch, float* c) {
  constexpr int kVectorWidth = 16;
  if (n < kVectorWidth && m > n) {
    gemm::Multiply(n, m, batch, {q, 1, n}, p, m, {c, 1, n});
  } else {
    gemm::Multiply(m, n, batch, {p, 1, m}, q, n, RowMajorOut(c, n));
  }
}

}  // namespace

void Forward(const LayerParams& layer, const float* x, int batch, bool relu, float* y) {
  const int in = layer.in, out = layer.out;
  if (batch == 1) {  // acting on one env: a matrix-vector product
    const CBLAS_TRANSPOSE t = layer.layout == WeightLayout::kOutIn ? CblasNoTrans : CblasTrans;
    const int rows = layer.layout == WeightLayout::kOutIn ? out : in;
    const int cols = layer.layout == WeightLayout::kOutIn ? in : out;
    cblas_sgemv(CblasRowMajor, t, rows, cols, 1.0f, layer.weight, cols, x, 1, 0.0f, y, 1);
    for (int j = 0; j < out; ++j) {
      const float v = y[j] + layer.bias[j];
      y[j] = relu && v < 0.0f ? 0.0f : v;  // NaN passes through, as torch::relu (divergence checks see it)
    }
    return;
  }
  // The bias and the ReLU are applied as the product is stored (the same operations, one pass).
  if (layer.layout == WeightLayout::kOutIn) {  // yᵀ [out, batch] = W [out, in] · xᵀ
    gemm::Multiply(out, batch, in, RowMajor(layer.weight, in), Transposed(x, batch, in), batch, {y, 1, out},
                   {layer.bias, /*bias_per_row=*/true, relu});
  } else {  // y [batch, out] = x [batch, in] · W [in, out]
    gemm::Multiply(batch, out, in, RowMajor(x, in), layer.weight, out, RowMajorOut(y, out),
                   {layer.bias, /*bias_per_row=*/false, relu});
  }
}

void ParameterGradients(const LayerParams& layer, const float* x, const float* delta, int batch, float* grad_weight,
                        float* grad_bias) {
  if (layer.layout == WeightLayout::kOutIn) {  // dW [out, in] = δᵀ x
    BatchSumOfOuterProducts(delta, layer.out, x, layer.in, batch, grad_weight);
  } else {  // dW [in, out] = xᵀ δ
    BatchSumOfOuterProducts(x, layer.in, delta, layer.out, batch, grad_weight);
  }
  const int out = layer.out;
  for (int j = 0; j < out; ++j) grad_bias[j] = 0.0f;
  for (int i = 0; i < batch; ++i) {
    const float* row = delta + static_cast<long>(i) * out;
    for (int j = 0; j < out; ++j) grad_bias[j] += row[j];
  }
}

void InputGradient(const LayerParams& layer, const float* delta, int batch, const float* relu_output, float* grad_x) {
  const int in = layer.in, out = layer.out;
  if (layer.layout == WeightLayout::kOutIn) {  // [batch, out] · [out, in]
    gemm::Multiply(batch, in, out, RowMajor(delta, out), layer.weight, in, RowMajorOut(grad_x, in));
  } else {  // dxᵀ [in, batch] = W [in, out] · δᵀ
    gemm::Multiply(in, batch, out, RowMajor(layer.weight, out), Transposed(delta, batch, out), batch,
                   {grad_x, 1, in});
  }
  if (relu_output == nullptr) return;
  const long n = static_cast<long>(batch) * in;
  // A select, not a conditional store: ReLU masks are ~50 % random, so a branch mispredicts
  // half the time, while the select vectorises. Zero where relu_output <= 0, as torch's
  // threshold_backward (NaN keeps its gradient).
  for (long i = 0; i < n; ++i) grad_x[i] = relu_output[i] <= 0.0f ? 0.0f : grad_x[i];
}

}  // namespace ecodrive::dense
