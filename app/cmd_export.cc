// `ecodrive export RUN_DIR_OR_CHECKPOINT --out policy.pt`: the TorchScript policy of a run.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "lib/experiment/policy_export.h"

namespace ecodrive::app {

void RegisterExportCommand(CLI::App& app) {
  auto source = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the TorchScript policy of a run directory (newest valid checkpoint) or of one checkpoint");
  cmd->add_option("source", *source, "RUN_DIR or RUN_DIR/checkpoints/ckpt-<episode>.bin")->required()->check(CLI::ExistingPath);
  cmd->add_option("--out", *out, "TorchScript file to write")->required();
  cmd->callback([source, out] {
    const auto used = ExportPolicyFromRun(*source, *out);
    std::cout << "export: " << *out << " from " << used.string() << "\n";
  });
}

}  // namespace ecodrive::app
