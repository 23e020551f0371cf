#pragma once
/// @file The registry of every CAV controller: one table of descriptors that the evaluation,
/// sweeps, the SUMO co-simulation and the CLI read. Adding a controller = its class plus one
/// entry in controller_registry.cc; nothing else changes.

#include <memory>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/control/controller.h"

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

/// What a controller is.
struct ControllerDescriptor {
  std::string name;
  /// Its u passes through the tube-MPC certifier: the configured noise must lie within W
  /// (RequireDisturbanceWithinMpcBound), and it reports a CertificationStatus every step.
  bool certified = false;
  bool needs_policy = false;  ///< it drives an exported policy (ControllerOptions::policy_path)
  /// The world scenario when an evaluation spec names none: "A" (no CAV: the HDV follows
  /// the PV) or "" for config world.scenario.
  std::string default_scenario;
  ControllerFactory factory = nullptr;
};

/// Every controller, in the order the CLI lists them.
const std::vector<ControllerDescriptor>& ControllerRegistry();

/// The descriptor of `name`; throws ConfigError naming the known controllers for an unknown one.
const ControllerDescriptor& FindController(const std::string& name);

/// The registered names, in registry order.
std::vector<std::string> ControllerNames();

/// The controller `name` built from `config`: checks the certified ones' model assumptions
/// and the presence of a policy first (ConfigError).
std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options = ControllerOptions());

}  // namespace ecodrive
