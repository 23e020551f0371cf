#include "lib/rl/flat_adam.h"

#include <cmath>

#include "lib/rl/tensor_io.h"

namespace ecodrive {
namespace {

// One fused pass over memory instead of five tensor ops; compiled for AVX-512, AVX2 and a
// generic x86-64 fallback (chosen once at load time). Built without contracting a · b + c into
// fused multiply-adds (CMakeLists.txt), so every clone rounds alike and gives the same bits.
// With a target `t`, the soft (Polyak) target update θ' ← θ' + τ (θ − θ') follows each element's
// step in the same pass, while the stepped θ is in a register.
template <bool kMoveTarget>
__attribute__((always_inline)) inline void AdamLoop(float* __restrict p, const float* __restrict g,
                                                    float* __restrict m, float* __restrict v, float* __restrict t,
                                                    int64_t n, const FlatAdam::StepConstants& c, float tau) {
  const float b1 = c.b1, b2 = c.b2, one_minus_b1 = c.one_minus_b1, one_minus_b2 = c.one_minus_b2;
  const float step_size = c.step_size, inv_sqrt_bias2 = c.inv_sqrt_bias2, eps = c.eps;
  for (int64_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = b1 * m[i] + one_minus_b1 * gi;
    const float vi = b2 * v[i] + one_minus_b2 * gi * gi;
    m[i] = mi;
    v[i] = vi;
    const float pi = p[i] - step_size * mi / (std::sqrt(vi) * inv_sqrt_bias2 + eps);
    p[i] = pi;
    if constexpr (kMoveTarget) t[i] += tau * (pi - t[i]);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void AdamKernel(float* p, const float* g, float* m,
                                                                             float* v, int64_t n,
                                                                             const FlatAdam::StepConstants& c) {
  AdamLoop<false>(p, g, m, v, nullptr, n, c, 0.0f);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void AdamAndSoftUpdateKernel(
    float* p, const float* g, float* m, float* v, float* t, int64_t n, const FlatAdam::StepConstants& c, float tau) {
  AdamLoop<true>(p, g, m, v, t, n, c, tau);
}

}  // namespace

FlatAdam::FlatAdam(int64_t numel, AdamOptions options)
    : options_(options), exp_avg_(torch::zeros({numel})), exp_avg_sq_(torch::zeros({numel})) {}

void FlatAdam::Step(const torch::Tensor& param_flat, const torch::Tensor& grad_flat) {
  Apply(BeginStep(), param_flat, grad_flat, 0, exp_avg_.numel());
}

FlatAdam::StepConstants FlatAdam::BeginStep() {
  ++step_;
  const double bias1 = 1.0 - std::pow(options_.beta1, static_cast<double>(step_));
  const double bias2 = 1.0 - std::pow(options_.beta2, static_cast<double>(step_));
  return {static_cast<float>(options_.beta1),
          static_cast<float>(options_.beta2),
          static_cast<float>(1.0 - options_.beta1),
          static_cast<float>(1.0 - options_.beta2),
          static_cast<float>(options_.lr / bias1),
          static_cast<float>(1.0 / std::sqrt(bias2)),
          static_cast<float>(options_.eps)};
}

namespace {

void CheckRange(const torch::Tensor& buffer, int64_t numel, int64_t begin, int64_t end) {
  TORCH_CHECK(buffer.is_contiguous() && buffer.scalar_type() == torch::kFloat32 && buffer.numel() == numel &&
                  0 <= begin && begin <= end && end <= numel,
              "FlatAdam: contiguous float32 buffers of the optimiser's size and a range inside them expected");
}

}  // namespace

void FlatAdam::Apply(const StepConstants& c, const torch::Tensor& param_flat, const torch::Tensor& grad_flat,
                     int64_t begin, int64_t end) {
  for (const auto* t : {&param_flat, &grad_flat}) CheckRange(*t, exp_avg_.numel(), begin, end);
  AdamKernel(param_flat.data_ptr<float>() + begin, grad_flat.data_ptr<float>() + begin,
             exp_avg_.data_ptr<float>() + begin, exp_avg_sq_.data_ptr<float>() + begin, end - begin, c);
}

void FlatAdam::ApplyAndSoftUpdate(const StepConstants& c, const torch::Tensor& param_flat,
                                  const torch::Tensor& grad_flat, const torch::Tensor& target_flat, double tau,
                                  int64_t begin, int64_t end) {
  for (const auto* t : {&param_flat, &grad_flat, &target_flat}) CheckRange(*t, exp_avg_.numel(), begin, end);
  AdamAndSoftUpdateKernel(param_flat.data_ptr<float>() + begin, grad_flat.data_ptr<float>() + begin,
                          exp_avg_.data_ptr<float>() + begin, exp_avg_sq_.data_ptr<float>() + begin,
                          target_flat.data_ptr<float>() + begin, end - begin, c, static_cast<float>(tau));
}

void FlatAdam::Save(std::ostream& os) const {
  binary_io::WriteTag(os, "adam");
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(step_));
  tensor_io::WriteTensor(os, exp_avg_);
  tensor_io::WriteTensor(os, exp_avg_sq_);
}

void FlatAdam::Load(std::istream& is) {
  binary_io::ExpectTag(is, "adam");
  const auto step = static_cast<int64_t>(binary_io::Read<std::uint64_t>(is, "adam step"));
  tensor_io::ReadTensorInto(is, exp_avg_, "adam exp_avg");
  tensor_io::ReadTensorInto(is, exp_avg_sq_, "adam exp_avg_sq");
  step_ = step;
}

}  // namespace ecodrive
