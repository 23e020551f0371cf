#pragma once
/// @file The PI controller with saturation (Stern et al. 2018, "Dissipation of stop-and-go
/// waves via control of autonomous vehicles: field experiments", §III-C): the CAV drives at
/// the mean of its own recent speed, a little faster when the gap is large, and blends
/// towards the leader's speed as the gap nears a safety distance. The ring-road baseline
/// beside FollowerStopper; the whole controller is this one file plus its registry entries
/// (certified through the tube MPC and not).

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "lib/config/experiment_config.h"
#include "lib/control/controller.h"

namespace ecodrive {

/// The constants of Stern et al. (2018).
struct PiSaturationConstants {
  static constexpr double kHistoryS = 38.0;  ///< U averages the CAV's own speed over this, s
  static constexpr double kVCatch = 1.0;     ///< m/s added at large gaps
  static constexpr double kGapLow = 7.0;     ///< g_l, m
  static constexpr double kGapHigh = 30.0;   ///< g_u, m
  static constexpr double kGamma = 2.0;      ///< γ, m
  static constexpr double kSafeGapMin = 4.0; ///< the least Δx_s, m
};

/// One update of the command speed, m/s. gap Δx (m), own speed v_c, leader speed v_lead, U
/// (the mean of the own speed over the history) and the previous command v_cmd (m/s):
///   v_target = U + v_catch clip((Δx − g_l)/(g_u − g_l), 0, 1)
///   Δx_s = max(2 Δv, 4 m) with Δv = v_lead − v_c (as Stern et al. and Flow's PISaturation)
///   α = clip((Δx − Δx_s)/γ, 0, 1),  β = 1 − α/2
///   v_cmd ← β (α v_target + (1 − α) v_lead) + (1 − β) v_cmd.
inline double PiSaturationCommandSpeed(double gap, double v_c, double v_lead, double U, double v_cmd) {
  using K = PiSaturationConstants;
  const double v_target = U + K::kVCatch * std::clamp((gap - K::kGapLow) / (K::kGapHigh - K::kGapLow), 0.0, 1.0);
  const double safe_gap = std::max(2.0 * (v_lead - v_c), K::kSafeGapMin);
  const double alpha = std::clamp((gap - safe_gap) / K::kGamma, 0.0, 1.0);
  const double beta = 1.0 - 0.5 * alpha;
  return beta * (alpha * v_target + (1.0 - alpha) * v_lead) + (1.0 - beta) * v_cmd;
}

/// The controller: keeps the last round(38 s / τ) own speeds (the current one included) and
/// the command speed, and applies u = clip((v_cmd − v_c)/τ, u_min, u_max). At its first step
/// after a reset the history holds only the current speed and the previous command is v_c.
/// ResetMemory forgets both (a new CAV or episode; in SUMO also a new leader).
class PiSaturation : public Controller {
 public:
  explicit PiSaturation(const ExperimentConfig& config)
      : tau_(config.world.dynamics.tau),
        u_min_(config.mpc.u_min),
        u_max_(config.mpc.u_max),
        history_steps_(std::max<std::size_t>(
            1, static_cast<std::size_t>(std::llround(PiSaturationConstants::kHistoryS / config.world.dynamics.tau)))) {}
  std::string Name() const override { return "pi_saturation"; }
  void ResetMemory() override {
    history_.clear();
    history_sum_ = 0.0;
    has_command_ = false;
  }
  ControllerOutput Act(const ControllerInput& in) override {
    const double v_c = in.state.v_c;
    history_.push_back(v_c);
    history_sum_ += v_c;
    if (history_.size() > history_steps_) {
      history_sum_ -= history_.front();
      history_.pop_front();
    }
    const double U = history_sum_ / static_cast<double>(history_.size());
    v_cmd_ = PiSaturationCommandSpeed(in.state.s_p - in.state.s_c, v_c, in.state.v_p, U, has_command_ ? v_cmd_ : v_c);
    has_command_ = true;
    ControllerOutput out;
    out.u = std::clamp((v_cmd_ - v_c) / tau_, u_min_, u_max_);
    return out;
  }
  /// U of the last step: the mean own speed over the history, m/s.
  double MeanSpeed() const { return history_.empty() ? 0.0 : history_sum_ / static_cast<double>(history_.size()); }
  double CommandSpeed() const { return v_cmd_; }

 private:
  double tau_, u_min_, u_max_;
  std::size_t history_steps_;
  std::deque<double> history_;
  double history_sum_ = 0.0, v_cmd_ = 0.0;
  bool has_command_ = false;
};

}  // namespace ecodrive
