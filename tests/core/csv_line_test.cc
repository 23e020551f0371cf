// The one CSV line splitter (lib/core/csv_line.h), checked against hand-written cell lists.
#include "lib/core/csv_line.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ecodrive {
namespace {

using Cells = std::vector<std::string>;

TEST(CsvLine, SplitsAtEveryCommaAndTrimsBlanksAndTabs) {
  EXPECT_EQ(SplitCsvLine("x1,x2,u_rl"), (Cells{"x1", "x2", "u_rl"}));
  EXPECT_EQ(SplitCsvLine(" 1 ,\t2\t, 3 4 "), (Cells{"1", "2", "3 4"}));  // inner blanks stay
  EXPECT_EQ(SplitCsvLine("1,,3,"), (Cells{"1", "", "3", ""}));          // n commas: n + 1 cells
  EXPECT_EQ(SplitCsvLine(",  ,"), (Cells{"", "", ""}));
  EXPECT_EQ(SplitCsvLine(""), (Cells{""}));
}

TEST(CsvLine, StripsTheLineEndAndTheByteOrderMarkOnly) {
  std::string crlf = "a,b\r";
  StripCarriageReturn(crlf);
  EXPECT_EQ(crlf, "a,b");
  StripCarriageReturn(crlf);  // nothing left to strip
  EXPECT_EQ(crlf, "a,b");

  std::string bom = "\xEF\xBB\xBFx1,x2";
  StripByteOrderMark(bom);
  EXPECT_EQ(SplitCsvLine(bom), (Cells{"x1", "x2"}));
  std::string partial = "\xEF\xBBx1";  // not a whole mark: left as it is
  StripByteOrderMark(partial);
  EXPECT_EQ(partial, "\xEF\xBBx1");
  std::string inner = "x1,\xEF\xBB\xBFx2";  // a mark inside the line is data
  StripByteOrderMark(inner);
  EXPECT_EQ(inner, "x1,\xEF\xBB\xBFx2");
}

TEST(CsvLine, JoinWritesWhatSplitReadsBack) {
  EXPECT_EQ(JoinCsvLine({"x1", "x2", "u_rl"}), "x1,x2,u_rl\n");
  EXPECT_EQ(JoinCsvLine({"1", "", "3", ""}), "1,,3,\n");
  EXPECT_EQ(JoinCsvLine({}), "\n");
  const Cells cells = {"case", "idm_c:idm:C", "", "-0.5", "nan"};
  std::string line = JoinCsvLine(cells);
  line.pop_back();  // the '\n' a reader's getline removes
  EXPECT_EQ(SplitCsvLine(line), cells);
}

TEST(CsvLine, JoinRefusesACellThatWouldShiftTheColumns) {
  for (const std::string bad : {"a,b", "a\nb", "a\r"}) {
    try {
      JoinCsvLine({"ok", bad});
      FAIL() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("CSV cell 1 "), std::string::npos) << e.what();
    }
  }
}

TEST(CsvLine, BlankLinesHoldOnlyBlanksAndTabs) {
  EXPECT_TRUE(IsBlankLine(""));
  EXPECT_TRUE(IsBlankLine(" \t "));
  EXPECT_FALSE(IsBlankLine(" , "));
  EXPECT_FALSE(IsBlankLine("0"));
}

}  // namespace
}  // namespace ecodrive
