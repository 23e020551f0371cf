#include "lib/control/certified_controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ecodrive {

CertifiedController::CertifiedController(std::string name, std::unique_ptr<Controller> inner,
                                         std::shared_ptr<const TubeMpc> mpc)
    : name_(std::move(name)), inner_(std::move(inner)), mpc_(std::move(mpc)) {}

Eigen::VectorXd PredictionOf(const ControllerInput& in, int N) {
  Eigen::VectorXd ap = Eigen::VectorXd::Zero(N);
  for (int i = 0; i < std::min(N, in.horizon); ++i) ap(i) = in.a_p_prediction[i];
  return ap;
}

std::optional<double> SpeedLimitOf(const ControllerInput& in) {
  return std::isfinite(in.speed_limit) ? std::optional<double>(in.speed_limit) : std::nullopt;
}

ControllerOutput CertifiedOutput(const CertifyResult& r) {
  ControllerOutput out;
  out.u = r.u_safe;
  out.status = r.status;
  out.a_p0_model = r.ap0;
  out.preview_beyond_bound = r.preview_beyond_bound;
  out.x_nominal0 = r.xbar0;
  out.extra = {r.xbar0(0), r.xbar0(1), r.ubar0, r.fast_path ? 1.0 : 0.0};
  return out;
}

void CertifiedController::ResetMemory() {
  state_.Reset();
  inner_->ResetMemory();
}

void CertifiedController::Reset(const VecWorld& world, int env) {
  state_.Reset();
  inner_->Reset(world, env);
}

ControllerOutput CertifiedController::Act(const ControllerInput& in) {
  const auto t0 = std::chrono::steady_clock::now();
  const ControllerOutput proposed = inner_->Act(in);
  request_.x = in.x;
  request_.u_rl = proposed.u;
  request_.v_c = in.state.v_c;
  request_.v_limit = SpeedLimitOf(in);
  request_.predicted_ap = PredictionOf(in, mpc_->horizon());
  ControllerOutput out = CertifiedOutput(mpc_->Certify(request_, state_, workspace_));
  out.u_rl = proposed.u;
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ecodrive
