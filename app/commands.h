#pragma once
/// @file One registration function per `ecodrive` subcommand (each in app/cmd_*.cc).

#include <CLI/CLI.hpp>

namespace ecodrive::app {

void RegisterConfigCommand(CLI::App& app);
void RegisterSimulateCommand(CLI::App& app);
void RegisterControllersCommand(CLI::App& app);
void RegisterCalibrateCommand(CLI::App& app);
void RegisterEvaluateCommand(CLI::App& app);
void RegisterSetsCommand(CLI::App& app);
void RegisterCertifyCommand(CLI::App& app);
void RegisterTrainCommand(CLI::App& app);
void RegisterExportCommand(CLI::App& app);
void RegisterSweepCommand(CLI::App& app);
void RegisterFalsifyCommand(CLI::App& app);
void RegisterBoundCommand(CLI::App& app);
#ifdef ECODRIVE_HAVE_SUMO
void RegisterCosimCommand(CLI::App& app);
#endif

/// Thrown by a command to end the process with `code` after the normal clean-up (MPI
/// finalised on every rank), where std::exit would skip it.
struct CommandExit {
  int code;
};

}  // namespace ecodrive::app
