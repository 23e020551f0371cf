#include "lib/experiment/policy_controller.h"

#include <chrono>
#include <limits>
#include <stdexcept>

namespace ecodrive {

PolicyController::PolicyController(const std::string& policy_path, int observation_dim,
                                   std::shared_ptr<const TubeMpc> mpc)
    : policy_(policy_path), mpc_(std::move(mpc)), obs_(static_cast<std::size_t>(observation_dim)) {
  if (policy_.obs_dim() != observation_dim) {
    throw std::runtime_error("policy " + policy_path + " takes " + std::to_string(policy_.obs_dim()) +
                             "-dimensional states but the world's scenario gives " +
                             std::to_string(observation_dim));
  }
  if (mpc_) request_.predicted_ap = Eigen::VectorXd::Zero(mpc_->horizon());
}

std::vector<std::string> PolicyController::ExtraColumns() const { return {"xbar1", "xbar2", "ubar0", "fast_path"}; }

void PolicyController::ResetMemory() {
  state_.Reset();
}

ControllerOutput PolicyController::Act(const ControllerInput& in) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < in.observation_dim; ++i) obs_[static_cast<std::size_t>(i)] = static_cast<float>(in.observation[i]);
  float u_rl = 0.0f;
  policy_.Act(obs_.data(), 1, &u_rl);
  ControllerOutput out;
  out.u_rl = u_rl;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!mpc_) {
    out.u = u_rl;
    out.extra = {nan, nan, nan, nan};
    out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  request_.x = in.x;
  request_.u_rl = u_rl;
  request_.v_c = in.state.v_c;
  request_.v_limit = std::isfinite(in.speed_limit) ? std::optional<double>(in.speed_limit) : std::nullopt;
  request_.predicted_ap.setZero();
  for (int i = 0; i < std::min(mpc_->horizon(), in.horizon); ++i) request_.predicted_ap(i) = in.a_p_prediction[i];
  const CertifyResult r = mpc_->Certify(request_, state_, workspace_);
  out.u = r.u_safe;
  out.status = ToString(r.status);
  out.a_p0_model = r.ap0;
  out.preview_beyond_bound = r.preview_beyond_bound;
  out.x_nominal0 = r.xbar0;
  out.extra = {r.xbar0(0), r.xbar0(1), r.ubar0, r.fast_path ? 1.0 : 0.0};
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ecodrive
