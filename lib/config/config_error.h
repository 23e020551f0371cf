#pragma once
/// @file Error type for bad configuration input (file, key path and expectation).

#include <stdexcept>
#include <string>

namespace ecodrive {

/// Thrown for any invalid configuration: the message names the source (file or
/// `--set`), the dotted key path, what was expected and what was found.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ecodrive
