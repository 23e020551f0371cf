// ecodrive._core.VecEnv: lib/env VecEnv with numpy in and out. Observations, rewards
// and done flags are fresh arrays per call; `info` is one dict of preallocated arrays that
// view the C++ buffers (rewritten by every call: copy what you keep).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lib/env/vec_env.h"
#include "python/bindings/bindings.h"
#include "python/bindings/config_binding.h"

namespace py = pybind11;

namespace ecodrive::python {
namespace {

py::dtype DtypeOf(VecEnvField::Type t) {
  switch (t) {
    case VecEnvField::Type::kFloat64: return py::dtype::of<double>();
    case VecEnvField::Type::kInt32: return py::dtype::of<std::int32_t>();
    case VecEnvField::Type::kBool: return py::dtype::of<bool>();
  }
  return py::dtype::of<double>();
}

std::size_t ItemSize(VecEnvField::Type t) {
  return t == VecEnvField::Type::kFloat64 ? 8 : t == VecEnvField::Type::kInt32 ? 4 : 1;
}

/// A numpy view of field `f` whose base is `owner` (keeps the VecEnv alive).
py::array View(const VecEnvField& f, int num_envs, py::handle owner) {
  const auto item = static_cast<py::ssize_t>(ItemSize(f.type));
  std::vector<py::ssize_t> shape{num_envs}, strides{item * f.width};
  if (f.width > 1) {
    shape.push_back(f.width);
    strides.push_back(item);
  }
  return py::array(DtypeOf(f.type), shape, strides, f.data, owner);
}

py::array Copy(const VecEnvField& f, int num_envs) {
  py::array view = View(f, num_envs, py::handle());  // no base: pybind11 copies
  return view;
}

/// fields() starts with obs, reward, terminated, truncated (VecEnv's documented order).
enum FieldIndex { kObs = 0, kReward = 1, kTerminated = 2, kTruncated = 3 };

/// The per-env values of reset option `key`: a scalar for every env or a sequence of E.
template <class T>
std::vector<T> PerEnv(const py::dict& options, const char* key, int E, T missing) {
  std::vector<T> out(static_cast<std::size_t>(E), missing);
  if (!options.contains(key)) return out;
  py::array_t<T, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(options[key]);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a) throw py::value_error(std::string("reset options['") + key + "']: expected a number or a sequence of numbers");
  if (a.ndim() == 0) {
    std::fill(out.begin(), out.end(), *a.data());
  } else if (a.ndim() == 1 && a.shape(0) == E) {
    std::copy_n(a.data(), E, out.begin());
  } else {
    throw py::value_error(std::string("reset options['") + key + "']: expected a scalar or " + std::to_string(E) +
                          " values (one per env), got shape " + std::to_string(a.ndim() == 1 ? a.shape(0) : -1));
  }
  return out;
}

std::vector<EnvResetOptions> ResetOptions(const py::dict& options, int E) {
  for (const auto& kv : options) {
    const std::string key = py::str(kv.first);
    if (key != "profile_index" && key != "time_headway" && key != "gap_pc" && key != "gap_ch") {
      throw py::value_error("reset options: unknown key '" + key +
                            "' (expected profile_index, time_headway, gap_pc, gap_ch)");
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto profile = PerEnv<std::int64_t>(options, "profile_index", E, -1);
  const auto T = PerEnv<double>(options, "time_headway", E, nan);
  const auto gap_pc = PerEnv<double>(options, "gap_pc", E, nan);
  const auto gap_ch = PerEnv<double>(options, "gap_ch", E, nan);
  std::vector<EnvResetOptions> out(static_cast<std::size_t>(E));
  for (std::size_t e = 0; e < out.size(); ++e) {
    out[e].profile_index = static_cast<int>(profile[e]);
    out[e].time_headway = T[e];
    out[e].gap_pc = gap_pc[e];
    out[e].gap_ch = gap_ch[e];
  }
  return out;
}

VecEnv& Env(py::handle self) { return self.cast<VecEnv&>(); }

/// The info dict of `self`, built once (kept in the instance __dict__, so the reference
/// cycle self → dict → arrays → self is visible to the garbage collector).
py::dict Info(py::handle self) {
  py::object dict = self.attr("__dict__");
  if (dict.contains("_info")) return dict["_info"];
  const VecEnv& env = Env(self);
  py::dict info;
  for (const auto& f : env.fields()) {
    if (&f - env.fields().data() <= kTruncated) continue;  // returned on their own
    info[py::str(f.name)] = View(f, env.num_envs(), self);
  }
  dict["_info"] = info;
  return info;
}

py::object ResetPy(py::handle self, std::optional<std::uint64_t> seed, std::optional<py::dict> options) {
  VecEnv& env = Env(self);
  std::vector<EnvResetOptions> per_env;
  if (options) per_env = ResetOptions(*options, env.num_envs());
  {
    py::gil_scoped_release release;
    env.Reset(seed, options ? &per_env : nullptr);
  }
  return py::make_tuple(Copy(env.fields()[kObs], env.num_envs()), Info(self));
}

py::object StepPy(py::handle self, py::handle actions) {
  VecEnv& env = Env(self);
  const int E = env.num_envs();
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(actions);
  if (!a) throw py::value_error("actions: expected a float array of shape (" + std::to_string(E) + ",)");
  const bool shape_ok = (a.ndim() == 1 && a.shape(0) == E) || (a.ndim() == 2 && a.shape(0) == E && a.shape(1) == 1);
  if (!shape_ok) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error("actions: expected shape (" + std::to_string(E) + ",) or (" + std::to_string(E) +
                          ", 1) in m/s^2, got " + shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  {
    py::gil_scoped_release release;
    env.Step(a.data());
  }
  const auto& f = env.fields();
  return py::make_tuple(Copy(f[kObs], E), Copy(f[kReward], E), Copy(f[kTerminated], E), Copy(f[kTruncated], E),
                        Info(self));
}

}  // namespace

void BindVecEnv(py::module_& m) {
  py::enum_<AutoresetMode>(m, "AutoresetMode")
      .value("NEXT_STEP", AutoresetMode::kNextStep)
      .value("SAME_STEP", AutoresetMode::kSameStep);

  py::class_<VecEnv>(m, "VecEnv", py::dynamic_attr())
      .def(py::init([](py::handle config, int num_envs, std::uint64_t seed, bool certified,
                       bool terminate_on_collision, AutoresetMode autoreset) {
             VecEnvOptions o;
             o.num_envs = num_envs;
             o.seed = seed;
             o.certified = certified;
             o.terminate_on_collision = terminate_on_collision;
             o.autoreset = autoreset;
             return std::make_unique<VecEnv>(ConfigOf(config), o);
           }),
           py::arg("config"), py::arg("num_envs"), py::arg("seed"), py::arg("certified"),
           py::arg("terminate_on_collision"), py::arg("autoreset"))
      .def_property_readonly("num_envs", &VecEnv::num_envs)
      .def_property_readonly("observation_dim", &VecEnv::observation_dim)
      .def_property_readonly("certified", [](const VecEnv& e) { return e.options().certified; })
      .def_property_readonly("seed", [](const VecEnv& e) { return e.options().seed; })
      .def_property_readonly("autoreset_mode", [](const VecEnv& e) { return e.options().autoreset; })
      .def_property_readonly("terminate_on_collision", [](const VecEnv& e) { return e.options().terminate_on_collision; })
      .def_property_readonly("info_fields",
                             [](const VecEnv& e) {
                               py::dict d;
                               for (const auto& f : e.fields()) d[py::str(f.name)] = f.doc;
                               return d;
                             })
      .def("reset", &ResetPy, py::arg("seed") = py::none(), py::arg("options") = py::none())
      .def("step", &StepPy, py::arg("actions"))
      .def(
          "_step_cpu_us",
          // The benchmark's in-process C++ reference: CPU µs per VecEnv::Step with the same
          // actions, without the Python wrapper and the array copies (python/benchmarks).
          [](VecEnv& env, const py::array_t<double, py::array::c_style | py::array::forcecast>& actions, int calls) {
            if (actions.ndim() != 1 || actions.shape(0) != env.num_envs())
              throw py::value_error("actions: expected shape (" + std::to_string(env.num_envs()) + ",)");
            if (calls < 1) throw py::value_error("calls: expected at least 1");
            py::gil_scoped_release release;
            const std::clock_t c0 = std::clock();
            for (int i = 0; i < calls; ++i) env.Step(actions.data());
            return 1e6 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / calls;
          },
          py::arg("actions"), py::arg("calls"))
      .def(
          "_world_step_cpu_us",
          // … and per VecWorld::Step alone (the uncertified target's reference), on a copy of
          // this env's world, which stays as it was.
          [](const VecEnv& env, const py::array_t<double, py::array::c_style | py::array::forcecast>& actions,
             int calls) {
            if (actions.ndim() != 1 || actions.shape(0) != env.num_envs())
              throw py::value_error("actions: expected shape (" + std::to_string(env.num_envs()) + ",)");
            if (calls < 1) throw py::value_error("calls: expected at least 1");
            py::gil_scoped_release release;
            VecWorld world = env.world();
            StepBatch batch;
            const std::clock_t c0 = std::clock();
            for (int i = 0; i < calls; ++i) world.Step(actions.data(), &batch);
            return 1e6 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / calls;
          },
          py::arg("actions"), py::arg("calls"))
      .def("car_following_states",
           [](const VecEnv& e) {
             py::array_t<double> out({e.num_envs(), 2});
             e.CarFollowingStates(out.mutable_data());
             return out;
           })
      .def(
          "leader_predictions",
          [](const VecEnv& e, std::optional<int> horizon) {
            const int N = horizon.value_or(e.config().mpc.horizon);
            if (N < 1) throw py::value_error("horizon: expected at least 1, got " + std::to_string(N));
            py::array_t<double> out({e.num_envs(), N});
            e.LeaderPredictions(N, out.mutable_data());
            return out;
          },
          py::arg("horizon") = py::none());
}

}  // namespace ecodrive::python
