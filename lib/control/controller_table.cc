#include "lib/control/controller_table.h"

#include "lib/config/config_error.h"
#include "lib/config/controller_names.h"

namespace ecodrive {

const std::vector<ControllerDescriptor>& ControllerTable() {
  using namespace controller_names;
  // name, certified, needs a policy, default scenario (none: world.scenario)
  static const std::vector<ControllerDescriptor> table = {
      {kIdm, false, false, WorldScenario::kA},
      {kRmpc, true, false, std::nullopt},
      {kRmpcRl, true, true, std::nullopt},
      {kRl, false, true, std::nullopt},
      {kFollowerStopper, false, false, std::nullopt},
      {kRmpcFollowerStopper, true, false, std::nullopt},
      {kAdversarialMax, true, false, std::nullopt},
      {kAdversarialRandom, true, false, std::nullopt},
      {kPiSaturation, false, false, std::nullopt},
      {kRmpcPiSaturation, true, false, std::nullopt},
  };
  return table;
}

const ControllerDescriptor& FindController(const std::string& name) {
  for (const auto& d : ControllerTable())
    if (d.name == name) return d;
  std::string known;
  for (const auto& d : ControllerTable()) known += (known.empty() ? "" : ", ") + d.name;
  throw ConfigError("unknown controller '" + name + "' (known: " + known + ")");
}

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  for (const auto& d : ControllerTable()) names.push_back(d.name);
  return names;
}

}  // namespace ecodrive
