#pragma once
/// @file Adam (Kingma & Ba 2015, as torch.optim.Adam without weight decay / amsgrad) on one
/// flat parameter buffer, fused into a single pass over memory.

#include <cstdint>
#include <iosfwd>

#include <torch/torch.h>

namespace ecodrive {

/// Adam hyperparameters (PyTorch defaults except the learning rate).
struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

/// Optimiser state for a flat parameter vector θ ∈ R^n. One Step with gradient g does
///   t ← t + 1, m ← β1 m + (1 − β1) g, v ← β2 v + (1 − β2) g²,
///   θ ← θ − (lr / (1 − β1^t)) · m / (√v / √(1 − β2^t) + ε).
/// The first step therefore moves each θ_i by exactly −lr · g_i / (|g_i| + ε).
/// The update is elementwise, so a step may also be applied range by range (e.g. by two
/// threads): BeginStep, then Apply over ranges covering [0, n) once each; the result is
/// bitwise that of Step.
class FlatAdam {
 public:
  FlatAdam(int64_t numel, AdamOptions options);

  /// In-place update of `param_flat` (contiguous float32 [n]) with `grad_flat` [n].
  void Step(const torch::Tensor& param_flat, const torch::Tensor& grad_flat);

  /// The float constants of one step t (bias corrections included).
  struct StepConstants {
    float b1, b2, one_minus_b1, one_minus_b2, step_size, inv_sqrt_bias2, eps;
  };
  /// t ← t + 1; returns step t's constants for Apply.
  StepConstants BeginStep();
  /// Step t on elements [begin, end) of `param_flat` with `grad_flat` (as Step's buffers).
  /// Thread-safe for disjoint ranges.
  void Apply(const StepConstants& step, const torch::Tensor& param_flat, const torch::Tensor& grad_flat,
             int64_t begin, int64_t end);
  /// Apply, then on the same elements the soft target update θ' ← θ' + τ (θ − θ') of
  /// `target_flat` (laid out like param_flat) towards the stepped θ, in one pass over memory.
  void ApplyAndSoftUpdate(const StepConstants& step, const torch::Tensor& param_flat, const torch::Tensor& grad_flat,
                          const torch::Tensor& target_flat, double tau, int64_t begin, int64_t end);

  int64_t step_count() const { return step_; }
  const torch::Tensor& exp_avg() const { return exp_avg_; }
  const torch::Tensor& exp_avg_sq() const { return exp_avg_sq_; }
  const AdamOptions& options() const { return options_; }

  /// Step counter, m and v (the options come from the config and are not stored).
  void Save(std::ostream& os) const;
  /// @throws CheckpointError on a truncated stream or a size mismatch.
  void Load(std::istream& is);

 private:
  AdamOptions options_;
  int64_t step_ = 0;
  torch::Tensor exp_avg_;
  torch::Tensor exp_avg_sq_;
};

}  // namespace ecodrive
