// `ecodrive sets CONFIG --out sets.json`: the offline tube-MPC sets (SPEC §9) and their
// verification, as JSON.
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/safety/tube_sets.h"
#include "lib/safety/tube_sets_json.h"

namespace ecodrive::app {

void RegisterSetsCommand(CLI::App& app) {
  auto options = std::make_shared<ConfigOptions>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("sets", "Compute and verify the tube-MPC sets (K, P, Z, X̄, Ū, X_f) as JSON");
  options->AddTo(cmd);
  cmd->add_option("--out", *out, "output JSON file (default: stdout)");
  cmd->callback([options, out] {
    const ExperimentConfig config = options->Load();
    const TubeSets sets = ComputeTubeSets(config.mpc, config.world.dynamics);
    if (out->empty()) {
      WriteTubeSetsJson(sets, config.mpc.mrpi_epsilon, std::cout);
      return;
    }
    std::ofstream f(*out);
    if (!f) throw std::runtime_error("cannot write " + *out);
    WriteTubeSetsJson(sets, config.mpc.mrpi_epsilon, f);
    std::cerr << "sets: K = [" << sets.lqr.K(0) << ", " << sets.lqr.K(1) << "], rho(A_K) = " << sets.lqr.spectral_radius
              << ", Z with " << sets.Z.NumConstraints() << " facets, U_bar = [" << sets.Ubar(0) << ", " << sets.Ubar(1)
              << "], X_f with " << sets.Xf.NumConstraints() << " facets; written to " << *out << "\n";
  });
}

}  // namespace ecodrive::app
