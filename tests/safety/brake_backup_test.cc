// The brake backup's worst-case gap against hand calculations.
#include <gtest/gtest.h>

#include "lib/safety/brake_backup.h"

namespace ecodrive {
namespace {

TEST(BrakeBackup, InputBrakesAtTheLimitAndStopsExactly) {
  EXPECT_DOUBLE_EQ(BrakeBackupInput(20.0, -3.0, 0.5), -3.0);
  EXPECT_DOUBLE_EQ(BrakeBackupInput(1.0, -3.0, 0.5), -2.0);  // stands after this step
  EXPECT_DOUBLE_EQ(BrakeBackupInput(0.0, -3.0, 0.5), 0.0);
}

TEST(BrakeBackup, EqualSpeedsAndDecelerationsKeepTheGap) {
  EXPECT_NEAR(BrakeBackupMinGap(7.0, 15.0, 15.0, -3.0, 3.0, 0.5), 7.0, 1e-12);
}

TEST(BrakeBackup, FasterCavLosesTheDifferenceOfStoppingDistances) {
  // Speeds multiples of 3 m/s² · 0.5 s, so both stop exactly on a sample and the distance
  // of braking from v is v²/(2·3): 18²/6 − 9²/6 = 40.5 m, lost by the end (the CAV is
  // faster until it stands).
  EXPECT_NEAR(BrakeBackupMinGap(50.0, 18.0, 9.0, -3.0, 3.0, 0.5), 50.0 - 40.5, 1e-9);
}

TEST(BrakeBackup, HarderBrakingLeaderCostsMore) {
  // Leader at 6 m/s² from 12 m/s: 12²/12 = 12 m; CAV at 3 m/s²: 12²/6 = 24 m. The leader is
  // slower from the first step on, so the minimum is at the end: 30 − (24 − 12).
  EXPECT_NEAR(BrakeBackupMinGap(30.0, 12.0, 12.0, -3.0, 6.0, 0.5), 18.0, 1e-9);
  // A slower CAV behind a faster leader never loses gap.
  EXPECT_NEAR(BrakeBackupMinGap(5.0, 3.0, 20.0, -3.0, 3.0, 0.5), 5.0, 1e-12);
}

}  // namespace
}  // namespace ecodrive
