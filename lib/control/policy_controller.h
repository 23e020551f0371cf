#pragma once
/// @file `rl`: an exported TorchScript policy driving the CAV, unfiltered. Certified by the
/// tube MPC (`rmpc_rl`, as in training) it is wrapped in a CertifiedController.

#include <string>
#include <vector>

#include "lib/config/controller_names.h"
#include "lib/control/controller.h"
#include "lib/control/keep_up_guard.h"
#include "lib/rl/torchscript_policy.h"

namespace ecodrive {

/// u = u_rl = guard(policy(observation)) (the keep-up guard of config.controllers.policy_keep_up,
/// as in training; off by default). Extra columns xbar1, xbar2, ubar0, fast_path, all NaN:
/// the certified variant's columns, so that `rl` and `rmpc_rl` trajectories have one layout.
class PolicyController : public Controller {
 public:
  /// @throws std::runtime_error if the policy cannot be loaded or its obs_dim differs from
  ///         `observation_dim` (the world's).
  PolicyController(const std::string& policy_path, int observation_dim, const KeepUpGuard& guard);

  std::string Name() const override { return controller_names::kRl; }
  std::vector<std::string> ExtraColumns() const override;
  ControllerOutput Act(const ControllerInput& input) override;

 private:
  TorchScriptPolicy policy_;
  KeepUpGuard guard_;
  std::vector<float> obs_;
};

}  // namespace ecodrive
