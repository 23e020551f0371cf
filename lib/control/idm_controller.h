#pragma once
/// @file `idm`: a human driver (IDM) in the CAV slot — the scenario-A style baseline.

#include "lib/config/controller_names.h"
#include "lib/config/world_config.h"
#include "lib/control/controller.h"
#include "lib/world/idm.h"

namespace ecodrive {

/// u = f_IDM(T, v_c, s_pc, v_c − v_p) with the world's IDM parameters and the given T
/// (the factory uses world.idm.time_headway). Not clipped to U: a human is not bound by
/// the CAV's input constraint; the world applies the stop clamp.
class IdmController : public Controller {
 public:
  IdmController(const IdmConfig& idm, double time_headway);
  std::string Name() const override { return controller_names::kIdm; }
  ControllerOutput Act(const ControllerInput& input) override;

 private:
  IdmModel idm_;
  double time_headway_;
};

}  // namespace ecodrive
