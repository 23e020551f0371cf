#pragma once
/// @file TD3 actor π(s): obs_n → hidden ReLU layers → 1 → tanh × action_max (paper Table III).

#include <random>
#include <vector>

#include <torch/torch.h>

#include "lib/rl/dense_layer.h"

namespace ecodrive {

/// Result of the actor's forward pass.
struct ActorOutput {
  torch::Tensor action;  ///< [B, 1] u_L in m/s², in [−action_max, action_max]
};

/// Activations of one forward pass kept for the hand-written backward pass
/// (`ActorImpl::ForwardTape` / `BackwardTape`). Reused across calls of the same batch size,
/// so the hot loop allocates nothing.
struct ActorTape {
  std::vector<torch::Tensor> hidden;  ///< post-ReLU activations, [B, hidden[l]]
  torch::Tensor tanh;                 ///< [B, 1] tanh of the output layer
  torch::Tensor action;               ///< [B, 1] = tanh × action_max
  torch::Tensor input;                ///< the normalised observations of the pass (not owned)
  // Backward scratch, allocated with the forward buffers: dL/dz of the output layer and
  // dL/dh (before the ReLU) of each hidden layer.
  torch::Tensor grad_out;
  std::vector<torch::Tensor> grad_hidden;
};

/// Deterministic policy network. Layer l is a torch::nn::Linear "fc<l>" (the output layer is
/// "out"); parameters() order is fc0.weight, fc0.bias, …, out.weight, out.bias.
class ActorImpl : public torch::nn::Module {
 public:
  /// @param obs_dim input size (5 or 3)  @param hidden e.g. {256, 128}
  /// @param action_max output bound in m/s²
  /// The weights are initialised by torch::nn::Linear; call ResetParameters for reproducible init.
  ActorImpl(int obs_dim, std::vector<int> hidden, double action_max);

  /// a = action_max · tanh(W_L relu(… relu(W_0 obs_n + b_0) …) + b_L); obs_n [B, obs_dim].
  ActorOutput forward(const torch::Tensor& obs_normalized);

  /// Re-initialises every weight and bias as PyTorch's Linear default,
  /// U(−1/√fan_in, 1/√fan_in), drawn from `rng` (no torch global RNG).
  void ResetParameters(std::mt19937_64& rng);

  /// Same maths as forward() without autograd (one BLAS product per layer on the parameters'
  /// storage), into the reusable `tape`; returns tape.action. obs_n: contiguous float32.
  const torch::Tensor& ForwardTape(const torch::Tensor& obs_normalized, ActorTape& tape) const;
  /// Gradients of L with respect to the parameters given dL/da = `grad_action` [B, 1], for the
  /// pass recorded in `tape`; written (overwritten, not accumulated) into `grads`, which are
  /// tensors shaped like parameters(), in parameters() order.
  void BackwardTape(ActorTape& tape, const torch::Tensor& grad_action, std::vector<torch::Tensor>& grads,
                    const dense::LayerDone& layer_done = {}) const;

  int obs_dim() const { return obs_dim_; }
  const std::vector<int>& hidden() const { return hidden_; }
  double action_max() const { return action_max_; }
  /// fc0 … fc{L−1}, out.
  const std::vector<torch::nn::Linear>& layers() const { return layers_; }

 private:
  /// Layer l's parameters as raw storage for lib/rl/dense_layer.h.
  dense::LayerParams Layer(std::size_t l) const;

  int obs_dim_;
  std::vector<int> hidden_;
  double action_max_;
  std::vector<torch::nn::Linear> layers_;
};
TORCH_MODULE(Actor);

}  // namespace ecodrive
