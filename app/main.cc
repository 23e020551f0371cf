// ecodrive: safe RL eco-driving of a CAV between a human leader and a human follower.
#include <dlfcn.h>

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "app/commands.h"

namespace {

// LibTorch links OpenBLAS; its own worker threads only spin against ours (we
// parallelise ourselves), so limit them unless the user chose otherwise.
void LimitOpenBlasThreads() {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;
  using SetThreads = void (*)(int);
  if (auto* f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
}

}  // namespace

int main(int argc, char** argv) {
  LimitOpenBlasThreads();
  CLI::App app{"ecodrive: RMPC-certified TD3 eco-driving of a CAV in mixed traffic"};
  app.require_subcommand(1);
  ecodrive::app::RegisterConfigCommand(app);
  ecodrive::app::RegisterSimulateCommand(app);
  ecodrive::app::RegisterCalibrateCommand(app);
  ecodrive::app::RegisterEvaluateCommand(app);
  ecodrive::app::RegisterSetsCommand(app);
  ecodrive::app::RegisterCertifyCommand(app);
  ecodrive::app::RegisterTrainCommand(app);
  ecodrive::app::RegisterExportCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "ecodrive: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
