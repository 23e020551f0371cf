#include "lib/control/controller_spec.h"

#include <algorithm>

#include "lib/config/config_error.h"
#include "lib/control/controller_registry.h"
#include "lib/control/model_assumptions.h"
#include "lib/rl/torchscript_policy.h"

namespace ecodrive {
namespace {

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (char c : s) {
    if (c == sep) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

}  // namespace

std::vector<ControllerSpec> ParseControllerSpecs(const std::vector<std::string>& entries,
                                                 const std::vector<std::string>& policies,
                                                 const ControllerSpecSource& source, const ExperimentConfig& config) {
  const std::string form = source.with_scenario ? "LABEL[:FACTORY[:SCENARIO]]" : "LABEL[:FACTORY]";
  std::vector<ControllerSpec> specs;
  for (const auto& entry : entries) {
    const auto parts = Split(entry, ':');
    if (parts.size() > (source.with_scenario ? 3u : 2u) || parts[0].empty())
      throw ConfigError(source.key + ": '" + entry + "' is not " + form);
    ControllerSpec s;
    s.label = parts[0];
    s.factory = parts.size() > 1 && !parts[1].empty() ? parts[1] : parts[0];
    const ControllerDescriptor* d = nullptr;
    try {
      d = &FindController(s.factory);
    } catch (const ConfigError& e) {
      throw ConfigError(source.key + ": '" + entry + "': " + e.what());
    }
    if (source.with_scenario) {
      s.scenario =
          parts.size() > 2 ? ParseChoice<WorldScenario>(parts[2]) : d->default_scenario.value_or(config.world.scenario);
      if (!s.scenario) throw ConfigError(source.key + ": '" + entry + "': scenario must be A, B or C");
    }
    for (const auto& o : specs)
      if (o.label == s.label) throw ConfigError(source.key + ": duplicate label '" + s.label + "'");
    specs.push_back(s);
  }
  for (const auto& p : policies) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
      throw ConfigError(source.policies_key + ": '" + p + "' is not LABEL=path");
    const std::string label = p.substr(0, eq);
    auto it = std::find_if(specs.begin(), specs.end(), [&](const ControllerSpec& s) { return s.label == label; });
    if (it == specs.end())
      throw ConfigError(source.policies_key + ": '" + p + "': no controller labelled '" + label + "' in " + source.key);
    it->policy = p.substr(eq + 1);
  }
  for (const auto& s : specs) {
    const ControllerDescriptor& d = FindController(s.factory);
    if (d.needs_policy && s.policy.empty())
      throw ConfigError(source.key + ": '" + s.label + "' (" + s.factory + ") needs a policy: --policy " + s.label +
                        "=path/policy.pt");
    if (d.certified) RequireDisturbanceWithinMpcBound(config);
  }
  return specs;
}

void CheckPolicyFiles(const std::vector<ControllerSpec>& specs) {
  for (const auto& s : specs)
    if (!s.policy.empty()) TorchScriptPolicy{s.policy};
}

}  // namespace ecodrive
