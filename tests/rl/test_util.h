#pragma once
// Helpers shared by the rl tests.

#include <vector>

#include <torch/torch.h>

#include "lib/config/td3_config.h"
#include "lib/rl/actor.h"
#include "lib/rl/twin_critic.h"

namespace ecodrive {
namespace testing_rl {

/// Deep copy of an actor's parameters into a fresh, independent module.
inline Actor CopyActor(const Actor& a) {
  Actor c(a->obs_dim(), a->hidden(), a->action_max());
  torch::NoGradGuard g;
  auto src = a->parameters();
  auto dst = c->parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  return c;
}

inline TwinCritic CopyCritic(const TwinCritic& a) {
  TwinCritic c(a->obs_dim(), a->hidden());
  torch::NoGradGuard g;
  auto src = a->parameters();
  auto dst = c->parameters();
  for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  return c;
}

/// All parameters of a module concatenated (a copy).
inline torch::Tensor Flatten(const torch::nn::Module& m) {
  std::vector<torch::Tensor> parts;
  for (const auto& p : m.parameters()) parts.push_back(p.detach().reshape({-1}).clone());
  return torch::cat(parts);
}

}  // namespace testing_rl
}  // namespace ecodrive
