#pragma once
/// @file Any controller certified by the tube MPC: its u becomes the u_L that the certifier's
/// R_l term pulls towards (SPEC §9), and the certified u_s is applied — `rmpc_rl` is the
/// policy so wrapped, as in training.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lib/control/controller.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive {

/// ā_p(0..N−1 | k) for a certification request: the input's prediction, zeros beyond it.
Eigen::VectorXd PredictionOf(const ControllerInput& input, int N);

/// The road's speed limit of a certification request (ControllerInput::speed_limit; empty:
/// none given, the certifier uses mpc.speed_limit).
std::optional<double> SpeedLimitOf(const ControllerInput& input);

/// The output of a certified step: u = u_s, status, ā_p(0|k) of the model, x̄*(0|k) and the
/// extra columns of CertifiedController::Columns().
ControllerOutput CertifiedOutput(const CertifyResult& result);

/// u_L = inner's u, u = u_s = Certify(x, u_L, ā_p(·|k)); status = the CertificationStatus.
/// Extra columns xbar1, xbar2, ubar0, fast_path (Columns()).
class CertifiedController : public Controller {
 public:
  /// @param name the registry name of the certified controller
  CertifiedController(std::string name, std::unique_ptr<Controller> inner, std::shared_ptr<const TubeMpc> mpc);

  /// The extra columns of a certified step.
  static std::vector<std::string> Columns() { return {"xbar1", "xbar2", "ubar0", "fast_path"}; }

  std::string Name() const override { return name_; }
  int PredictionHorizon() const override { return mpc_->horizon(); }
  std::vector<std::string> ExtraColumns() const override { return Columns(); }
  void ResetMemory() override;
  void Reset(const VecWorld& world, int env) override;
  ControllerOutput Act(const ControllerInput& input) override;

 private:
  std::string name_;
  std::unique_ptr<Controller> inner_;
  std::shared_ptr<const TubeMpc> mpc_;
  TubeMpcState state_;
  TubeMpcWorkspace workspace_;
  CertifyRequest request_;
};

}  // namespace ecodrive
