// `ecodrive config [CONFIG] [--set ...]`: prints the fully resolved config.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/config_options.h"

namespace ecodrive::app {

void RegisterConfigCommand(CLI::App& app) {
  auto options = std::make_shared<ConfigOptions>();
  CLI::App* cmd = app.add_subcommand("config", "Validate a config and print it fully resolved");
  options->AddTo(cmd);
  cmd->callback([options] { std::cout << ToYaml(options->Load()); });
}

}  // namespace ecodrive::app
