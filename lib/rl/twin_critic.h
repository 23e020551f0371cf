#pragma once
/// @file TD3's twin critics Q1, Q2 in one module with stacked weights (one parameter per layer
/// for both critics; the autograd forward is one baddbmm per layer, the hand-written passes one
/// BLAS product per layer and critic on the parameters' storage).

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "lib/rl/dense_layer.h"

namespace ecodrive {

/// Result of the twin critics' forward pass.
struct TwinCriticOutput {
  torch::Tensor q1;  ///< [B, 1]
  torch::Tensor q2;  ///< [B, 1]
};

/// Activations of one stacked forward pass, kept for the hand-written backward pass.
struct TwinCriticTape {
  torch::Tensor input;                ///< [B, obs_dim + 1], shared by both critics (not owned)
  std::vector<torch::Tensor> hidden;  ///< post-ReLU, [2, B, hidden[l]]
  torch::Tensor q;                    ///< [2, B, 1]
  std::vector<torch::Tensor> grad_hidden;  ///< backward scratch, [2, B, hidden[l]]
};

/// Activations of a pass through critic 1 alone (for the actor's gradient dQ1/da).
struct CriticInputGradTape {
  std::vector<torch::Tensor> hidden;  ///< [B, hidden[l]]
  torch::Tensor q1;                   ///< [B, 1]
  torch::Tensor grad_action;          ///< [B, 1] dL/da of the last backward
  std::vector<torch::Tensor> grad_hidden;  ///< backward scratch, [B, hidden[l]]
};

/// Two independent critics Q_k(s, a) = W_L relu(… relu(W_0 [obs_n, a] + b_0) …) + b_L, k = 1, 2,
/// each (obs_dim + 1) → hidden… → 1 with ReLU. Parameters are stacked per layer:
/// "w<l>" [2, in, out] and "b<l>" [2, 1, out] (index 0 = Q1, 1 = Q2);
/// parameters() order is w0, b0, w1, b1, …. The action enters as u_L in m/s² (unscaled).
class TwinCriticImpl : public torch::nn::Module {
 public:
  /// The weights are zero until ResetParameters.
  TwinCriticImpl(int obs_dim, std::vector<int> hidden);

  /// obs_n [B, obs_dim], action [B, 1] → {Q1, Q2}.
  TwinCriticOutput forward(const torch::Tensor& obs_normalized, const torch::Tensor& action);
  /// input = [obs_n, a] as [B, obs_dim + 1] → [2, B, 1] (autograd-capable).
  torch::Tensor ForwardStacked(const torch::Tensor& input);

  /// Each critic's layer as PyTorch's Linear default: U(−1/√fan_in, 1/√fan_in) from `rng`.
  void ResetParameters(std::mt19937_64& rng);

  /// Stacked forward without autograd; input contiguous float32 [B, obs_dim + 1]; returns
  /// tape.q [2, B, 1].
  const torch::Tensor& ForwardTape(const torch::Tensor& input, TwinCriticTape& tape) const;
  /// Parameter gradients given dL/dq = `grad_q` [2, B, 1], overwriting `grads`
  /// (shaped like parameters(), same order).
  void BackwardTape(TwinCriticTape& tape, const torch::Tensor& grad_q, std::vector<torch::Tensor>& grads) const;

  // ForwardTape / BackwardTape per critic, so that Q1 and Q2 can run on two threads:
  // BeginTape (sizes the tape, on the owning thread), then ForwardOne(k) / BackwardOne(k) for
  // k = 0, 1 in any order or at the same time. Critic k writes only its halves of the tape and
  // of `grads`.
  void BeginTape(const torch::Tensor& input, TwinCriticTape& tape) const;
  void ForwardOne(int k, TwinCriticTape& tape) const;
  void BackwardOne(int k, TwinCriticTape& tape, const torch::Tensor& grad_q, std::vector<torch::Tensor>& grads,
                   const dense::LayerDone& layer_done = {}) const;
  /// Element ranges [begin, end) of critic k's parameters in the concatenation of
  /// parameters() (FlatParameters' layout): the k-th half of every stacked parameter.
  std::vector<std::pair<int64_t, int64_t>> ParameterRanges(int k) const;

  /// Q1 alone on input [B, obs_dim + 1]; returns tape.q1 [B, 1].
  const torch::Tensor& ForwardQ1Tape(const torch::Tensor& input, CriticInputGradTape& tape) const;
  /// dL/da [B, 1] for the Q1 pass in `tape` given dL/dQ1 = `grad_q1` [B, 1]; returns tape.grad_action.
  const torch::Tensor& BackwardQ1ToAction(CriticInputGradTape& tape, const torch::Tensor& grad_q1) const;

  int obs_dim() const { return obs_dim_; }
  const std::vector<int>& hidden() const { return hidden_; }
  const std::vector<torch::Tensor>& weights() const { return weights_; }
  const std::vector<torch::Tensor>& biases() const { return biases_; }

 private:
  /// Layer l of critic k (0 = Q1) as raw storage for lib/rl/dense_layer.h.
  dense::LayerParams Layer(std::size_t l, int k) const;

  int obs_dim_;
  std::vector<int> hidden_;
  std::vector<torch::Tensor> weights_;  // [2, in, out]
  std::vector<torch::Tensor> biases_;   // [2, 1, out]
};
TORCH_MODULE(TwinCritic);

}  // namespace ecodrive
