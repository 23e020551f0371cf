// Leader/follower change classification by id and gap (hand-made cases).
#include <gtest/gtest.h>

#include "lib/cosim/neighbour_change.h"

namespace ecodrive::cosim {
namespace {

constexpr double kLookahead = 150.0, kMargin = 1.0;

LeaderChange Classify(const std::string& a, double ga, const std::string& b, double gb, double closing = 0.0) {
  return ClassifyLeaderChange(a, ga, b, gb, kLookahead, closing, kMargin);
}

TEST(NeighbourChange, SameLeaderIsNoChange) {
  EXPECT_EQ(Classify("a", 30, "a", 10), LeaderChange::kNone);  // even when the gap drops: it braked
  EXPECT_EQ(Classify("", 150, "", 150), LeaderChange::kNone);
}

TEST(NeighbourChange, ACloserNewLeaderIsACutIn) {
  EXPECT_EQ(Classify("a", 30, "b", 8), LeaderChange::kCutIn);
  EXPECT_EQ(Classify("", 150, "b", 40), LeaderChange::kCutIn);  // into a free road, well inside the look-ahead
}

TEST(NeighbourChange, AFartherOrNoLeaderIsACutOut) {
  EXPECT_EQ(Classify("a", 30, "b", 70), LeaderChange::kCutOut);
  EXPECT_EQ(Classify("a", 30, "", 150), LeaderChange::kCutOut);
}

TEST(NeighbourChange, CrossingTheLookaheadIsNoEvent) {
  // A leader 10 m/s slower than the CAV enters the look-ahead: up to 5 m closed in a 0.5 s step.
  EXPECT_EQ(Classify("", 150, "b", 146, 5.0), LeaderChange::kApproached);
  EXPECT_EQ(Classify("", 150, "b", 143.5, 5.0), LeaderChange::kCutIn);  // beyond what it could close
  EXPECT_EQ(Classify("a", 149.5, "", 150), LeaderChange::kLost);
}

TEST(NeighbourChange, Names) {
  EXPECT_EQ(ToString(LeaderChange::kCutIn), "cut_in");
  EXPECT_EQ(ToString(LeaderChange::kCutOut), "cut_out");
}

}  // namespace
}  // namespace ecodrive::cosim
