#include "lib/control/idm_controller.h"

namespace ecodrive {

IdmController::IdmController(const IdmConfig& idm, double time_headway)
    : idm_(idm), time_headway_(time_headway) {}

ControllerOutput IdmController::Act(const ControllerInput& in) {
  ControllerOutput out;
  const PhysicalState& s = in.state;
  out.u = idm_.Acceleration(time_headway_, s.v_c, s.s_p - s.s_c, s.v_c - s.v_p);
  return out;
}

}  // namespace ecodrive
