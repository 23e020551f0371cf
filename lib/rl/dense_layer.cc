#include "lib/rl/dense_layer.h"

#include <cblas.h>

#include <vector>

#include "lib/rl/small_gemm.h"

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
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) scratch[static_cast<std::size_t>(j) * rows + i] = src[static_cast<long>(i) * cols + j];
  }
  return scratch.data();
}

}  // namespace

void Forward(const LayerParams& layer, const float* x, int batch, bool relu, float* y) {
  const int in = layer.in, out = layer.out;
  if (batch == 1) {  // acting on one env: a matrix-vector product
    const CBLAS_TRANSPOSE t = layer.layout == WeightLayout::kOutIn ? CblasNoTrans : CblasTrans;
    const int rows = layer.layout == WeightLayout::kOutIn ? out : in;
    const int cols = layer.layout == WeightLayout::kOutIn ? in : out;
    cblas_sgemv(CblasRowMajor, t, rows, cols, 1.0f, layer.weight, cols, x, 1, 0.0f, y, 1);
  } else if (layer.layout == WeightLayout::kOutIn) {  // yᵀ [out, batch] = W [out, in] · xᵀ
    gemm::Multiply(out, batch, in, RowMajor(layer.weight, in), Transposed(x, batch, in), batch, {y, 1, out});
  } else {  // y [batch, out] = x [batch, in] · W [in, out]
    gemm::Multiply(batch, out, in, RowMajor(x, in), layer.weight, out, RowMajorOut(y, out));
  }
  const float* b = layer.bias;
  for (int i = 0; i < batch; ++i) {
    float* row = y + static_cast<long>(i) * out;
    if (relu) {
      for (int j = 0; j < out; ++j) {
        const float v = row[j] + b[j];
        row[j] = v < 0.0f ? 0.0f : v;  // NaN passes through, as torch::relu (divergence checks see it)
      }
    } else {
      for (int j = 0; j < out; ++j) row[j] += b[j];
    }
  }
}

void ParameterGradients(const LayerParams& layer, const float* x, const float* delta, int batch, float* grad_weight,
                        float* grad_bias) {
  const int in = layer.in, out = layer.out;
  // The batch is the inner dimension: the transposed operand is read in place, column-wise.
  if (layer.layout == WeightLayout::kOutIn) {  // dW [out, in] = δᵀ x
    gemm::Multiply(out, in, batch, {delta, 1, out}, x, in, RowMajorOut(grad_weight, in));
  } else {  // dW [in, out] = xᵀ δ
    gemm::Multiply(in, out, batch, {x, 1, in}, delta, out, RowMajorOut(grad_weight, out));
  }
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
