#pragma once
/// @file Loading, overriding and writing experiment configs.

#include <string>
#include <vector>

#include "lib/config/config_error.h"
#include "lib/config/experiment_config.h"

namespace ecodrive {

/// Loads `path` (empty: the embedded defaults), applies `overrides` of the form
/// "a.b.c=value" (value parsed as YAML: numbers, strings, lists "[1, 2]"), then reads
/// everything strictly. Throws ConfigError naming the file/override, key and expectation.
/// A config written by an older version (it has keys that were removed since, which a
/// Visit member declares with Removed) loads with a note per removed key, saying what it
/// meant, and one naming the keys it lacks, which take today's defaults. The notes go to
/// `notes`, or to std::cerr as "ecodrive: note: ..." when `notes` is nullptr.
ExperimentConfig LoadExperimentConfig(const std::string& path,
                                      const std::vector<std::string>& overrides = {},
                                      std::vector<std::string>* notes = nullptr);

/// The config as YAML text, every key resolved (what a run directory records).
std::string ToYaml(const ExperimentConfig& config);

/// The data directory: $ECODRIVE_DATA_DIR when set; else config.data_dir, a relative one
/// taken from the current directory or, when it does not exist there, from the checkout
/// ecodrive was built in.
std::string ResolveDataDir(const ExperimentConfig& config);

}  // namespace ecodrive
