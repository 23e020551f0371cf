#pragma once
/// @file The worst RL agent: a certified controller whose proposed action u_L is u_max at
/// every step (`adversarial_max`) or a seeded uniform draw from U (`adversarial_random`),
/// certified by the same tube MPC as rmpc_rl. Whatever it proposes, only the certificate
/// stands between it and a collision.

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "lib/control/controller.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {

class AdversarialController : public Controller {
 public:
  enum class Proposal { kMax, kRandom };

  /// @param seed the stream of kRandom (reseeded by ResetMemory, so an episode is reproducible)
  AdversarialController(std::shared_ptr<const TubeMpc> mpc, Proposal proposal, std::uint64_t seed);

  std::string Name() const override { return proposal_ == Proposal::kMax ? "adversarial_max" : "adversarial_random"; }
  int PredictionHorizon() const override { return mpc_->horizon(); }
  void ResetMemory() override;
  ControllerOutput Act(const ControllerInput& input) override;

  /// Reseeds kRandom's stream (applies from the next ResetMemory).
  void set_seed(std::uint64_t seed) { seed_ = seed; }

 private:
  std::shared_ptr<const TubeMpc> mpc_;
  Proposal proposal_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  TubeMpcState state_;
  TubeMpcWorkspace workspace_;
  CertifyRequest request_;
};

}  // namespace ecodrive
