// ecodrive._core.Certifier: batches of tube-MPC certifications on the safety room's
// Certifier (thread pool, one state per row). Stateless mode resets every row's state before
// each batch (rows are independent, as in `ecodrive certify`); stateful mode keeps row e's
// plan and warm start across calls (row e = env e of a closed loop). One object may be shared
// by Python threads: its calls release the GIL and are serialised by its own mutex.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <ctime>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lib/config/config_checker.h"
#include "lib/control/model_assumptions.h"
#include "lib/safety/certifier.h"
#include "lib/safety/tube_mpc.h"
#include "python/bindings/bindings.h"
#include "python/bindings/config_binding.h"

namespace py = pybind11;

namespace ecodrive::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Mask = py::array_t<bool, py::array::c_style | py::array::forcecast>;

// The YAML loader's rules for the config; a closed loop (num_envs) certifies the config's
// world, so its noise must also fit W, as for the VecEnv and the trainer. Independent rows
// (no num_envs) are the CLI's `certify`: states come from the caller, not from that world.
const ExperimentConfig& Checked(const ExperimentConfig& config, bool closed_loop) {
  ValidateExperimentConfig(config, "ecodrive.Certifier config");
  if (closed_loop) RequireDisturbanceWithinMpcBound(config);
  return config;
}

class BatchCertifier {
 public:
  BatchCertifier(const ExperimentConfig& config, std::optional<int> num_envs)
      : mpc_(std::make_shared<const TubeMpc>(Checked(config, num_envs.has_value()).mpc, config.world.dynamics)),
        threads_(config.mpc.threads),
        stateful_(num_envs.has_value()) {
    if (num_envs) {
      if (*num_envs < 1) throw py::value_error("num_envs: expected at least 1, got " + std::to_string(*num_envs));
      Resize(*num_envs);
    }
  }

  int horizon() const { return mpc_->horizon(); }
  std::optional<int> num_envs() const { return stateful_ ? std::optional<int>(certifier_->num_envs()) : std::nullopt; }
  const TubeMpc& mpc() const { return *mpc_; }

  void Reset(std::optional<int> env) {
    py::gil_scoped_release release;  // never wait for the mutex while holding the GIL
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!certifier_) return;
    if (env) {
      if (*env < 0 || *env >= certifier_->num_envs())
        throw py::index_error("env " + std::to_string(*env) + " out of range");
      certifier_->ResetEnv(*env);
    } else {
      certifier_->ResetAll();
    }
  }

  /// Inputs are checked by the Python wrapper: x [B, 2], u [B], use_rl [B], ap [B, M ≤ N],
  /// v_c [B] (the CAV speed, used where has_vc [B]; else unknown, as an empty CLI cell).
  py::dict Certify(const Array& x, const Array& u, const Mask& use_rl, const Array& ap, const Array& v_c,
                   const Mask& has_vc) {
    const int B = static_cast<int>(x.shape(0));
    if (stateful_ && B != certifier_->num_envs()) {
      throw py::value_error("x: this Certifier keeps the state of " + std::to_string(certifier_->num_envs()) +
                            " envs, got " + std::to_string(B) + " rows");
    }
    py::array_t<double> u_safe(B), u_rl(B), ubar0(B), cost(B), solve_us(B);
    py::array_t<double> xbar0({B, 2});
    py::array_t<std::int32_t> status(B), qp(B), iterations(B), plan_age(B);
    py::array_t<bool> fast_path(B), leader_outside_bounds(B), backup_guaranteed(B);
    {
      py::gil_scoped_release release;  // first: a thread holding the mutex may be waiting for the GIL
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!stateful_) {
        if (!certifier_ || certifier_->num_envs() != B) Resize(B);
        certifier_->ResetAll();  // every row from a fresh state
      }
      FillRequests(x, u, use_rl, ap, v_c, has_vc);
      certifier_->CertifyBatch(requests_, &results_);
      for (int b = 0; b < B; ++b) {
        const CertifyResult& r = results_[static_cast<std::size_t>(b)];
        u_safe.mutable_at(b) = r.u_safe;
        u_rl.mutable_at(b) = r.u_rl;
        status.mutable_at(b) = static_cast<std::int32_t>(r.status);
        qp.mutable_at(b) = static_cast<std::int32_t>(r.qp);
        xbar0.mutable_at(b, 0) = r.xbar0(0);
        xbar0.mutable_at(b, 1) = r.xbar0(1);
        ubar0.mutable_at(b) = r.ubar0;
        cost.mutable_at(b) = r.cost;
        iterations.mutable_at(b) = r.iterations;
        fast_path.mutable_at(b) = r.fast_path;
        plan_age.mutable_at(b) = r.plan_age;
        solve_us.mutable_at(b) = r.solve_time_us;
        leader_outside_bounds.mutable_at(b) = r.leader_outside_bounds;
        backup_guaranteed.mutable_at(b) = r.backup_guaranteed;
      }
    }
    py::dict out;
    out["u_safe"] = u_safe;
    out["status"] = status;
    out["u_rl"] = u_rl;
    out["qp"] = qp;
    out["xbar0"] = xbar0;
    out["ubar0"] = ubar0;
    out["cost"] = cost;
    out["iterations"] = iterations;
    out["fast_path"] = fast_path;
    out["plan_age"] = plan_age;
    out["solve_us"] = solve_us;
    out["leader_outside_bounds"] = leader_outside_bounds;
    out["backup_guaranteed"] = backup_guaranteed;
    return out;
  }

  /// The benchmark's in-process C++ reference (python/benchmarks): CPU µs per call of what
  /// Certify does in C++ for a stateless batch (fresh states, CertifyBatch), without the
  /// numpy conversions, over `calls` calls. Measured in the same process as the Python
  /// calls, so that both see the same machine.
  double CertifyBatchCpuMicros(const Array& x, const Array& u, const Mask& use_rl, const Array& ap, const Array& v_c,
                               const Mask& has_vc, int calls) {
    if (stateful_) throw py::value_error("a timing of independent rows needs a Certifier without num_envs");
    if (calls < 1) throw py::value_error("calls: expected at least 1");
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    const int B = static_cast<int>(x.shape(0));
    if (!certifier_ || certifier_->num_envs() != B) Resize(B);
    FillRequests(x, u, use_rl, ap, v_c, has_vc);
    const std::clock_t c0 = std::clock();
    for (int i = 0; i < calls; ++i) {
      certifier_->ResetAll();
      certifier_->CertifyBatch(requests_, &results_);
    }
    return 1e6 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / calls;
  }

 private:
  void FillRequests(const Array& x, const Array& u, const Mask& use_rl, const Array& ap, const Array& v_c,
                    const Mask& has_vc) {
    const int B = static_cast<int>(x.shape(0)), M = static_cast<int>(ap.shape(1));
    for (int b = 0; b < B; ++b) {
      CertifyRequest& r = requests_[static_cast<std::size_t>(b)];
      r.x = Eigen::Vector2d(x.at(b, 0), x.at(b, 1));
      r.u_rl = use_rl.at(b) ? std::optional<double>(u.at(b)) : std::nullopt;
      r.predicted_ap = Eigen::Map<const Eigen::VectorXd>(ap.data() + static_cast<std::ptrdiff_t>(b) * M, M);
      r.v_c = has_vc.at(b) ? std::optional<double>(v_c.at(b)) : std::nullopt;
    }
  }

  void Resize(int rows) {
    certifier_ = std::make_unique<Certifier>(mpc_, rows, threads_);
    requests_.assign(static_cast<std::size_t>(rows), CertifyRequest{});
  }

  std::shared_ptr<const TubeMpc> mpc_;
  // Guards everything below (the certifier, its per-row states, the request and result
  // buffers): two threads certifying at once would resize and overwrite them under each other.
  std::mutex mutex_;
  int threads_;
  bool stateful_;
  std::unique_ptr<Certifier> certifier_;
  std::vector<CertifyRequest> requests_;
  std::vector<CertifyResult> results_;
};

}  // namespace

void BindCertifier(py::module_& m) {
  py::class_<BatchCertifier>(m, "Certifier")
      .def(py::init([](py::handle config, std::optional<int> num_envs) {
             return std::make_unique<BatchCertifier>(ConfigOf(config), num_envs);
           }),
           py::arg("config"), py::arg("num_envs") = py::none())
      .def_property_readonly("horizon", &BatchCertifier::horizon)
      .def_property_readonly("num_envs", &BatchCertifier::num_envs)
      .def_property_readonly("needs_v_c", [](const BatchCertifier& c) { return c.mpc().NeedsCavSpeed(); })
      .def_property_readonly("K", [](const BatchCertifier& c) { return std::vector<double>{c.mpc().K()(0), c.mpc().K()(1)}; })
      .def("reset", &BatchCertifier::Reset, py::arg("env") = py::none())
      .def("certify", &BatchCertifier::Certify, py::arg("x"), py::arg("u_rl"), py::arg("use_rl"), py::arg("a_pred"),
           py::arg("v_c"), py::arg("has_vc"))
      .def("_certify_batch_cpu_us", &BatchCertifier::CertifyBatchCpuMicros, py::arg("x"), py::arg("u_rl"),
           py::arg("use_rl"), py::arg("a_pred"), py::arg("v_c"), py::arg("has_vc"), py::arg("calls"));
}

}  // namespace ecodrive::python
