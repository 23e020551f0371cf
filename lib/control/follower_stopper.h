#pragma once
/// @file FollowerStopper (Stern et al. 2018, "Dissipation of stop-and-go waves via control of
/// autonomous vehicles: field experiments", §III-B): a command speed that is the leader's speed
/// (capped at U) in the gap band between Δx₂ and Δx₃, U beyond it, falling to 0 towards Δx₁;
/// the ring-road baseline. The whole controller is this one file plus its registry entries
/// (certified through the tube MPC and not).

#include <algorithm>
#include <string>

#include "lib/config/experiment_config.h"
#include "lib/control/controller.h"

namespace ecodrive {

/// The command speed of FollowerStopper, m/s. gap Δx (m), own speed v_c and leader speed
/// v_lead (m/s), command speed U (m/s). With Δv⁻ = min(v_lead − v_c, 0) the band edges are
/// Δx_k = Δx_k⁰ + (Δv⁻)² / (2 d_k), Δx⁰ = 4.5, 5.25, 6.0 m, d = 1.5, 1.0, 0.5 m/s², and with
/// v = min(max(v_lead, 0), U): 0 for Δx ≤ Δx₁; v (Δx − Δx₁)/(Δx₂ − Δx₁) up to Δx₂;
/// v + (U − v)(Δx − Δx₂)/(Δx₃ − Δx₂) up to Δx₃; U beyond.
inline double FollowerStopperCommandSpeed(double gap, double v_c, double v_lead, double U) {
  const double dv = std::min(v_lead - v_c, 0.0);
  const double x1 = 4.5 + dv * dv / (2.0 * 1.5);
  const double x2 = 5.25 + dv * dv / (2.0 * 1.0);
  const double x3 = 6.0 + dv * dv / (2.0 * 0.5);
  const double v = std::min(std::max(v_lead, 0.0), U);
  if (gap <= x1) return 0.0;
  if (gap <= x2) return v * (gap - x1) / (x2 - x1);
  if (gap <= x3) return v + (U - v) * (gap - x2) / (x3 - x2);
  return U;
}

/// u = clip((v_cmd − v_c)/τ, u_min, u_max): the acceleration that reaches the command speed
/// in one step, within the CAV's input set U.
class FollowerStopper : public Controller {
 public:
  explicit FollowerStopper(const ExperimentConfig& config)
      : command_speed_(config.controllers.follower_stopper.command_speed),
        tau_(config.world.dynamics.tau),
        u_min_(config.mpc.u_min),
        u_max_(config.mpc.u_max) {}
  std::string Name() const override { return "follower_stopper"; }
  ControllerOutput Act(const ControllerInput& in) override {
    const double v_cmd =
        FollowerStopperCommandSpeed(in.state.s_p - in.state.s_c, in.state.v_c, in.state.v_p, command_speed_);
    ControllerOutput out;
    out.u = std::clamp((v_cmd - in.state.v_c) / tau_, u_min_, u_max_);
    return out;
  }

 private:
  double command_speed_, tau_, u_min_, u_max_;
};

}  // namespace ecodrive
