#include "lib/control/policy_controller.h"

#include <chrono>
#include <limits>
#include <stdexcept>

#include "lib/control/certified_controller.h"

namespace ecodrive {

PolicyController::PolicyController(const std::string& policy_path, int observation_dim, const KeepUpGuard& guard)
    : policy_(policy_path), guard_(guard), obs_(static_cast<std::size_t>(observation_dim)) {
  if (policy_.obs_dim() != observation_dim) {
    throw std::runtime_error("policy " + policy_path + " takes " + std::to_string(policy_.obs_dim()) +
                             "-dimensional states but the world's scenario gives " +
                             std::to_string(observation_dim));
  }
}

std::vector<std::string> PolicyController::ExtraColumns() const { return CertifiedController::Columns(); }

ControllerOutput PolicyController::Act(const ControllerInput& in) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < in.observation_dim; ++i) obs_[static_cast<std::size_t>(i)] = static_cast<float>(in.observation[i]);
  float u_rl = 0.0f;
  policy_.Act(obs_.data(), 1, &u_rl);
  ControllerOutput out;
  out.u_rl = guard_.Apply(u_rl, in.state.s_p - in.state.s_c, in.state.v_c, in.state.v_p);
  out.u = out.u_rl;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.extra.assign(CertifiedController::Columns().size(), nan);
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ecodrive
