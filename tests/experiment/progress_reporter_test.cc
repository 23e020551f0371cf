// Progress lines: task prefix, counts, percentage and units as configured; durations.
#include <gtest/gtest.h>

#include <sstream>

#include "lib/run/progress_reporter.h"

namespace ecodrive {
namespace {

TEST(ProgressReporter, PlainLinesNameTheTaskAndItsUnits) {
  std::ostringstream out;
  ProgressReporter p(8, out, /*live=*/false, 1e9, ProgressUnits{"evaluation", "episodes", "steps"});
  p.Update(0, 0, "");
  p.Finish(2, 600, "done");
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("evaluation: 0/8 episodes   0.0%", 0), 0u) << text;
  EXPECT_NE(text.find("\nevaluation: 2/8 episodes  25.0%"), std::string::npos) << text;
  EXPECT_NE(text.find(" steps/s"), std::string::npos) << text;
  EXPECT_NE(text.find("  done\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("training"), std::string::npos) << text;
}

TEST(ProgressReporter, DefaultsDescribeTraining) {
  std::ostringstream out;
  ProgressReporter p(4, out, false);
  p.Update(1, 300, "");
  EXPECT_EQ(out.str().rfind("training: 1/4 episodes  25.0%", 0), 0u) << out.str();
  EXPECT_NE(out.str().find(" transitions/s"), std::string::npos);
}

TEST(ProgressReporter, FormatsDurations) {
  EXPECT_EQ(ProgressReporter::FormatDuration(0), "00:00");
  EXPECT_EQ(ProgressReporter::FormatDuration(754), "12:34");
  EXPECT_EQ(ProgressReporter::FormatDuration(3723), "1:02:03");
  EXPECT_EQ(ProgressReporter::FormatDuration(-1), "--:--");
}

}  // namespace
}  // namespace ecodrive
