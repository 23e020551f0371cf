#pragma once
/// @file The C++ side of ecodrive.Config, shared by the bindings that take a config.

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "lib/config/experiment_config.h"

namespace ecodrive::python {

/// What ecodrive.load_config returns.
struct LoadedConfig {
  ExperimentConfig config;
  std::string path;
  std::vector<std::string> overrides;
};

/// The ExperimentConfig of an ecodrive.Config (TypeError for anything else).
const ExperimentConfig& ConfigOf(pybind11::handle config);

}  // namespace ecodrive::python
