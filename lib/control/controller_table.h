#pragma once
/// @file What every CAV controller is, without building one: the table of descriptors that
/// the evaluation, sweeps, the SUMO co-simulation, the CLI and Python read. It links no
/// LibTorch (the Python extension holds it); the factories that build the controllers, some
/// of which run a TorchScript policy, are controller_registry.h's, keyed by the same names.

#include <optional>
#include <string>
#include <vector>

#include "lib/config/world_config.h"

namespace ecodrive {

/// What a controller is.
struct ControllerDescriptor {
  std::string name;
  /// Its u passes through the tube-MPC certifier: the configured noise must lie within W
  /// (RequireDisturbanceWithinMpcBound), and it reports a CertificationStatus every step.
  bool certified = false;
  bool needs_policy = false;  ///< it drives an exported policy (ControllerOptions::policy_path)
  /// The world scenario when an evaluation spec names none: A (no CAV: the HDV follows
  /// the PV), or none for config world.scenario.
  std::optional<WorldScenario> default_scenario;
};

/// Every controller, in the order the CLI lists them.
const std::vector<ControllerDescriptor>& ControllerTable();

/// The descriptor of `name`; throws ConfigError naming the known controllers for an unknown one.
const ControllerDescriptor& FindController(const std::string& name);

/// The registered names, in table order.
std::vector<std::string> ControllerNames();

}  // namespace ecodrive
