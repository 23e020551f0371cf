#include "lib/experiment/controller_factory.h"

#include <stdexcept>

#include "lib/experiment/idm_controller.h"
#include "lib/experiment/rmpc_controller.h"

namespace ecodrive {

std::vector<std::string> ControllerNames() { return {"idm", "rmpc"}; }

std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options) {
  (void)options;
  if (name == "idm") return std::make_unique<IdmController>(config.world.idm, config.world.idm.time_headway);
  if (name == "rmpc") {
    return std::make_unique<RmpcController>(std::make_shared<const TubeMpc>(config.mpc, config.world.dynamics));
  }
  std::string known;
  for (const auto& n : ControllerNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown controller '" + name + "' (known: " + known + ")");
}

}  // namespace ecodrive
