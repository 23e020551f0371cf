// `ecodrive cosim CONFIG --out DIR [--policy LABEL=P ...]`: SUMO's traffic on a generated
// highway with an on-ramp, every CAV driven by each controller of `cosim.controllers` in turn
// (one libsumo run per controller, same seed and demand); writes cases.csv, events.csv,
// cut_in_traces.csv, traffic.csv, summary.md, timing.csv and config.yaml (issue 12).
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/control/policy_settings.h"
#include "lib/cosim/cosim_outputs.h"
#include "lib/cosim/cosim_run.h"
#include "lib/run/atomic_file.h"
#include "lib/rl/math_threads.h"

namespace ecodrive::app {
namespace {

struct CosimOptions {
  ConfigOptions config;
  std::vector<std::string> policies;
  std::string out;
  bool allow_policy_mismatch = false;
};

void RunCosim(const CosimOptions& o) {
  const ExperimentConfig config = o.config.Load();
  // Bad controllers or policies fail before anything is written.
  const auto specs = cosim::ParseCosimControllers(config, o.policies);
  CheckPolicyFiles(specs);
  CheckPolicySettings(specs, config, ChoiceText(config.cosim.predictor), o.allow_policy_mismatch, std::cerr);
  LimitMathThreads(1);
  const std::string sumo_dir = o.out + "/sumo";
  std::filesystem::create_directories(sumo_dir);
  const cosim::CosimInputs inputs = cosim::PrepareCosimInputs(config, sumo_dir);
  std::vector<cosim::CosimRunResult> runs;
  int events = 0;
  for (const auto& spec : specs) {
    std::cerr << "cosim: " << spec.label << " (" << spec.factory << ") ..." << std::flush;
    runs.push_back(cosim::RunCosimulation(config, spec, inputs, events));
    events += static_cast<int>(runs.back().events.size());
    const auto& r = runs.back();
    std::cerr << " " << r.cases.size() << " CAVs, " << r.traffic.inserted << " vehicles, wall " << std::fixed
              << std::setprecision(1) << r.wall_s << " s, CPU " << r.cpu_s << " s\n";
  }
  cosim::WriteCosimOutputs(runs, config, o.out);
  WriteFileAtomically(o.out + "/config.yaml", ToYaml(config));
  std::cout << cosim::SummaryMarkdown(runs, config);
  std::cout << "results: " << o.out << "/cases.csv, events.csv, summary.md, timing.csv\n";
}

}  // namespace

void RegisterCosimCommand(CLI::App& app) {
  auto o = std::make_shared<CosimOptions>();
  CLI::App* cmd = app.add_subcommand("cosim", "Co-simulate ecodrive CAVs in SUMO traffic (libsumo, cut-ins, lane drops)");
  o->config.AddTo(cmd, true);
  cmd->add_option("--policy", o->policies, "policy of a learning controller: --policy rmpc_rl=results/policies/x.pt")
      ->type_name("LABEL=PATH");
  cmd->add_option("--out", o->out, "output directory")->required();
  cmd->add_flag("--allow-policy-mismatch", o->allow_policy_mismatch,
                "run policies whose settings file (X.settings.yaml) differs from this run's certifier, predictor "
                "(cosim.predictor) or observation settings (a warning instead of a refusal)");
  cmd->callback([o] { RunCosim(*o); });
}

}  // namespace ecodrive::app
