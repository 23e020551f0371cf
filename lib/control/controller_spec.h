#pragma once
/// @file The one parser of controller specs ("LABEL[:FACTORY[:SCENARIO]]" with policies
/// "LABEL=path"), for the evaluation, sweeps and the SUMO co-simulation: every spec is checked
/// against the controller registry before anything is run or written.

#include <optional>
#include <string>
#include <vector>

#include "lib/config/experiment_config.h"

namespace ecodrive {

/// One controller of a run.
struct ControllerSpec {
  std::string label;     ///< the output's controller column (unique)
  std::string factory;   ///< its registry name
  std::optional<WorldScenario> scenario;  ///< world scenario A (no CAV), B or C (none where specs have none)
  std::string policy;    ///< policy file (empty for a controller that needs none)
};

/// Where specs come from, for the messages, and what they may contain.
struct ControllerSpecSource {
  std::string key;           ///< e.g. "eval.controllers"
  std::string policies_key;  ///< e.g. "eval.policies / --policy"
  bool with_scenario = true; ///< LABEL[:FACTORY[:SCENARIO]]; false: LABEL[:FACTORY]
};

/// Parses `entries` and attaches `policies` ("LABEL=path"; later ones win) by label. Throws
/// ConfigError, naming the key and the entry, for a malformed entry, an unknown controller, a
/// bad scenario, a duplicate label, a policy for no label, a controller that needs a policy
/// and has none, or (for a certified controller) noise beyond the certificate's W.
std::vector<ControllerSpec> ParseControllerSpecs(const std::vector<std::string>& entries,
                                                 const std::vector<std::string>& policies,
                                                 const ControllerSpecSource& source, const ExperimentConfig& config);

/// Loads every spec's policy once (a missing or damaged file fails here, before a run starts).
void CheckPolicyFiles(const std::vector<ControllerSpec>& specs);

}  // namespace ecodrive
