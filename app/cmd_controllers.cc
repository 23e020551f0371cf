// ecodrive controllers: the descriptor table of every registered controller as CSV, the
// machine-readable list that `simulate --controller`, `eval.controllers` and
// `cosim.controllers` accept (and that Python's ecodrive.controllers() must equal).
#include <iostream>

#include "app/commands.h"
#include "lib/control/controller_table.h"

namespace ecodrive::app {

void RegisterControllersCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "controllers", "List every registered controller as CSV: name, certified, needs_policy, default_scenario");
  cmd->callback([] {
    std::cout << "name,certified,needs_policy,default_scenario\n";
    for (const ControllerDescriptor& d : ControllerTable())
      std::cout << d.name << "," << (d.certified ? 1 : 0) << "," << (d.needs_policy ? 1 : 0) << ","
                << (d.default_scenario ? ChoiceText(*d.default_scenario) : "") << "\n";
  });
}

}  // namespace ecodrive::app
