#pragma once
/// @file Checks an in-memory config struct against the bounds, choices and cross-field
/// conditions of its Visit member: the same rules the YAML reader applies, for configs
/// that were built or changed in code (bindings, sweeps, tests) instead of read from text.

#include <initializer_list>
#include <sstream>
#include <string>
#include <type_traits>

#include "lib/config/bounds.h"
#include "lib/config/config_error.h"
#include "lib/config/experiment_config.h"
#include "lib/config/yaml_reader.h"

namespace ecodrive {

class ConfigChecker {
 public:
  /// @param origin where the config came from, for messages (e.g. "Python ecodrive.Certifier")
  /// @param path   dotted key path of the struct visited ("" at the root)
  ConfigChecker(std::string origin, std::string path) : origin_(std::move(origin)), path_(std::move(path)) {}

  template <class T>
  void Field(const char* key, T& value, Bounds bounds = Any()) {
    if constexpr (IsVisitable<T>::value) {
      ConfigChecker nested(origin_, Join(key));
      value.Visit(nested);
    } else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
      // no bounds
    } else if constexpr (std::is_arithmetic_v<T>) {
      Number(Join(key), value, bounds);
    } else {  // std::vector of numbers or strings
      using E = typename T::value_type;
      if constexpr (std::is_arithmetic_v<E>) {
        for (std::size_t i = 0; i < value.size(); ++i) Number(Join(key) + "[" + std::to_string(i) + "]", value[i], bounds);
      }
    }
  }

  /// An enum set in code can only be outside its table through a cast.
  template <class E>
  void Choice(const char* key, E& value) {
    if (ChoiceWordOrNull(value) == nullptr) Fail(Join(key), DescribeChoice<E>(), ChoiceText(value));
  }

  void Removed(const char*, const char*) {}  // an in-memory config has no removed keys

  void Check(bool ok, const char* key, const std::string& expected) {
    if (!ok) throw ConfigError(origin_ + ": key '" + Join(key) + "': expected " + expected);
  }

 private:
  std::string Join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

  template <class T>
  void Number(const std::string& full, T value, const Bounds& bounds) const {
    if (bounds.Contains(static_cast<double>(value))) return;
    std::ostringstream got;
    got << value;
    if constexpr (std::is_integral_v<T>) {
      Fail(full, DescribeInteger<T>(bounds), got.str());
    } else {
      Fail(full, bounds.Describe(), got.str());
    }
  }

  [[noreturn]] void Fail(const std::string& full, const std::string& expected, const std::string& got) const {
    throw ConfigError(origin_ + ": key '" + full + "': expected " + expected + ", got " + got);
  }

  std::string origin_;
  std::string path_;
};

/// Checks a config built or changed in code with the rules LoadExperimentConfig applies to
/// YAML (bounds, choices, cross-field conditions). Throws ConfigError "<origin>: key 'a.b':
/// expected ..., got ...".
void ValidateExperimentConfig(const ExperimentConfig& config, const std::string& origin);

}  // namespace ecodrive
