#include "lib/rl/flat_parameters.h"

namespace ecodrive {
namespace {

__attribute__((target_clones("avx512f", "avx2", "default"))) void SoftUpdateKernel(float* __restrict t,
                                                                       const float* __restrict s, int64_t n,
                                                                       float tau) {
  for (int64_t i = 0; i < n; ++i) t[i] += tau * (s[i] - t[i]);
}

}  // namespace

void SoftUpdate(const torch::Tensor& target, const torch::Tensor& source, double tau, int64_t begin, int64_t end) {
  TORCH_CHECK(target.is_contiguous() && source.is_contiguous() && target.numel() == source.numel() &&
                  target.scalar_type() == torch::kFloat32 && source.scalar_type() == torch::kFloat32 &&
                  0 <= begin && begin <= end && end <= target.numel(),
              "SoftUpdate: contiguous float32 buffers of equal size and a range inside them expected");
  SoftUpdateKernel(target.data_ptr<float>() + begin, source.data_ptr<float>() + begin, end - begin,
                   static_cast<float>(tau));
}

FlatParameters::FlatParameters(torch::nn::Module& module) {
  std::vector<torch::Tensor> params = module.parameters();
  int64_t total = 0;
  for (const auto& p : params) {
    TORCH_CHECK(p.scalar_type() == torch::kFloat32, "FlatParameters: float32 parameters only");
    total += p.numel();
  }
  flat_ = torch::empty({total}, torch::kFloat32);
  grad_flat_ = torch::zeros({total}, torch::kFloat32);
  torch::NoGradGuard no_grad;
  int64_t offset = 0;
  for (auto& p : params) {
    const int64_t n = p.numel();
    torch::Tensor slot = flat_.narrow(0, offset, n).view(p.sizes());
    slot.copy_(p);
    p.set_data(slot);  // the parameter now aliases its slot of flat_
    grads_.push_back(grad_flat_.narrow(0, offset, n).view(p.sizes()));
    ranges_.emplace_back(offset, offset + n);
    offset += n;
  }
}

}  // namespace ecodrive
