// ecodrive.controllers(): the descriptor table of every registered controller, the same
// table the CLI lists (`ecodrive controllers`) and the evaluation, sweeps and co-simulation read.
#include <pybind11/stl.h>

#include "lib/control/controller_table.h"
#include "python/bindings/bindings.h"

namespace py = pybind11;

namespace ecodrive::python {

void BindControllers(py::module_& m) {
  py::class_<ControllerDescriptor>(m, "ControllerDescriptor",
                                   "What a registered controller is (lib/control/controller_table.h).")
      .def_readonly("name", &ControllerDescriptor::name)
      .def_readonly("certified", &ControllerDescriptor::certified,
                    "its u passes through the tube-MPC certifier and reports a status every step")
      .def_readonly("needs_policy", &ControllerDescriptor::needs_policy, "it drives an exported policy (--policy)")
      .def_property_readonly(
          "default_scenario",
          [](const ControllerDescriptor& d) {
            return d.default_scenario ? ChoiceText(*d.default_scenario) : std::string();
          },
          "the world scenario of an evaluation spec that names none ('': world.scenario)")
      .def("__repr__", [](const ControllerDescriptor& d) {
        return "ControllerDescriptor(name='" + d.name + "', certified=" + (d.certified ? "True" : "False") +
               ", needs_policy=" + (d.needs_policy ? "True" : "False") + ", default_scenario='" +
               (d.default_scenario ? ChoiceText(*d.default_scenario) : std::string()) + "')";
      });
  m.def("controllers", &ControllerTable, py::return_value_policy::copy,
        "Every registered controller's descriptor, in the order the CLI lists them.");
  m.def("find_controller", &FindController, py::arg("name"), py::return_value_policy::copy,
        "The descriptor of `name` (ConfigError naming the known controllers for an unknown one).");
}

}  // namespace ecodrive::python
