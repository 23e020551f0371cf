// The one number formatter (lib/core/number_format.h), checked against texts worked out by
// hand (digits of the decimal expansions, printf's rounding to the nearest representable).
#include "lib/core/number_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <locale>
#include <string>

#include "lib/core/number_text.h"

namespace ecodrive {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(NumberFormat, SignificantDigitsAsPrintfG) {
  EXPECT_EQ(FormatNumber(1.0 / 3.0, Significant(10)), "0.3333333333");
  EXPECT_EQ(FormatNumber(1.0 / 3.0, kLogNumber), "0.333333333333");
  EXPECT_EQ(FormatNumber(0.1, kExactNumber), "0.10000000000000001");  // 0.1's double, 17 digits
  EXPECT_EQ(FormatNumber(2.0 / 3.0, Significant(4)), "0.6667");
  EXPECT_EQ(FormatNumber(300, kDataNumber), "300");  // no trailing zeros or point
  EXPECT_EQ(FormatNumber(-0.1, kLogNumber), "-0.1");
  EXPECT_EQ(FormatNumber(1e21, kDataNumber), "1e+21");      // exponent beyond the digits
  EXPECT_EQ(FormatNumber(1.5e-7, kDataNumber), "1.5e-07");  // exponent below 1e-4
  EXPECT_EQ(FormatNumber(123456789012.0, kDataNumber), "1.23456789e+11");
  EXPECT_EQ(FormatNumber(-0.0, kDataNumber), "-0");
  EXPECT_EQ(FormatNumber(9223372036854775807.0, kExactNumber), "9.2233720368547758e+18");  // 2^63
}

TEST(NumberFormat, FixedDecimalsAsPrintfF) {
  EXPECT_EQ(FormatNumber(2.0 / 3.0, Decimals(2)), "0.67");
  EXPECT_EQ(FormatNumber(12.0, Decimals(1)), "12.0");
  EXPECT_EQ(FormatNumber(1e21, Decimals(0)), "1000000000000000000000");
  EXPECT_EQ(FormatNumber(0.125, Decimals(2)), "0.12");  // exactly half: to even
  EXPECT_EQ(FormatNumber(-1.0 / 3.0, Decimals(3)), "-0.333");
}

TEST(NumberFormat, NonFiniteValuesInEachSpelling) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(FormatNumber(nan, kDataNumber), "nan");
  EXPECT_EQ(FormatNumber(-nan, kDataNumber), "nan");  // a NaN's sign is never written
  EXPECT_EQ(FormatNumber(kInf, Decimals(2)), "inf");
  EXPECT_EQ(FormatNumber(-kInf, kLogNumber), "-inf");
  EXPECT_EQ(FormatNumber(nan, Significant(17, NonFiniteSpelling::kJson)), "null");
  EXPECT_EQ(FormatNumber(kInf, Significant(17, NonFiniteSpelling::kJson)), "\"inf\"");
  EXPECT_EQ(FormatNumber(-kInf, Significant(17, NonFiniteSpelling::kJson)), "\"-inf\"");
  EXPECT_EQ(FormatNumber(nan, Decimals(2, NonFiniteSpelling::kTable)), "–");
  EXPECT_EQ(FormatNumber(kInf, Decimals(2, NonFiniteSpelling::kTable)), "∞");
  EXPECT_EQ(FormatNumber(-kInf, Decimals(2, NonFiniteSpelling::kTable)), "−∞");
}

// 17 digits read back to the same double through the project's parser; words too.
TEST(NumberFormat, ExactTextReadsBackThroughTheParser) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-310, 6.02214076e23, std::nextafter(1.0, 2.0), kInf, -kInf}) {
    const auto back = number_text::ParseReal(FormatNumber(v, kExactNumber));
    ASSERT_TRUE(back.has_value()) << v;
    EXPECT_EQ(*back, v);
  }
  EXPECT_TRUE(std::isnan(*number_text::ParseReal(FormatNumber(std::nan(""), kExactNumber))));
}

// A global C++ locale with a decimal comma and digit grouping (as a host program may set)
// does not change the text.
struct CommaPoint : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

TEST(NumberFormat, IndependentOfTheGlobalLocale) {
  const std::locale before = std::locale::global(std::locale(std::locale::classic(), new CommaPoint));
  const std::string half = FormatNumber(0.5, kDataNumber), big = FormatNumber(1234567.25, Decimals(2));
  std::locale::global(before);
  EXPECT_EQ(half, "0.5");
  EXPECT_EQ(big, "1234567.25");
}

}  // namespace
}  // namespace ecodrive
