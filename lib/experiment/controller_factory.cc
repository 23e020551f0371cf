#include "lib/experiment/controller_factory.h"

#include <stdexcept>

#include "lib/experiment/idm_controller.h"
#include "lib/experiment/model_assumptions.h"
#include "lib/experiment/policy_controller.h"
#include "lib/experiment/rmpc_controller.h"

namespace ecodrive {

std::vector<std::string> ControllerNames() { return {"idm", "rmpc", "rmpc_rl", "rl"}; }

std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options) {
  if (name == "idm") return std::make_unique<IdmController>(config.world.idm, config.world.idm.time_headway);
  if (name == "rmpc" || name == "rmpc_rl") RequireDisturbanceWithinMpcBound(config);
  auto tube_mpc = [&] {
    return options.tube_mpc ? options.tube_mpc : std::make_shared<const TubeMpc>(config.mpc, config.world.dynamics);
  };
  if (name == "rmpc") return std::make_unique<RmpcController>(tube_mpc());
  if (name == "rmpc_rl" || name == "rl") {
    if (options.policy_path.empty()) throw std::invalid_argument("controller '" + name + "' needs --policy policy.pt");
    const int obs_dim = config.world.scenario == "C" ? 5 : 3;
    std::shared_ptr<const TubeMpc> mpc;
    if (name == "rmpc_rl") mpc = tube_mpc();
    return std::make_unique<PolicyController>(options.policy_path, obs_dim, std::move(mpc));
  }
  std::string known;
  for (const auto& n : ControllerNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + name + "' (known: " + known + ")");
}

}  // namespace ecodrive
