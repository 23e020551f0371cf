#pragma once
/// @file The one number format of the co-simulation's files (SUMO XML and CSV): shortest
/// round-trip-safe text at 10 significant digits, deterministic for a given value.

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace ecodrive::cosim {

inline std::string Num(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

/// `digits` decimals (tables); non-finite values as Num writes them.
inline std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return Num(v);
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

}  // namespace ecodrive::cosim
