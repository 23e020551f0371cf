#include "lib/rl/flat_adam.h"

#include <cmath>

#include "lib/rl/binary_io.h"

namespace ecodrive {
namespace {

// One fused pass over memory instead of five tensor ops; compiled for AVX-512, AVX2 and a
// generic x86-64 fallback (chosen once at load time). Built without contracting a · b + c into
// fused multiply-adds (CMakeLists.txt), so every clone rounds alike and gives the same bits.
__attribute__((target_clones("avx512f", "avx2", "default"))) void AdamKernel(
    float* __restrict p, const float* __restrict g, float* __restrict m, float* __restrict v, int64_t n, float b1,
    float b2, float one_minus_b1, float one_minus_b2, float step_size, float inv_sqrt_bias2, float eps) {
  for (int64_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = b1 * m[i] + one_minus_b1 * gi;
    const float vi = b2 * v[i] + one_minus_b2 * gi * gi;
    m[i] = mi;
    v[i] = vi;
    p[i] -= step_size * mi / (std::sqrt(vi) * inv_sqrt_bias2 + eps);
  }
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

void FlatAdam::Apply(const StepConstants& c, const torch::Tensor& param_flat, const torch::Tensor& grad_flat,
                     int64_t begin, int64_t end) {
  TORCH_CHECK(param_flat.is_contiguous() && grad_flat.is_contiguous() && param_flat.numel() == exp_avg_.numel() &&
                  grad_flat.numel() == exp_avg_.numel() && 0 <= begin && begin <= end && end <= exp_avg_.numel(),
              "FlatAdam: contiguous buffers of the optimiser's size and a range inside them expected");
  AdamKernel(param_flat.data_ptr<float>() + begin, grad_flat.data_ptr<float>() + begin,
             exp_avg_.data_ptr<float>() + begin, exp_avg_sq_.data_ptr<float>() + begin, end - begin, c.b1, c.b2,
             c.one_minus_b1, c.one_minus_b2, c.step_size, c.inv_sqrt_bias2, c.eps);
}

void FlatAdam::Save(std::ostream& os) const {
  binary_io::WriteTag(os, "adam");
  binary_io::Write<std::uint64_t>(os, static_cast<std::uint64_t>(step_));
  binary_io::WriteTensor(os, exp_avg_);
  binary_io::WriteTensor(os, exp_avg_sq_);
}

void FlatAdam::Load(std::istream& is) {
  binary_io::ExpectTag(is, "adam");
  const auto step = static_cast<int64_t>(binary_io::Read<std::uint64_t>(is, "adam step"));
  binary_io::ReadTensorInto(is, exp_avg_, "adam exp_avg");
  binary_io::ReadTensorInto(is, exp_avg_sq_, "adam exp_avg_sq");
  step_ = step;
}

}  // namespace ecodrive
