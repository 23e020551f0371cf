#pragma once
/// @file The pieces of the `ecodrive._core` extension module, one per bound concept.

#include <pybind11/pybind11.h>

namespace ecodrive::python {

/// ecodrive.Config, load_config and ConfigError.
void BindConfig(pybind11::module_& m);
/// ecodrive._core.VecEnv (the gymnasium-style vectorised environment).
void BindVecEnv(pybind11::module_& m);
/// ecodrive._core.Certifier (batched tube-MPC certification).
void BindCertifier(pybind11::module_& m);
/// ecodrive.controllers(), find_controller and ControllerDescriptor (the controller table).
void BindControllers(pybind11::module_& m);

}  // namespace ecodrive::python
