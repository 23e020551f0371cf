#pragma once
/// @file Strict parsing of numbers from text (config values, CSV cells): the whole text
/// must be the number, in decimal. One parser for every reader, so a config key and a CSV
/// cell accept and reject the same spellings.

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace ecodrive::number_text {

/// A decimal real "[+-]digits[.digits][(e|E)[+-]digits]", or inf/infinity/nan in any case
/// (also YAML's ".inf"/".nan"). Values below the smallest normal double are kept as the
/// denormal (or signed zero) they round to; values beyond the largest double give ±inf.
/// The result may therefore be non-finite: callers decide whether that is allowed.
/// nullopt: not a number (hex, blanks, trailing text, empty).
inline std::optional<double> ParseReal(std::string_view text) {
  std::string s(text);
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (!body.empty() && body.front() == '.' && body.size() > 1 && std::isalpha(static_cast<unsigned char>(body[1]))) {
    body.remove_prefix(1);  // YAML's .inf / .nan
  }
  std::string word(body);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (word == "inf" || word == "infinity") {
    return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  if (word == "nan") return std::numeric_limits<double>::quiet_NaN();
  // Decimal only: strtod would also take hex floats and leading blanks.
  bool digit = false;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digit = true;
    } else if (c != '.' && c != 'e' && c != 'E' && !((c == '+' || c == '-') && i > 0 && (body[i - 1] == 'e' || body[i - 1] == 'E'))) {
      return std::nullopt;
    }
  }
  if (!digit) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  // ERANGE on underflow (denormal or zero result) is fine; on overflow v is ±HUGE_VAL = ±inf.
  return v;
}

/// A decimal integer "[+-]digits" that fits T; nullopt when it is not one or does not fit.
template <class T>
std::optional<T> ParseInteger(std::string_view text) {
  static_assert(std::is_integral_v<T> && !std::is_same_v<T, bool>);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return std::nullopt;
  T value{};
  const auto [end, err] = std::from_chars(text.data(), text.data() + text.size(), value, 10);
  if (err != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace ecodrive::number_text
