#include "lib/falsify/adversarial_controller.h"

#include <algorithm>

#include "lib/world/random.h"

namespace ecodrive {

AdversarialController::AdversarialController(std::shared_ptr<const TubeMpc> mpc, Proposal proposal,
                                             std::uint64_t seed)
    : mpc_(std::move(mpc)), proposal_(proposal), seed_(seed), rng_(seed) {
  request_.predicted_ap = Eigen::VectorXd::Zero(mpc_->horizon());
}

void AdversarialController::ResetMemory() {
  state_.Reset();
  rng_.seed(seed_);
}

ControllerOutput AdversarialController::Act(const ControllerInput& in) {
  const double u_min = mpc_->sets().U(0), u_max = mpc_->sets().U(1);
  const double u_rl = proposal_ == Proposal::kMax ? u_max : UniformReal(rng_, u_min, u_max);
  request_.x = in.x;
  request_.u_rl = u_rl;
  request_.v_c = in.state.v_c;
  request_.predicted_ap.setZero();
  for (int i = 0; i < std::min(mpc_->horizon(), in.horizon); ++i) request_.predicted_ap(i) = in.a_p_prediction[i];
  const CertifyResult r = mpc_->Certify(request_, state_, workspace_);
  ControllerOutput out;
  out.u = r.u_safe;
  out.u_rl = u_rl;
  out.status = r.status;
  out.a_p0_model = r.ap0;
  out.x_nominal0 = r.xbar0;
  out.solve_time_s = r.solve_time_us * 1e-6;
  return out;
}

}  // namespace ecodrive
