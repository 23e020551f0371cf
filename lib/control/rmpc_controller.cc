#include "lib/control/rmpc_controller.h"

#include <cmath>
#include <limits>

#include "lib/control/certified_controller.h"

namespace ecodrive {

RmpcController::RmpcController(std::shared_ptr<const TubeMpc> mpc)
    : mpc_(std::move(mpc)), monitor_(mpc_->sets()) {}

std::vector<std::string> RmpcController::ExtraColumns() const {
  std::vector<std::string> columns = CertifiedController::Columns();
  columns.insert(columns.end(), {"plan_age", "tube_w_in_W"});
  return columns;
}

void RmpcController::ResetMemory() {
  state_.Reset();
  monitor_.Reset();
  has_last_ = false;
}

ControllerOutput RmpcController::Act(const ControllerInput& in) {
  // The transition that led here: w(k−1) = x(k) − A x(k−1) − B_c u(k−1) − B ā_p(0|k−1).
  double w_ok = std::numeric_limits<double>::quiet_NaN();
  if (has_last_) w_ok = monitor_.Record(last_x_, last_u_, last_ap0_, in.x).inside ? 1.0 : 0.0;
  CertifyRequest req;
  req.x = in.x;
  req.v_c = in.state.v_c;
  req.v_limit = SpeedLimitOf(in);
  req.predicted_ap = PredictionOf(in, mpc_->horizon());
  const CertifyResult r = mpc_->Certify(req, state_, workspace_);
  ControllerOutput out = CertifiedOutput(r);
  out.solve_time_s = r.solve_time_us * 1e-6;
  out.extra.push_back(static_cast<double>(r.plan_age));
  out.extra.push_back(w_ok);
  has_last_ = true;
  last_x_ = in.x;
  last_u_ = r.u_safe;
  last_ap0_ = r.ap0;  // what the QP used (the preview memory's value)
  return out;
}

}  // namespace ecodrive
