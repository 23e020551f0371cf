#include "lib/control/controller_registry.h"

#include "lib/config/config_error.h"
#include "lib/config/controller_names.h"
#include "lib/control/adversarial_proposal.h"
#include "lib/control/certified_controller.h"
#include "lib/control/follower_stopper.h"
#include "lib/control/idm_controller.h"
#include "lib/control/model_assumptions.h"
#include "lib/control/pi_saturation.h"
#include "lib/control/policy_controller.h"
#include "lib/control/rmpc_controller.h"
#include "lib/world/observation.h"

namespace ecodrive {
namespace {

std::shared_ptr<const TubeMpc> TubeMpcOf(const ExperimentConfig& config, const ControllerOptions& options) {
  return options.tube_mpc ? options.tube_mpc : std::make_shared<const TubeMpc>(config.mpc, config.world.dynamics);
}

std::unique_ptr<Controller> Policy(const ExperimentConfig& config, const ControllerOptions& options) {
  return std::make_unique<PolicyController>(options.policy_path, ObservationDim(config.world.scenario));
}

/// The worst RL agent's proposal (adversarial_proposal.h), its random stream seeded by `seed`.
template <AdversarialProposal::Kind Kind>
std::unique_ptr<Controller> Adversarial(const ExperimentConfig& config, const ControllerOptions&) {
  return std::make_unique<AdversarialProposal>(Kind, config.mpc.u_min, config.mpc.u_max,
                                               static_cast<std::uint64_t>(config.seed));
}

std::unique_ptr<Controller> Stopper(const ExperimentConfig& config, const ControllerOptions&) {
  return std::make_unique<FollowerStopper>(config);
}

std::unique_ptr<Controller> PiSat(const ExperimentConfig& config, const ControllerOptions&) {
  return std::make_unique<PiSaturation>(config);
}

/// The controller of `Make`, certified by the tube MPC under the registry name `Name`.
template <const char* Name, std::unique_ptr<Controller> (*Make)(const ExperimentConfig&, const ControllerOptions&)>
std::unique_ptr<Controller> Certified(const ExperimentConfig& config, const ControllerOptions& options) {
  return std::make_unique<CertifiedController>(Name, Make(config, options), TubeMpcOf(config, options));
}

constexpr char kRmpcFollowerStopper[] = "rmpc_follower_stopper";
constexpr char kRmpcPiSaturation[] = "rmpc_pi_saturation";

}  // namespace

const std::vector<ControllerDescriptor>& ControllerRegistry() {
  using namespace controller_names;
  // name, certified, needs a policy, default scenario ("": world.scenario), factory
  static const std::vector<ControllerDescriptor> registry = {
      {kIdm, false, false, "A",
       [](const ExperimentConfig& c, const ControllerOptions&) -> std::unique_ptr<Controller> {
         return std::make_unique<IdmController>(c.world.idm, c.world.idm.time_headway);
       }},
      {kRmpc, true, false, "",
       [](const ExperimentConfig& c, const ControllerOptions& o) -> std::unique_ptr<Controller> {
         return std::make_unique<RmpcController>(TubeMpcOf(c, o));
       }},
      {kRmpcRl, true, true, "", Certified<kRmpcRl, Policy>},
      {kRl, false, true, "", Policy},
      {"follower_stopper", false, false, "", Stopper},
      {kRmpcFollowerStopper, true, false, "", Certified<kRmpcFollowerStopper, Stopper>},
      {kAdversarialMax, true, false, "", Certified<kAdversarialMax, Adversarial<AdversarialProposal::Kind::kMax>>},
      {kAdversarialRandom, true, false, "", Certified<kAdversarialRandom, Adversarial<AdversarialProposal::Kind::kRandom>>},
      {"pi_saturation", false, false, "", PiSat},
      {kRmpcPiSaturation, true, false, "", Certified<kRmpcPiSaturation, PiSat>},
  };
  return registry;
}

const ControllerDescriptor& FindController(const std::string& name) {
  for (const auto& d : ControllerRegistry())
    if (d.name == name) return d;
  std::string known;
  for (const auto& d : ControllerRegistry()) known += (known.empty() ? "" : ", ") + d.name;
  throw ConfigError("unknown controller '" + name + "' (known: " + known + ")");
}

std::vector<std::string> ControllerNames() {
  std::vector<std::string> names;
  for (const auto& d : ControllerRegistry()) names.push_back(d.name);
  return names;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options) {
  const ControllerDescriptor& d = FindController(name);
  if (d.certified) RequireDisturbanceWithinMpcBound(config);
  if (d.needs_policy && options.policy_path.empty())
    throw ConfigError("controller '" + name + "' needs --policy policy.pt");
  return d.factory(config, options);
}

}  // namespace ecodrive
