#pragma once
/// @file Numeric bounds attached to config fields, checked when a config is loaded.

#include <limits>
#include <sstream>
#include <string>

namespace ecodrive {

/// A closed or open interval a numeric config value must lie in.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double x) const {
    if (!(x == x)) return false;  // NaN is never valid
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
  }
  std::string Describe() const {
    std::ostringstream s;
    const bool has_lo = lo > -std::numeric_limits<double>::infinity();
    const bool has_hi = hi < std::numeric_limits<double>::infinity();
    if (has_lo && has_hi) {
      s << "a number in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    } else if (has_lo) {
      s << "a number " << (lo_open ? "> " : ">= ") << lo;
    } else if (has_hi) {
      s << "a number " << (hi_open ? "< " : "<= ") << hi;
    } else {
      s << "a finite number";
    }
    return s.str();
  }
};

inline Bounds Any() { return {}; }
inline Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Bounds NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline Bounds AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
inline Bounds AtMost(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, false}; }
inline Bounds Between(double lo, double hi) { return {lo, hi, false, false}; }
/// (0, 1] — rates, probabilities and decay factors.
inline Bounds UnitInterval() { return {0.0, 1.0, true, false}; }

}  // namespace ecodrive
