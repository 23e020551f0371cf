#include "lib/rl/dense_layer.h"

#include <cblas.h>

namespace ecodrive::dense {

void Forward(const LayerParams& layer, const float* x, int batch, bool relu, float* y) {
  const int in = layer.in, out = layer.out;
  if (batch == 1) {  // acting on one env: a matrix-vector product, without GEMM's packing of W
    const CBLAS_TRANSPOSE t = layer.layout == WeightLayout::kOutIn ? CblasNoTrans : CblasTrans;
    const int rows = layer.layout == WeightLayout::kOutIn ? out : in;
    const int cols = layer.layout == WeightLayout::kOutIn ? in : out;
    cblas_sgemv(CblasRowMajor, t, rows, cols, 1.0f, layer.weight, cols, x, 1, 0.0f, y, 1);
  } else if (layer.layout == WeightLayout::kOutIn) {
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, batch, out, in, 1.0f, x, in, layer.weight, in, 0.0f, y, out);
  } else {
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, batch, out, in, 1.0f, x, in, layer.weight, out, 0.0f, y,
                out);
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
  if (layer.layout == WeightLayout::kOutIn) {  // dW [out, in] = δᵀ x
    cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, out, in, batch, 1.0f, delta, out, x, in, 0.0f, grad_weight,
                in);
  } else {  // dW [in, out] = xᵀ δ
    cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, in, out, batch, 1.0f, x, in, delta, out, 0.0f, grad_weight,
                out);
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
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, batch, in, out, 1.0f, delta, out, layer.weight, in, 0.0f,
                grad_x, in);
  } else {  // [batch, out] · [in, out]ᵀ
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, batch, in, out, 1.0f, delta, out, layer.weight, out, 0.0f,
                grad_x, in);
  }
  if (relu_output == nullptr) return;
  const long n = static_cast<long>(batch) * in;
  // A select, not a conditional store: ReLU masks are ~50 % random, so a branch mispredicts
  // half the time, while the select vectorises. Zero where relu_output <= 0, as torch's
  // threshold_backward (NaN keeps its gradient).
  for (long i = 0; i < n; ++i) grad_x[i] = relu_output[i] <= 0.0f ? 0.0f : grad_x[i];
}

}  // namespace ecodrive::dense
