// `ecodrive simulate [CONFIG] --controller idm --out traj.csv [--case ID] [--set ...]`:
// one episode of one env with the chosen controller, a trajectory CSV and a summary.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/config_options.h"
#include "lib/config/controller_names.h"
#include "lib/control/controller_registry.h"
#include "lib/control/policy_settings.h"
#include "lib/evaluate/episode_runner.h"
#include "lib/world/leader_loaders.h"
#include "lib/world/vec_world.h"

namespace ecodrive::app {
namespace {

struct SimulateOptions {
  ConfigOptions config;
  std::string controller = controller_names::kIdm;
  std::string out;
  std::optional<int> case_id;
  std::optional<double> hdv_T;
  std::string policy;
  bool allow_policy_mismatch = false;
};

void RunSimulate(const SimulateOptions& o) {
  const ExperimentConfig config = o.config.Load();
  if (!o.policy.empty())
    CheckPolicySettings({{o.controller, o.controller, std::nullopt, o.policy}}, config,
                        ChoiceText(config.world.disturbance.predictor), o.allow_policy_mismatch, std::cerr);
  const WorldConfig& wc = config.world;
  const auto seed = static_cast<std::uint64_t>(config.seed);
  auto pool = std::make_shared<LeaderPool>(LoadLeaderPool(wc.leader, ResolveDataDir(config), wc.dynamics.tau, seed));
  WorldOptions world_options;
  world_options.num_envs = 1;
  world_options.seed = seed;
  VecWorld world(wc, pool, world_options);
  ControllerOptions controller_options;
  controller_options.policy_path = o.policy;
  auto controller = MakeController(o.controller, config, controller_options);

  EpisodeRunOptions run;
  run.reset_options.profile_index = o.case_id ? pool->IndexOfId(*o.case_id) : 0;
  run.reset_options.time_headway = o.hdv_T ? *o.hdv_T : wc.idm.time_headway;
  const EpisodeTrace trace = RunEpisode(world, 0, *controller, run);
  WriteTrajectoryCsv(trace, o.out);
  const LeaderProfile& profile = pool->profiles[static_cast<std::size_t>(run.reset_options.profile_index)];
  std::cout << "simulate: controller " << trace.controller << ", scenario " << wc.scenario << ", leader "
            << profile.source << " id " << profile.id << " (" << profile.duration() << " s)\n"
            << FormatEpisodeSummary(trace.summary) << "trajectory: " << o.out << " (" << trace.rows.size()
            << " rows)\n";
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one episode with a controller and write its trajectory");
  o->config.AddTo(cmd);
  std::string names;
  for (const auto& n : ControllerNames()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--controller", o->controller, "CAV controller: " + names)->capture_default_str();
  cmd->add_option("--out", o->out, "trajectory CSV to write (one row per step)")->required();
  cmd->add_option("--case", o->case_id,
                  "leader profile id (NGSIM event id / platoon lane) of world.leader.source; default: the first");
  cmd->add_option("--hdv-T", o->hdv_T, "HDV time headway T, s (default: world.idm.time_headway)")
      ->check(InBounds(Positive()));
  cmd->add_option("--policy", o->policy, "exported policy for the rl / rmpc_rl controllers");
  cmd->add_flag("--allow-policy-mismatch", o->allow_policy_mismatch,
                "run a policy whose settings file (X.settings.yaml) differs from this run's certifier, predictor or "
                "observation settings (a warning instead of a refusal)");
  cmd->callback([o] { RunSimulate(*o); });
}

}  // namespace ecodrive::app
