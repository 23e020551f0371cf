#pragma once
/// @file The worst RL agent, as the proposal u_L of a certified controller (registered only
/// certified, as `adversarial_max` and `adversarial_random`): u_L = u_max at every step, or a
/// uniform draw from U = [u_min, u_max] from a stream seeded by `seed` (the config's seed in
/// the registry, each candidate's in the falsifier) and restarted by ResetMemory, so that an
/// episode is reproducible. Whatever it proposes, only the certificate stands between it and a
/// collision.

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "lib/config/controller_names.h"
#include "lib/control/controller.h"
#include "lib/world/random.h"

namespace ecodrive {

using controller_names::kAdversarialMax;
using controller_names::kAdversarialRandom;

class AdversarialProposal : public Controller {
 public:
  enum class Kind { kMax, kRandom };

  /// The kind a registry name stands for (empty: not an adversarial proposal).
  static std::optional<Kind> KindOf(const std::string& name) {
    if (name == kAdversarialMax) return Kind::kMax;
    if (name == kAdversarialRandom) return Kind::kRandom;
    return std::nullopt;
  }

  AdversarialProposal(Kind kind, double u_min, double u_max, std::uint64_t seed)
      : kind_(kind), u_min_(u_min), u_max_(u_max), seed_(seed), rng_(seed) {}

  std::string Name() const override { return kind_ == Kind::kMax ? kAdversarialMax : kAdversarialRandom; }
  void ResetMemory() override { rng_.seed(seed_); }
  ControllerOutput Act(const ControllerInput&) override {
    ControllerOutput out;
    out.u = kind_ == Kind::kMax ? u_max_ : UniformReal(rng_, u_min_, u_max_);
    return out;
  }

  /// Reseeds kRandom's stream (applies from the next ResetMemory).
  void set_seed(std::uint64_t seed) { seed_ = seed; }

 private:
  Kind kind_;
  double u_min_, u_max_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
};

}  // namespace ecodrive
