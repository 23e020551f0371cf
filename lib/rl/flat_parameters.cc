#include "lib/rl/flat_parameters.h"

namespace ecodrive {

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
