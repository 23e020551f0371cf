#include "lib/rl/observation_normalizer.h"

#include <stdexcept>
#include <string>

namespace ecodrive {

std::vector<int> ObservationNormalizer::StateIndices(int obs_dim) {
  if (obs_dim == 5) return {0, 1, 2, 3, 4};
  if (obs_dim == 3) return {0, 2, 3};
  throw std::invalid_argument("observation dimension must be 5 (scenario C) or 3 (scenario B), got " +
                              std::to_string(obs_dim));
}

ObservationNormalizer::ObservationNormalizer(const Td3Config& config, int obs_dim) : obs_dim_(obs_dim) {
  if (config.observation_offset.size() != 5 || config.observation_scale.size() != 5) {
    throw std::invalid_argument("td3.observation_offset / observation_scale must have 5 entries");
  }
  for (int idx : StateIndices(obs_dim)) {
    offset_.push_back(static_cast<float>(config.observation_offset[idx]));
    scale_.push_back(static_cast<float>(config.observation_scale[idx]));
    if (!(scale_.back() > 0.0f)) throw std::invalid_argument("td3.observation_scale entries must be > 0");
  }
}

torch::Tensor ObservationNormalizer::OffsetTensor() const {
  return torch::tensor(offset_, torch::kFloat32);
}

torch::Tensor ObservationNormalizer::ScaleTensor() const { return torch::tensor(scale_, torch::kFloat32); }

torch::Tensor ObservationNormalizer::Normalize(const torch::Tensor& obs) const {
  TORCH_CHECK(obs.dim() == 2 && obs.size(1) == obs_dim_, "Normalize: expected [B, ", obs_dim_, "]");
  return (obs.to(torch::kFloat32) - OffsetTensor()) / ScaleTensor();
}

}  // namespace ecodrive
