#pragma once
/// @file `rl` and `rmpc_rl`: an exported TorchScript policy driving the CAV, unfiltered
/// (`rl`) or certified by the tube MPC with the R_l pull towards the policy's action
/// (`rmpc_rl`, as in training).

#include <memory>
#include <string>
#include <vector>

#include "lib/experiment/controller.h"
#include "lib/rl/torchscript_policy.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {

/// u_rl = policy(observation); `rl`: u = u_rl; `rmpc_rl`: u = u_s of the tube MPC certifying
/// u_rl with the world's predictions (status = CertificationStatus name). Extra columns:
/// xbar1, xbar2, ubar0, fast_path (NaN for `rl`).
class PolicyController : public Controller {
 public:
  /// @param mpc null for `rl`; the certification model for `rmpc_rl`
  /// @throws std::runtime_error if the policy cannot be loaded or its obs_dim differs from
  ///         `observation_dim` (the world's).
  PolicyController(const std::string& policy_path, int observation_dim, std::shared_ptr<const TubeMpc> mpc);

  std::string Name() const override { return mpc_ ? "rmpc_rl" : "rl"; }
  int PredictionHorizon() const override { return mpc_ ? mpc_->horizon() : 0; }
  std::vector<std::string> ExtraColumns() const override;
  void ResetMemory() override;
  ControllerOutput Act(const ControllerInput& input) override;

 private:
  TorchScriptPolicy policy_;
  std::shared_ptr<const TubeMpc> mpc_;
  TubeMpcState state_;
  TubeMpcWorkspace workspace_;
  CertifyRequest request_;
  std::vector<float> obs_;
};

}  // namespace ecodrive
