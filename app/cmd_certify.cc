// `ecodrive certify CONFIG --in states.csv --out certified.csv`: one independent tube-MPC
// certification per row (columns x1,x2,u_rl[,v_c][,ap_0..]).
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/run/atomic_file.h"
#include "lib/safety/certify_csv.h"
#include "lib/safety/tube_mpc.h"

namespace ecodrive::app {

void RegisterCertifyCommand(CLI::App& app) {
  auto options = std::make_shared<ConfigOptions>();
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("certify", "Certify RL actions (or pure RMPC) for the states of a CSV file");
  options->AddTo(cmd);
  cmd->add_option("--in", *in, "input CSV: x1,x2,u_rl[,v_c][,ap_0,...,ap_{N-1}] (empty u_rl: pure RMPC; v_c: CAV speed in m/s, enables the stop row and the brake backup check)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", *out, "output CSV (default: stdout)");
  cmd->callback([options, in, out] {
    const ExperimentConfig config = options->Load();
    const TubeMpc mpc(config.mpc, config.world.dynamics);
    std::ifstream f(*in);
    if (!f) throw std::runtime_error("cannot read " + *in);
    // The whole result first: malformed input (exit 2) leaves no output, never a partial
    // file that looks complete; --out is replaced atomically.
    std::ostringstream result;
    const CertifyCsvSummary sum = CertifyCsv(mpc, f, *in, result);
    if (out->empty()) {
      std::cout << result.str();
    } else {
      WriteFileAtomically(*out, result.str());
    }
    std::cerr << "certify: " << sum.rows << " rows, " << sum.certified << " certified, " << sum.not_certified
              << " not certified (fallback/infeasible/invalid_input), " << sum.invalid_input
              << " invalid_input (a non-finite number), " << sum.fast_path << " by the fast path\n";
  });
}

}  // namespace ecodrive::app
