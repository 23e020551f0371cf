#include "lib/experiment/rmpc_controller.h"

#include <cmath>
#include <limits>

namespace ecodrive {

RmpcController::RmpcController(std::shared_ptr<const TubeMpc> mpc)
    : mpc_(std::move(mpc)), monitor_(mpc_->sets()) {}

std::vector<std::string> RmpcController::ExtraColumns() const {
  return {"xbar1", "xbar2", "ubar0", "fast_path", "plan_age", "tube_w_in_W"};
}

void RmpcController::ResetMemory() {
  state_.Reset();
  monitor_.Reset();
  has_last_ = false;
}

ControllerOutput RmpcController::Act(const ControllerInput& in) {
  const int N = mpc_->horizon();
  // The transition that led here: w(k−1) = x(k) − A x(k−1) − B_c u(k−1) − B ā_p(0|k−1).
  double w_ok = std::numeric_limits<double>::quiet_NaN();
  if (has_last_) w_ok = monitor_.Record(last_x_, last_u_, last_ap0_, in.x).inside ? 1.0 : 0.0;
  CertifyRequest req;
  req.x = in.x;
  req.v_c = in.state.v_c;
  if (std::isfinite(in.speed_limit)) req.v_limit = in.speed_limit;
  req.predicted_ap = Eigen::VectorXd::Zero(N);
  for (int i = 0; i < std::min(N, in.horizon); ++i) req.predicted_ap(i) = in.a_p_prediction[i];
  const CertifyResult r = mpc_->Certify(req, state_, workspace_);
  ControllerOutput out;
  out.u = r.u_safe;
  out.status = ToString(r.status);
  out.a_p0_model = r.ap0;
  out.preview_beyond_bound = r.preview_beyond_bound;
  out.x_nominal0 = r.xbar0;
  out.solve_time_s = r.solve_time_us * 1e-6;
  out.extra = {r.xbar0(0), r.xbar0(1), r.ubar0, r.fast_path ? 1.0 : 0.0, static_cast<double>(r.plan_age), w_ok};
  has_last_ = true;
  last_x_ = in.x;
  last_u_ = r.u_safe;
  last_ap0_ = r.ap0;  // what the QP used (the preview memory's value)
  return out;
}

}  // namespace ecodrive
