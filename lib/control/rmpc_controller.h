#pragma once
/// @file `rmpc`: the pure tube-based robust MPC (SPEC §9 without the R_l term) driving
/// the CAV; the same certification layer as training, with its fallbacks reported.

#include <memory>
#include <string>
#include <vector>

#include "lib/config/controller_names.h"
#include "lib/control/controller.h"
#include "lib/safety/tube_monitor.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {

/// u = u_s = ū₀* + K (x − x̄₀*) from the QP with the world's predictions ā_p(·|k).
/// Records its CertificationStatus, x̄*(0|k) and, as extra columns, xbar1,
/// xbar2, ubar0, fast_path, plan_age and tube_w_in_W (whether the realised w of the step
/// that led to x(k) was in W; NaN at k = 0).
class RmpcController : public Controller {
 public:
  explicit RmpcController(std::shared_ptr<const TubeMpc> mpc);
  std::string Name() const override { return controller_names::kRmpc; }
  int PredictionHorizon() const override { return mpc_->horizon(); }
  std::vector<std::string> ExtraColumns() const override;
  void ResetMemory() override;
  ControllerOutput Act(const ControllerInput& input) override;

  const TubeMonitor& monitor() const { return monitor_; }

 private:
  std::shared_ptr<const TubeMpc> mpc_;
  TubeMpcState state_;
  TubeMpcWorkspace workspace_;
  TubeMonitor monitor_;
  bool has_last_ = false;
  Eigen::Vector2d last_x_ = Eigen::Vector2d::Zero();
  double last_u_ = 0.0, last_ap0_ = 0.0;
};

}  // namespace ecodrive
