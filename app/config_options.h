#pragma once
/// @file The options every config-driven subcommand shares: CONFIG, --set, --data-dir.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "lib/config/bounds.h"
#include "lib/config/config_loader.h"
#include "lib/core/number_text.h"

namespace ecodrive::app {

/// CLI11 check of a numeric flag with the config keys' Bounds, so a flag accepts exactly
/// what the matching key would: a finite number (an integer for `integer`) in `bounds`.
inline CLI::Validator InBounds(Bounds bounds, bool integer = false) {
  const std::string expected = bounds.Describe(integer ? "an integer" : "a finite number");
  return CLI::Validator(
      [bounds, integer, expected](std::string& text) -> std::string {
        bool ok = false;
        if (integer) {
          const auto v = number_text::ParseInteger<int>(text);
          ok = v && bounds.Contains(static_cast<double>(*v));
        } else {
          const auto v = number_text::ParseReal(text);
          ok = v && bounds.Contains(*v);
        }
        return ok ? std::string() : "expected " + expected + ", got '" + text + "'";
      },
      expected);
}

struct ConfigOptions {
  std::string path;
  std::vector<std::string> overrides;
  std::string data_dir;

  /// @param required whether CONFIG must be given (else the embedded defaults apply)
  void AddTo(CLI::App* cmd, bool required = false) {
    auto* opt = cmd->add_option("config", path, "YAML experiment config (see configs/)");
    if (required) opt->required();
    opt->check(CLI::ExistingFile);
    cmd->add_option("--set", overrides, "override a config key: --set world.episode_steps=100")
        ->type_name("KEY=VALUE");
    cmd->add_option("--data-dir", data_dir,
                    "directory of the real data (default: config data_dir, or $ECODRIVE_DATA_DIR)");
  }

  ExperimentConfig Load() const {
    ExperimentConfig config = LoadExperimentConfig(path, overrides);
    if (!data_dir.empty()) config.data_dir = data_dir;
    return config;
  }
};

}  // namespace ecodrive::app
