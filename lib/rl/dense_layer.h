#pragma once
/// @file Forward and backward passes of one fully connected layer over a batch, on raw float32
/// storage (the parameters' own memory), with one packing-free product (lib/rl/small_gemm.h)
/// per matrix product, or one BLAS matrix-vector product for a single row. At the paper's
/// batch of 16 the ATen operator dispatch around each product cost more than the product.
/// No LibTorch here: callers pass data pointers of their tensors.

#include <cstddef>
#include <functional>

namespace ecodrive::dense {

/// Called by a module's backward pass once layer l's parameter gradients are complete and the
/// pass no longer reads that layer's parameters (layers come top-down). The TD3 update steps
/// the layer's optimiser there, while its weights and gradients are still in cache.
using LayerDone = std::function<void(std::size_t layer)>;

/// Storage order of a layer's weight matrix (row-major).
enum class WeightLayout {
  kOutIn,  ///< [out, in], y = x Wᵀ + b (torch::nn::Linear)
  kInOut,  ///< [in, out], y = x W + b (TwinCritic's stacked weights, one critic's slice)
};

/// One layer's parameters; `weight` and `bias` ([out]) point into the module's parameters.
struct LayerParams {
  const float* weight;
  const float* bias;
  int in;
  int out;
  WeightLayout layout;
};

/// y = x W(ᵀ) + b for the row-major batch x [batch, in] into y [batch, out]; with `relu`
/// y = max(y, 0) elementwise.
void Forward(const LayerParams& layer, const float* x, int batch, bool relu, float* y);

/// Parameter gradients for dL/dy = `delta` [batch, out] at input x [batch, in]:
/// dW (laid out like the weight) = δᵀ x or xᵀ δ, db = Σ_rows δ; overwritten, not accumulated.
void ParameterGradients(const LayerParams& layer, const float* x, const float* delta, int batch, float* grad_weight,
                        float* grad_bias);

/// dL/dx = δ W(ᵀ) [batch, in] for dL/dy = `delta` [batch, out]. If `relu_output` (the
/// post-ReLU activations [batch, in] that were this layer's input) is given, the result is the
/// gradient before that ReLU: zero wherever relu_output ≤ 0.
void InputGradient(const LayerParams& layer, const float* delta, int batch, const float* relu_output, float* grad_x);

}  // namespace ecodrive::dense
