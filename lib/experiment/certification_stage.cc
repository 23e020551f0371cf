#include "lib/experiment/certification_stage.h"

#include <algorithm>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "lib/experiment/worker_pool.h"
#include "lib/safety/tube_mpc.h"
#include "lib/world/binary_io.h"

namespace ecodrive {

struct CertificationStage::Impl {
  TubeMpc mpc;
  CarFollowingModel model;
  double w_bound;
  WorkerPool pool;
  std::vector<TubeMpcState> states;          // per env
  std::vector<TubeMpcWorkspace> workspaces;  // per thread
  std::vector<CertifyRequest> requests;      // per env, storage reused
  std::vector<double> ap0;                   // ā_p(0|k) of the last request, per env

  Impl(const ExperimentConfig& config, int num_envs)
      : mpc(config.mpc, config.world.dynamics),
        model(config.world.dynamics),
        w_bound(config.mpc.disturbance_bound),
        pool(std::max(1, std::min(config.mpc.threads, num_envs))),
        states(num_envs),
        requests(num_envs),
        ap0(num_envs, 0.0) {
    workspaces.resize(pool.threads());
    for (auto& r : requests) r.predicted_ap.setZero(config.mpc.horizon);
  }
};

CertificationStage::CertificationStage(const ExperimentConfig& config, int num_envs)
    : impl_(std::make_unique<Impl>(config, num_envs)) {}

CertificationStage::~CertificationStage() = default;

void CertificationStage::Certify(const VecWorld& world, const double* u_rl, const std::uint8_t* active,
                                 CertifiedAction* out) {
  Impl& m = *impl_;
  const int E = static_cast<int>(m.states.size());
  const int N = m.mpc.horizon();
  // Predictions are read on this thread (the world is not thread-safe); the QPs in parallel.
  for (int e = 0; e < E; ++e) {
    if (!active[e]) continue;
    CertifyRequest& r = m.requests[e];
    r.x = world.CarFollowingState(e);
    r.u_rl = u_rl[e];
    world.PredictLeaderAcceleration(e, N, r.predicted_ap.data());
    m.ap0[e] = r.predicted_ap(0);
  }
  m.pool.ForEach(E, [&](int e, int thread) {
    if (!active[e]) {
      out[e] = CertifiedAction{};
      return;
    }
    const CertifyResult res = m.mpc.Certify(m.requests[e], m.states[e], m.workspaces[thread]);
    out[e].u_safe = res.u_safe;
    out[e].fallback = res.status != CertificationStatus::kCertified;
    out[e].solve_ms = res.solve_time_us * 1e-3;
  });
}

bool CertificationStage::Monitor(int env, const StepInfo& info) {
  // The tube argument needs w(k) = x(k+1) − (A x(k) + B_c u(k) + B ā_p(0|k)) ∈ W.
  const Impl& m = *impl_;
  const Eigen::Vector2d w = m.model.RealisedDisturbance(info.x_before, info.u_applied, m.ap0[env], info.x_after);
  return w.cwiseAbs().maxCoeff() > m.w_bound + 1e-9;
}

void CertificationStage::ResetEnv(int env) { impl_->states.at(env).Reset(); }

void CertificationStage::Save(std::ostream& out) const {
  binary_io::Write<std::uint64_t>(out, impl_->states.size());
  for (const auto& s : impl_->states) s.Save(out);
  binary_io::WriteVector(out, impl_->ap0);
}

void CertificationStage::Load(std::istream& in) {
  const auto n = binary_io::Read<std::uint64_t>(in);
  if (n != impl_->states.size()) throw std::runtime_error("certifier state: different number of envs");
  for (auto& s : impl_->states) s.Load(in);
  std::vector<double> ap0;
  binary_io::ReadVector(in, &ap0);
  if (ap0.size() != impl_->ap0.size()) throw std::runtime_error("certifier state: corrupt");
  impl_->ap0 = ap0;
}

}  // namespace ecodrive
