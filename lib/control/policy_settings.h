#pragma once
/// @file The settings a policy was trained with that change what it does or sees (issue 24
/// item 3): written by training and `ecodrive export` next to the policy (X.pt →
/// X.settings.yaml, so the policy's own bytes do not change), compared by evaluate, simulate
/// and cosim with the run's before anything runs. Under another certifier objective a policy
/// does something else entirely; this makes such a run a decision, not an accident.

#include <ostream>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"
#include "lib/control/controller_spec.h"

namespace ecodrive {

/// One setting: its config key (or `predictor`: world.disturbance.predictor in the simulated
/// world, cosim.predictor in SUMO) and its value as text.
struct PolicySetting {
  std::string key, value;
  /// Compared for certified controllers only (what the certifier does with the action);
  /// otherwise always (what the policy observes). train.algorithm is recorded, not compared.
  enum class Scope { kCertified, kAlways, kRecorded } scope = Scope::kAlways;
};
using PolicySettings = std::vector<PolicySetting>;

/// The settings of `config` as a run applies them to a policy, with the run's `predictor`.
PolicySettings PolicySettingsOf(const ExperimentConfig& config, const std::string& predictor);

/// X.pt → X.settings.yaml (another name: NAME.settings.yaml).
std::string PolicySettingsPath(const std::string& policy_path);

/// The sidecar's text: a comment, then one `key: value` line per setting.
std::string PolicySettingsText(const PolicySettings& settings);

/// Reads a sidecar; ConfigError naming file and line for a malformed line or an unknown key.
PolicySettings ReadPolicySettings(const std::string& path);

/// Checks every spec's policy against the run's settings: a policy without a sidecar gets a
/// warning on `warn`; a mismatch is a ConfigError naming the policy, each key and both values
/// (or, with `allow_mismatch`, a warning). `predictor`: the run's (see PolicySetting).
void CheckPolicySettings(const std::vector<ControllerSpec>& specs, const ExperimentConfig& config,
                         const std::string& predictor, bool allow_mismatch, std::ostream& warn);

}  // namespace ecodrive
