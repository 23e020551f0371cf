// `ecodrive export RUN_DIR_OR_CHECKPOINT --out policy.pt [--best]`: the TorchScript policy of a run.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "lib/train/run_policy_export.h"

namespace ecodrive::app {

void RegisterExportCommand(CLI::App& app) {
  auto source = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto best = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the TorchScript policy of a run directory (newest valid checkpoint) or of one checkpoint");
  cmd->add_option("source", *source, "RUN_DIR or RUN_DIR/checkpoints/ckpt-<episode>.bin")->required()->check(CLI::ExistingPath);
  cmd->add_option("--out", *out, "TorchScript file to write")->required();
  cmd->add_flag("--best", *best,
                "the best validated policy up to that checkpoint (train.validation) instead of its current actor");
  cmd->callback([source, out, best] {
    const auto used = ExportPolicyFromRun(*source, *out, *best);
    std::cout << "export: " << *out << (*best ? " (best validated policy)" : "") << " from " << used.string() << "\n";
  });
}

}  // namespace ecodrive::app
