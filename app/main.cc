// ecodrive: safe RL eco-driving of a CAV between a human leader and a human follower.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "app/commands.h"
#include "lib/distributed/mpi_session.h"
#include "lib/train/out_of_memory.h"
#include "lib/rl/math_threads.h"

namespace {

// Exit codes beyond 2 (a user error): README "Exit codes".
constexpr int kExitOutOfMemory = 4;
constexpr int kExitLibTorch = 5;

int Fail(const std::string& message, int code) {
  std::cerr << "ecodrive: error: " << message << "\n";
  // The other ranks may wait in a collective for this one: end them all.
  auto& comm = ecodrive::distributed::ProcessCommunicator();
  if (comm.size() > 1) comm.Abort(code);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  // MPI only when mpirun/srun started us (sharded evaluate, sweep); else one process.
  ecodrive::distributed::MpiSession mpi(&argc, &argv);
  // We parallelise ourselves (certifier pool, evaluation threads); BLAS/torch threads would
  // only spin against ours. OPENBLAS_NUM_THREADS, when set, is the user's choice.
  if (std::getenv("OPENBLAS_NUM_THREADS") == nullptr) ecodrive::LimitMathThreads(1);
  CLI::App app{"ecodrive: RMPC-certified TD3 eco-driving of a CAV in mixed traffic"};
  app.require_subcommand(1);
  ecodrive::app::RegisterConfigCommand(app);
  ecodrive::app::RegisterSimulateCommand(app);
  ecodrive::app::RegisterControllersCommand(app);
  ecodrive::app::RegisterCalibrateCommand(app);
  ecodrive::app::RegisterEvaluateCommand(app);
  ecodrive::app::RegisterSetsCommand(app);
  ecodrive::app::RegisterCertifyCommand(app);
  ecodrive::app::RegisterTrainCommand(app);
  ecodrive::app::RegisterExportCommand(app);
  ecodrive::app::RegisterSweepCommand(app);
  ecodrive::app::RegisterFalsifyCommand(app);
  ecodrive::app::RegisterBoundCommand(app);
#ifdef ECODRIVE_HAVE_SUMO
  ecodrive::app::RegisterCosimCommand(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help/--version exit 0; every command-line mistake (unknown option, missing file,
    // bad value) is a user error: exit 2 like every other one, not CLI11's own codes.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const ecodrive::app::CommandExit& e) {
    return e.code;
  } catch (const ecodrive::OutOfMemoryError& e) {
    return Fail(e.what(), kExitOutOfMemory);
  } catch (const std::bad_alloc&) {
    return Fail("out of memory (std::bad_alloc); lower the sizes in the config (mpc.horizon, "
                "train.num_envs, td3.replay_capacity, td3.hidden, eval.threads)",
                kExitOutOfMemory);
  } catch (const c10::Error& e) {
    // LibTorch's what() carries its C++ stack trace: only on request.
    if (std::getenv("ECODRIVE_BACKTRACE") != nullptr) std::cerr << e.what() << "\n";
    if (ecodrive::IsTorchOutOfMemory(e)) {
      return Fail(std::string("out of memory in LibTorch: ") + e.what_without_backtrace(), kExitOutOfMemory);
    }
    return Fail(std::string("LibTorch: ") + e.what_without_backtrace() +
                    " (set ECODRIVE_BACKTRACE=1 for LibTorch's stack trace)",
                kExitLibTorch);
  } catch (const std::exception& e) {
    return Fail(e.what(), 2);
  }
  return 0;
}
