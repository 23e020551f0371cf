// ecodrive.Config: a loaded, validated ExperimentConfig (the same strict loader as the CLI).
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <sstream>
#include <string>
#include <vector>

#include "lib/config/config_loader.h"
#include "python/bindings/bindings.h"
#include "python/bindings/config_binding.h"

namespace py = pybind11;

namespace ecodrive::python {
namespace {

py::object ToPython(const YAML::Node& node) {
  if (node.IsMap()) {
    py::dict d;
    for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = ToPython(kv.second);
    return std::move(d);
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& v : node) l.append(ToPython(v));
    return std::move(l);
  }
  if (node.IsNull()) return py::none();
  const std::string s = node.Scalar();
  if (node.Tag() != "!" && !s.empty()) {  // plain scalars: the same types the loader reads
    long long i;
    double x;
    bool b;
    if (YAML::convert<long long>::decode(node, i)) return py::int_(i);
    if (YAML::convert<double>::decode(node, x)) return py::float_(x);
    if (YAML::convert<bool>::decode(node, b)) return py::bool_(b);
  }
  return py::str(s);
}

}  // namespace

const ExperimentConfig& ConfigOf(py::handle config) {
  return config.cast<const LoadedConfig&>().config;
}

void BindConfig(py::module_& m) {
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    }
  });

  py::class_<LoadedConfig>(m, "Config",
                           "A validated experiment config (YAML, every key resolved). Index it with a dotted key:\n"
                           "config['world.scenario'], config['mpc']['horizon'].")
      .def_property_readonly("path", [](const LoadedConfig& c) { return c.path; },
                             "the YAML file it was loaded from ('' = the embedded defaults)")
      .def_property_readonly("overrides", [](const LoadedConfig& c) { return c.overrides; })
      .def("to_yaml", [](const LoadedConfig& c) { return ToYaml(c.config); },
           "the config as YAML text, every key resolved (what a run directory records)")
      .def("to_dict", [](const LoadedConfig& c) { return ToPython(YAML::Load(ToYaml(c.config))); })
      .def("__getitem__",
           [](const LoadedConfig& c, const std::string& key) {
             YAML::Node node = YAML::Load(ToYaml(c.config));
             std::stringstream path(key);
             std::string part;
             while (std::getline(path, part, '.')) {
               if (!node.IsMap() || !node[part]) throw py::key_error("config has no key '" + key + "'");
               node = node[part];
             }
             return ToPython(node);
           })
      .def("__repr__", [](const LoadedConfig& c) {
        return "ecodrive.Config(path='" + c.path + "', name='" + c.config.name + "')";
      });

  m.def(
      "load_config",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return LoadedConfig{LoadExperimentConfig(path, overrides), path, overrides};
      },
      py::arg("path") = "", py::arg("overrides") = std::vector<std::string>{},
      "Loads a YAML experiment config (path '' or None: the embedded defaults), applies overrides\n"
      "'a.b.c=value' (as `--set`) and validates it strictly. Raises ecodrive.ConfigError (a ValueError)\n"
      "naming the file or override, the key and what was expected.");
}

}  // namespace ecodrive::python
