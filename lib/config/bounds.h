#pragma once
/// @file Numeric bounds attached to config fields, checked when a config is loaded.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

namespace ecodrive {

/// A closed or open interval a numeric config value must lie in.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  /// Non-finite values (NaN, ±inf) are never contained: an infinite gain or step passes
  /// "> 0" but breaks every computation after it.
  bool Contains(double x) const {
    if (!std::isfinite(x)) return false;
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
  }
  /// An end point as text: integers in full (2147483647, not 2.14748e+09), others as %g.
  static std::string Number(double x) {
    std::ostringstream s;
    if (x == std::floor(x) && std::fabs(x) < 1e18) {
      s << static_cast<long long>(x);
    } else {
      s << x;
    }
    return s.str();
  }
  /// In words, e.g. "a finite number > 0" or, with noun "an integer", "an integer in [1, 10]".
  std::string Describe(const char* noun = "a finite number") const { return DescribeWith(noun, &Number); }
  /// As Describe, with each finite end point written by `number(double) -> std::string`.
  template <class Format>
  std::string DescribeWith(const char* noun, Format number) const {
    std::ostringstream s;
    const bool has_lo = lo > -std::numeric_limits<double>::infinity();
    const bool has_hi = hi < std::numeric_limits<double>::infinity();
    if (has_lo && has_hi) {
      s << noun << " in " << (lo_open ? "(" : "[") << number(lo) << ", " << number(hi) << (hi_open ? ")" : "]");
    } else if (has_lo) {
      s << noun << " " << (lo_open ? "> " : ">= ") << number(lo);
    } else if (has_hi) {
      s << noun << " " << (hi_open ? "< " : "<= ") << number(hi);
    } else {
      s << noun;
    }
    return s.str();
  }
};

/// The intersection of two intervals (a field's bounds with the range of its C++ type).
inline Bounds Intersect(const Bounds& a, const Bounds& b) {
  Bounds r;
  r.lo = std::max(a.lo, b.lo);
  r.lo_open = (a.lo == r.lo && a.lo_open) || (b.lo == r.lo && b.lo_open);
  r.hi = std::min(a.hi, b.hi);
  r.hi_open = (a.hi == r.hi && a.hi_open) || (b.hi == r.hi && b.hi_open);
  return r;
}

/// In words for an integer field of type T: `bounds` within T's range, each end written as
/// an integer of T in full, e.g. "an integer in [0, 9223372036854775807]" for an int64 >= 0
/// (not 9.22337e+18: the largest int64 has no double, its nearest double is 2^63).
template <class T>
std::string DescribeInteger(const Bounds& bounds, const char* noun = "an integer") {
  static_assert(std::is_integral_v<T>, "DescribeInteger is for integer fields");
  using Limits = std::numeric_limits<T>;
  const Bounds within = Intersect(bounds, {static_cast<double>(Limits::min()), static_cast<double>(Limits::max())});
  return within.DescribeWith(noun, [](double x) {
    if (x >= static_cast<double>(Limits::max())) return std::to_string(Limits::max());
    if (x <= static_cast<double>(Limits::min())) return std::to_string(Limits::min());
    if (x == std::floor(x)) return std::to_string(static_cast<T>(x));  // |x| < 2^63: exact
    return Bounds::Number(x);
  });
}

inline Bounds Any() { return {}; }
inline Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Bounds NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline Bounds AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
inline Bounds AtMost(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, false}; }
inline Bounds Between(double lo, double hi) { return {lo, hi, false, false}; }
/// (0, 1] — rates, probabilities and decay factors.
inline Bounds UnitInterval() { return {0.0, 1.0, true, false}; }

}  // namespace ecodrive
