#pragma once
/// @file Builds controllers by name. Adding a controller = one branch in
/// controller_factory.cc (and its name in ControllerNames()).

#include <memory>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/experiment/controller.h"

namespace ecodrive {

class TubeMpc;

/// Inputs some controllers need beyond the config (extend as controllers are added).
struct ControllerOptions {
  std::string policy_path;  ///< exported policy (rl, rmpc_rl)
  /// The certification model of rmpc / rmpc_rl, to share among controllers (it is immutable;
  /// building one takes ~50 ms); built from config.mpc and config.world.dynamics when null.
  /// The caller keeps it equal to what those would build.
  std::shared_ptr<const TubeMpc> tube_mpc;
};

/// The names MakeController accepts.
std::vector<std::string> ControllerNames();

/// The controller `name` built from `config`; throws std::invalid_argument listing the
/// known names for an unknown one.
std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options = ControllerOptions());

}  // namespace ecodrive
