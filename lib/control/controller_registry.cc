#include "lib/control/controller_registry.h"

#include <stdexcept>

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
  return std::make_unique<PolicyController>(options.policy_path, ObservationDim(config.world.scenario),
                                            KeepUpGuard(config.controllers.policy_keep_up, config.mpc.u_max));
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

struct FactoryEntry {
  const char* name;  ///< a name of the descriptor table
  ControllerFactory factory;
};

/// One factory per row of ControllerTable(), in its order.
const std::vector<FactoryEntry>& Factories() {
  using namespace controller_names;
  static const std::vector<FactoryEntry> factories = {
      {kIdm,
       [](const ExperimentConfig& c, const ControllerOptions&) -> std::unique_ptr<Controller> {
         return std::make_unique<IdmController>(c.world.idm, c.world.idm.time_headway);
       }},
      {kRmpc,
       [](const ExperimentConfig& c, const ControllerOptions& o) -> std::unique_ptr<Controller> {
         return std::make_unique<RmpcController>(TubeMpcOf(c, o));
       }},
      {kRmpcRl, Certified<kRmpcRl, Policy>},
      {kRl, Policy},
      {kFollowerStopper, Stopper},
      {kRmpcFollowerStopper, Certified<kRmpcFollowerStopper, Stopper>},
      {kAdversarialMax, Certified<kAdversarialMax, Adversarial<AdversarialProposal::Kind::kMax>>},
      {kAdversarialRandom, Certified<kAdversarialRandom, Adversarial<AdversarialProposal::Kind::kRandom>>},
      {kPiSaturation, PiSat},
      {kRmpcPiSaturation, Certified<kRmpcPiSaturation, PiSat>},
  };
  return factories;
}

}  // namespace

std::vector<std::string> FactoryNames() {
  std::vector<std::string> names;
  for (const auto& f : Factories()) names.push_back(f.name);
  return names;
}

std::unique_ptr<Controller> MakeController(const std::string& name, const ExperimentConfig& config,
                                           const ControllerOptions& options) {
  const ControllerDescriptor& d = FindController(name);
  if (d.certified) RequireDisturbanceWithinMpcBound(config);
  if (d.needs_policy && options.policy_path.empty())
    throw ConfigError("controller '" + name + "' needs --policy policy.pt");
  for (const auto& f : Factories())
    if (name == f.name) return f.factory(config, options);
  // A row of the table without a factory is a programming error (FactoryNames' test).
  throw std::logic_error("controller '" + name + "' is in controller_table.cc but has no factory");
}

}  // namespace ecodrive
