#pragma once
/// @file Reproducible weight initialisation from an explicit generator.

#include <random>

#include <torch/torch.h>

namespace ecodrive {

/// Fills a float32 tensor in place with U(−bound, bound) drawn from `rng` in row-major order
/// (PyTorch's default Linear init uses bound = 1/√fan_in for weights and biases).
inline void FillUniform(torch::Tensor& t, double bound, std::mt19937_64& rng) {
  torch::NoGradGuard no_grad;
  torch::Tensor tmp = torch::empty(t.sizes(), torch::kFloat32);
  std::uniform_real_distribution<double> u(-bound, bound);
  float* p = tmp.data_ptr<float>();
  for (int64_t i = 0; i < tmp.numel(); ++i) p[i] = static_cast<float>(u(rng));
  t.copy_(tmp);
}

}  // namespace ecodrive
