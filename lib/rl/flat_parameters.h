#pragma once
/// @file All parameters of a module in one contiguous buffer, so the optimiser step and the
/// soft target update (FlatAdam) are a few passes over flat memory instead of one op per tensor.

#include <cstdint>
#include <utility>
#include <vector>

#include <torch/torch.h>

namespace ecodrive {

/// Re-points every parameter of `module` into one flat float32 buffer (keeping its values)
/// and owns a same-layout gradient buffer whose per-parameter views are `grads()`.
/// The module stays an ordinary torch::nn::Module; its parameters() alias `flat()`.
class FlatParameters {
 public:
  explicit FlatParameters(torch::nn::Module& module);

  /// [numel] parameter values (shared with the module's parameters).
  const torch::Tensor& flat() const { return flat_; }
  /// [numel] gradients, laid out like flat().
  const torch::Tensor& grad_flat() const { return grad_flat_; }
  /// Views of grad_flat() shaped like the module's parameters(), in that order.
  std::vector<torch::Tensor>& grads() { return grads_; }
  int64_t numel() const { return flat_.numel(); }
  /// Element range [begin, end) of parameters()[index] in flat().
  std::pair<int64_t, int64_t> range(std::size_t index) const { return ranges_.at(index); }

 private:
  torch::Tensor flat_;
  torch::Tensor grad_flat_;
  std::vector<torch::Tensor> grads_;
  std::vector<std::pair<int64_t, int64_t>> ranges_;
};

}  // namespace ecodrive
