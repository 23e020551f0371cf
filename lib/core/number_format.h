#pragma once
/// @file The one way the project writes a number as text (CSV cells, metrics logs, SUMO
/// XML, JSON, Markdown tables). Outputs differ in precision and in how they spell NaN and
/// ±inf; each passes its NumberFormat, so every file keeps the bytes it has always had
/// (the bitwise references of tests/data/bitwise_48c5bb6 pin them). The text of a finite
/// value is C's printf ("%.*g" / "%.*f") in the classic locale whatever the global locale,
/// and a kWords text reads back through number_text::ParseReal.

#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>
#include <string>

namespace ecodrive {

/// How NaN and ±inf are written (a NaN's sign is never written).
enum class NonFiniteSpelling {
  kWords,  ///< nan, inf, -inf (CSV, logs, XML: what the project's readers parse back)
  kJson,   ///< null, "inf", "-inf" (JSON has no literal for them)
  kTable,  ///< –, ∞, −∞ (Markdown tables read by people)
};

/// Precision and style of a number's text.
struct NumberFormat {
  enum class Notation {
    kSignificant,  ///< `digits` significant digits, exponent when needed (printf %.*g)
    kFixed,        ///< `digits` decimals, never an exponent (printf %.*f)
  };
  Notation notation = Notation::kSignificant;
  int digits = 10;
  NonFiniteSpelling non_finite = NonFiniteSpelling::kWords;
};

/// `digits` significant digits.
constexpr NumberFormat Significant(int digits, NonFiniteSpelling non_finite = NonFiniteSpelling::kWords) {
  return {NumberFormat::Notation::kSignificant, digits, non_finite};
}
/// `decimals` digits after the point.
constexpr NumberFormat Decimals(int decimals, NonFiniteSpelling non_finite = NonFiniteSpelling::kWords) {
  return {NumberFormat::Notation::kFixed, decimals, non_finite};
}

/// The precisions of the project's files, named once (they predate this helper and differ;
/// changing one changes the bytes of committed results).
/// Evaluation, sweep and co-simulation outputs: 10 significant digits.
inline constexpr NumberFormat kDataNumber = Significant(10);
/// Training metrics logs and `ecodrive certify` outputs: 12 significant digits.
inline constexpr NumberFormat kLogNumber = Significant(12);
/// Round-trip exact (17 significant digits: every double reads back to itself).
inline constexpr NumberFormat kExactNumber = Significant(17);

/// `v` as text in `format`.
inline std::string FormatNumber(double v, const NumberFormat& format) {
  if (std::isnan(v)) {
    switch (format.non_finite) {
      case NonFiniteSpelling::kWords: return "nan";
      case NonFiniteSpelling::kJson: return "null";
      case NonFiniteSpelling::kTable: return "–";
    }
  }
  if (std::isinf(v)) {
    switch (format.non_finite) {
      case NonFiniteSpelling::kWords: return v > 0 ? "inf" : "-inf";
      case NonFiniteSpelling::kJson: return v > 0 ? "\"inf\"" : "\"-inf\"";
      case NonFiniteSpelling::kTable: return v > 0 ? "∞" : "−∞";
    }
  }
  std::ostringstream s;
  s.imbue(std::locale::classic());
  if (format.notation == NumberFormat::Notation::kFixed) s << std::fixed;
  s << std::setprecision(format.digits) << v;
  return s.str();
}

}  // namespace ecodrive
