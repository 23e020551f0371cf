#include "lib/control/policy_settings.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "lib/config/config_error.h"
#include "lib/control/controller_table.h"
#include "lib/core/csv_line.h"
#include "lib/core/number_text.h"

namespace ecodrive {
namespace {

// The shortest text that reads back as v (0.3, not 0.29999999999999999).
std::string Text(double v) {
  for (int digits = 15;; ++digits) {
    std::ostringstream o;
    o.precision(digits);
    o << v;
    if (digits >= 17 || std::stod(o.str()) == v) return o.str();
  }
}
std::string Text(bool v) { return v ? "true" : "false"; }
std::string Text(int v) { return std::to_string(v); }
std::string Text(const std::string& v) { return v; }
template <class E, std::enable_if_t<IsChoice<E>::value, int> = 0>
std::string Text(E v) {
  return ChoiceText(v);  // the YAML word: the sidecar reads as before the enums
}

using Scope = PolicySetting::Scope;

// The same value: the same text, or the same number (a sidecar written with other digits).
bool SameValue(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const auto x = number_text::ParseReal(a), y = number_text::ParseReal(b);
  return x && y && *x == *y;
}

}  // namespace

PolicySettings PolicySettingsOf(const ExperimentConfig& c, const std::string& predictor) {
  const MpcConfig& m = c.mpc;
  const DynamicsConfig& d = c.world.dynamics;
  const KeepUpGuardConfig& g = c.controllers.policy_keep_up;
  return {
      {"train.algorithm", Text(c.train.algorithm), Scope::kRecorded},
      {"mpc.objective", Text(m.objective), Scope::kCertified},
      {"mpc.r_l", Text(m.r_l), Scope::kCertified},
      {"mpc.intervention_regularizer", Text(m.intervention_regularizer), Scope::kCertified},
      {"mpc.horizon", Text(m.horizon), Scope::kCertified},
      {"mpc.disturbance_bound", Text(m.disturbance_bound), Scope::kCertified},
      {"mpc.x1_min", Text(m.x1_min), Scope::kCertified},
      {"mpc.x2_min", Text(m.x2_min), Scope::kCertified},
      {"mpc.x2_max", Text(m.x2_max), Scope::kCertified},
      {"mpc.x2_max_hard", Text(m.x2_max_hard), Scope::kCertified},
      {"mpc.u_min", Text(m.u_min), Scope::kCertified},
      {"mpc.u_max", Text(m.u_max), Scope::kCertified},
      {"mpc.terminal_set", Text(m.terminal_set), Scope::kCertified},
      {"mpc.backup", Text(m.backup), Scope::kCertified},
      {"mpc.brake_savable", Text(m.brake_savable), Scope::kCertified},
      {"predictor", Text(predictor), Scope::kCertified},
      {"world.scenario", Text(c.world.scenario), Scope::kAlways},
      {"world.dynamics.tau", Text(d.tau), Scope::kAlways},
      {"world.dynamics.headway", Text(d.headway), Scope::kAlways},
      // The keep-up guard shapes what the policy's actions do, with or without the certifier.
      {"controllers.policy_keep_up.enabled", Text(g.enabled), Scope::kAlways},
      {"controllers.policy_keep_up.time_gap_max", Text(g.time_gap_max), Scope::kAlways},
      {"controllers.policy_keep_up.standstill_gap", Text(g.standstill_gap), Scope::kAlways},
      {"controllers.policy_keep_up.catch_up_speed", Text(g.catch_up_speed), Scope::kAlways},
      {"controllers.policy_keep_up.catch_up_distance", Text(g.catch_up_distance), Scope::kAlways},
      {"controllers.policy_keep_up.response_time", Text(g.response_time), Scope::kAlways},
  };
}

std::string PolicySettingsPath(const std::string& policy_path) {
  const std::string ext = ".pt";
  const bool pt = policy_path.size() > ext.size() && policy_path.compare(policy_path.size() - ext.size(), ext.size(), ext) == 0;
  return (pt ? policy_path.substr(0, policy_path.size() - ext.size()) : policy_path) + ".settings.yaml";
}

std::string PolicySettingsText(const PolicySettings& settings) {
  std::string o =
      "# The settings this policy was trained with (issue 24 item 3). evaluate, simulate and cosim refuse a run\n"
      "# whose settings differ unless given --allow-policy-mismatch. predictor: world.disturbance.predictor\n"
      "# (cosim.predictor in SUMO).\n";
  for (const auto& s : settings) o += s.key + ": " + s.value + "\n";
  return o;
}

PolicySettings ReadPolicySettings(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the policy's settings file");
  const PolicySettings known = PolicySettingsOf(ExperimentConfig(), "");
  PolicySettings out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    StripCarriageReturn(line);
    if (IsBlankLine(line) || line[0] == '#') continue;
    const auto colon = line.find(": ");
    if (colon == std::string::npos)
      throw ConfigError(path + ":" + std::to_string(number) + ": expected 'key: value', got '" + line + "'");
    PolicySetting s{line.substr(0, colon), line.substr(colon + 2)};
    bool found = false;
    for (const auto& k : known)
      if (k.key == s.key) {
        s.scope = k.scope;
        found = true;
      }
    if (!found) throw ConfigError(path + ":" + std::to_string(number) + ": unknown policy setting '" + s.key + "'");
    out.push_back(std::move(s));
  }
  return out;
}

void CheckPolicySettings(const std::vector<ControllerSpec>& specs, const ExperimentConfig& config,
                         const std::string& predictor, bool allow_mismatch, std::ostream& warn) {
  const PolicySettings run = PolicySettingsOf(config, predictor);
  for (const auto& spec : specs) {
    if (spec.policy.empty()) continue;
    const std::string sidecar = PolicySettingsPath(spec.policy);
    if (!std::filesystem::exists(sidecar)) {
      warn << "warning: policy " << spec.policy << " has no settings file " << sidecar
           << " (exported before policies carried their settings): its certifier, predictor and observation "
              "settings are not checked\n";
      continue;
    }
    const bool certified = FindController(spec.factory).certified;
    std::string mismatches;
    for (const auto& trained : ReadPolicySettings(sidecar)) {
      if (trained.scope == PolicySetting::Scope::kRecorded) continue;
      if (trained.scope == PolicySetting::Scope::kCertified && !certified) continue;
      for (const auto& now : run)
        if (now.key == trained.key && !SameValue(now.value, trained.value))
          mismatches += "\n  " + trained.key + ": trained with " + trained.value + ", this run has " + now.value;
    }
    if (mismatches.empty()) continue;
    const std::string message = "policy " + spec.policy + " of '" + spec.label + "' (" + spec.factory +
                                ") was trained with other settings (" + sidecar + "):" + mismatches;
    if (!allow_mismatch) throw ConfigError(message + "\n(pass --allow-policy-mismatch to run it anyway)");
    warn << "warning: " << message << "\n(run anyway: --allow-policy-mismatch)\n";
  }
}

}  // namespace ecodrive
