#pragma once
/// @file The factories of every CAV controller, keyed by the names of the descriptor table
/// (controller_table.h, which this includes: what a controller is, without LibTorch). Adding a
/// controller = its class, its row in controller_table.cc and its factory in
/// controller_registry.cc; nothing else changes.

#include <memory>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/control/controller.h"
#include "lib/control/controller_table.h"

namespace ecodrive {

class TubeMpc;

/// Inputs some controllers need beyond the config.
struct ControllerOptions {
  std::string policy_path;  ///< exported policy (descriptors with needs_policy)
  /// The certification model of a certified controller, to share among controllers (it is
  /// immutable; building one takes ~50 ms); built from config.mpc and config.world.dynamics
  /// when null. The caller keeps it equal to what those would build.
  std::shared_ptr<const TubeMpc> tube_mpc;
};

using ControllerFactory = std::unique_ptr<Controller> (*)(const ExperimentConfig& config,
                                                          const ControllerOptions& options);

/// The names the factories are registered under, in table order when they match the table
/// (a test checks that they equal ControllerNames()).
std::vector<std::string> FactoryNames();

/// The controller `name` built from `config`: checks the certified ones' model assumptions
/// and the presence of a policy first (ConfigError).
std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options = ControllerOptions());

}  // namespace ecodrive
