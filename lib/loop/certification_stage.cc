#include "lib/loop/certification_stage.h"

#include <istream>
#include <ostream>
#include <stdexcept>

#include "lib/core/binary_io.h"
#include "lib/config/config_checker.h"
#include "lib/control/model_assumptions.h"
#include "lib/safety/certifier.h"
#include "lib/safety/tube_monitor.h"

namespace ecodrive {

struct CertificationStage::Impl {
  std::shared_ptr<const TubeMpc> mpc;
  Certifier certifier;                   // per-env states, threads of mpc.threads
  std::vector<TubeMonitor> monitors;     // per env
  std::vector<CertifyRequest> requests;  // per env, storage reused
  std::vector<CertifyResult> results;
  std::vector<double> ap0;               // ā_p(0|k) the last QP used, per env

  Impl(const ExperimentConfig& config, int num_envs)
      : mpc(std::make_shared<const TubeMpc>(config.mpc, config.world.dynamics)),
        certifier(mpc, num_envs, config.mpc.threads),
        monitors(num_envs, TubeMonitor(mpc->sets())),
        requests(num_envs),
        results(num_envs),
        ap0(num_envs, 0.0) {
    for (auto& r : requests) r.predicted_ap.setZero(config.mpc.horizon);
  }
};

CertificationStage::CertificationStage(const ExperimentConfig& config, int num_envs)
    // A config built in code gets the YAML loader's checks; the noise is checked against W;
    // both before the (costly) sets are built.
    : impl_((ValidateExperimentConfig(config, "certification stage config"), RequireDisturbanceWithinMpcBound(config),
             std::make_unique<Impl>(config, num_envs))) {}

CertificationStage::~CertificationStage() = default;

void CertificationStage::Certify(const StepWorld& world, const double* u_rl, const std::uint8_t* active,
                                 CertifiedAction* out) {
  Impl& m = *impl_;
  const int E = static_cast<int>(m.requests.size());
  const int N = m.mpc->horizon();
  // The world is read on this thread (not thread-safe); the QPs run on the certifier's pool.
  // Idle envs are certified too (the batch API takes every env) and their results ignored:
  // each env's result depends only on its own request and state.
  for (int e = 0; e < E; ++e) {
    CertifyRequest& r = m.requests[e];
    r.x = world.CarFollowingState(e);
    r.u_rl = active[e] ? u_rl[e] : 0.0;
    r.v_c = world.State(e).v_c;
    world.PredictLeaderAcceleration(e, N, r.predicted_ap.data());
  }
  m.certifier.CertifyBatch(m.requests, &m.results);
  for (int e = 0; e < E; ++e) {
    const CertifyResult& res = m.results[e];
    m.ap0[e] = res.ap0;  // the ā_p(0|k) the QP used
    out[e].u_safe = res.u_safe;
    out[e].fallback = res.status != CertificationStatus::kCertified;
    out[e].solve_ms = res.solve_time_us * 1e-3;
    out[e].status = static_cast<int>(res.status);
    out[e].qp = static_cast<int>(res.qp);
    out[e].plan_age = res.plan_age;
    out[e].preview_beyond_bound = res.preview_beyond_bound;
  }
}

bool CertificationStage::Monitor(int env, const StepInfo& info) {
  Impl& m = *impl_;
  // The guarantee is about the CERTIFIED input: w is measured against u_s, so a world-side
  // change of the input (the stop clamp: a stopped CAV cannot brake further) counts as
  // model error, and a constraint violation it causes is flagged as a broken assumption.
  return !m.monitors.at(env).Record(info.x_before, m.results.at(env).u_safe, m.ap0[env], info.x_after).inside;
}

void CertificationStage::ResetEnv(int env) {
  impl_->certifier.ResetEnv(env);
  impl_->monitors.at(env).Reset();
}

void CertificationStage::Save(std::ostream& out) const {
  impl_->certifier.Save(out);
  binary_io::WriteVector(out, impl_->ap0);
}

void CertificationStage::Load(std::istream& in) {
  impl_->certifier.Load(in);
  const auto ap0 = binary_io::ReadVector<double>(in, "certifier state");
  if (ap0.size() != impl_->ap0.size()) throw std::runtime_error("certifier state: corrupt");
  impl_->ap0 = ap0;
}

}  // namespace ecodrive
