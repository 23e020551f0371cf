#pragma once
/// @file Observation normalisation owned by the agent (SPEC §7): callers pass physical
/// observations, the networks see obs_n = (obs − offset) / scale.

#include <vector>

#include <torch/torch.h>

#include "lib/config/td3_config.h"

namespace ecodrive {

/// Per-entry affine normalisation of an observation row.
///
/// Scenario C (obs_dim 5): [s_pc, s_ch, v_p − v_c, v_c, v_h] in (m, m, m/s, m/s, m/s).
/// Scenario B (obs_dim 3): [s_pc, v_p − v_c, v_c], using entries 0, 2, 3 of the config's
/// 5-vectors `observation_offset` / `observation_scale`. Arithmetic is float32,
/// subtract-then-divide, identical in the C++ agent and the exported TorchScript policy.
class ObservationNormalizer {
 public:
  /// @throws std::invalid_argument unless obs_dim is 3 or 5 and the config vectors have 5 entries.
  ObservationNormalizer(const Td3Config& config, int obs_dim);

  int obs_dim() const { return obs_dim_; }
  /// Offsets / scales in observation order (obs_dim entries).
  const std::vector<float>& offset() const { return offset_; }
  const std::vector<float>& scale() const { return scale_; }

  /// Indices into the SPEC §7 five-vector used for this obs_dim: {0,1,2,3,4} or {0,2,3}.
  static std::vector<int> StateIndices(int obs_dim);

  /// out[i] = (in[i] − offset[i]) / scale[i] for one row of obs_dim floats (in == out allowed).
  void NormalizeRow(const float* in, float* out) const {
    for (int i = 0; i < obs_dim_; ++i) out[i] = (in[i] - offset_[i]) / scale_[i];
  }
  /// [B, obs_dim] float32 physical → normalised (new tensor).
  torch::Tensor Normalize(const torch::Tensor& obs) const;
  /// offset / scale as float32 tensors of shape [obs_dim] (for export).
  torch::Tensor OffsetTensor() const;
  torch::Tensor ScaleTensor() const;

 private:
  int obs_dim_;
  std::vector<float> offset_;
  std::vector<float> scale_;
};

}  // namespace ecodrive
