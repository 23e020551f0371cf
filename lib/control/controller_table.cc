#include "lib/control/controller_table.h"

#include "lib/config/config_error.h"
#include "lib/config/controller_names.h"

namespace ecodrive {

const std::vector<ControllerDescriptor>& ControllerTable() {
  using namespace controller_names;
  // name, certified, needs a policy, default scenario ("": world.scenario)
  static const std::vector<ControllerDescriptor> table = {
      {kIdm, false, false, "A"},
      {kRmpc, true, false, ""},
      {kRmpcRl, true, true, ""},
      {kRl, false, true, ""},
      {kFollowerStopper, false, false, ""},
      {kRmpcFollowerStopper, true, false, ""},
      {kAdversarialMax, true, false, ""},
      {kAdversarialRandom, true, false, ""},
      {kPiSaturation, false, false, ""},
      {kRmpcPiSaturation, true, false, ""},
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
