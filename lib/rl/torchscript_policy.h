#pragma once
/// @file TorchScript export of the trained actor and a loader that evaluates exported policies
/// (for `ecodrive export`, `simulate` and evaluation; loads in C++ and Python alike).

#include <string>
#include <vector>

#include <torch/script.h>
#include <torch/torch.h>

#include "lib/rl/actor.h"
#include "lib/rl/observation_normalizer.h"

namespace ecodrive {

class Td3Agent;

/// Metadata that travels with an exported policy (module attributes and `metadata.json`).
struct PolicyMetadata {
  std::vector<std::string> state_names;  ///< SPEC §7 order
  std::vector<std::string> state_units;
  std::string algorithm;                 ///< train.algorithm of the run, e.g. rmpc_rl or rl
  std::string config_hash;               ///< hash of the resolved training config
};

/// SPEC §7 names/units for obs_dim 5 ([s_pc, s_ch, v_p − v_c, v_c, v_h]) or 3 ([s_pc, v_p − v_c, v_c]).
PolicyMetadata MakePolicyMetadata(int obs_dim, const std::string& algorithm, const std::string& config_hash);

/// Builds the scripted policy: `forward(state: Tensor[B, obs_dim]) -> Tensor[B, 1]` computing
/// action_max · tanh(actor((state − offset) / scale)) on RAW physical states, in m/s².
/// Weights are copied (parameters w<l>, b<l> with PyTorch Linear layout [out, in]); buffers
/// obs_offset / obs_scale; attributes obs_dim (int), action_max (float), state_names,
/// state_units (List[str]), algorithm, config_hash, weights_checksum (str).
torch::jit::Module BuildPolicyModule(const Actor& actor, const ObservationNormalizer& normalizer,
                                     const PolicyMetadata& metadata);

/// FNV-1a 64 (lib/core/checksum.h), as 16 hex digits, of the module's parameters and buffers
/// (recursively) sorted by dotted name: for each, the name, a NUL byte, then the tensor's raw
/// contiguous bytes. Stored at export as the attribute `weights_checksum` and compared at load,
/// so that damaged weights (a flipped bit) are refused; python/ecodrive/policy.py computes the
/// same value.
std::string PolicyWeightsChecksum(const torch::jit::Module& module);

/// Writes BuildPolicyModule(...) to `path` (torch::jit save format), with the metadata also as
/// the extra file "metadata.json". @throws std::runtime_error if the file cannot be written.
void ExportPolicy(const Actor& actor, const ObservationNormalizer& normalizer, const PolicyMetadata& metadata,
                  const std::string& path);
/// Convenience: exports the agent's online actor with its normaliser.
void ExportPolicy(const Td3Agent& agent, const PolicyMetadata& metadata, const std::string& path);

/// A policy loaded from an exported TorchScript file (torch::jit::load).
class TorchScriptPolicy {
 public:
  /// @throws std::runtime_error naming `path` if it cannot be loaded, lacks the attributes, has
  /// non-finite weights or weights that differ from its `weights_checksum` (files exported
  /// before the checksum existed carry none and are loaded unchecked).
  explicit TorchScriptPolicy(const std::string& path);

  /// states [B, obs_dim] (physical, any float dtype) → accelerations [B, 1] float32, m/s².
  torch::Tensor Act(const torch::Tensor& states);
  /// Row-major count × obs_dim floats → count accelerations.
  void Act(const float* states, int count, float* actions);

  int obs_dim() const { return obs_dim_; }
  double action_max() const { return action_max_; }
  const PolicyMetadata& metadata() const { return metadata_; }
  /// The stored "metadata.json" (empty if absent).
  const std::string& metadata_json() const { return metadata_json_; }

 private:
  torch::jit::Module module_;
  int obs_dim_ = 0;
  double action_max_ = 0.0;
  PolicyMetadata metadata_;
  std::string metadata_json_;
};

}  // namespace ecodrive
