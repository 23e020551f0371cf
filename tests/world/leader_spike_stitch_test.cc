// D14: speed spikes in leader data are rejected at load (file, line), real data is not.
// D17: stitching never blends a seam harder than world.leader.stitch_accel_bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

const std::string kData = ECODRIVE_SHARED_DATA;

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(ECODRIVE_BINARY_DIR) + "/world_spike_test_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string DataErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

bool Has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(LeaderSpikes, ZeroTo75To0IsRejectedWithFileAndLine) {
  const auto cycle = TempFile("cycle.csv", "time_s,speed_mps\n0,0\n1,0\n2,75\n3,0\n4,0\n");
  const std::string m = DataErrorMessage([&] { LoadDriveCycle(cycle, 0.5); });
  EXPECT_TRUE(Has(m, cycle + ":4:2")) << m;  // the row with 75 (line 4), column speed_mps
  EXPECT_TRUE(Has(m, "world.leader.accel_limit = 30")) << m;
  EXPECT_TRUE(Has(m, "spike")) << m;
  // The same spike in an NGSIM event at 0.1 s (750 m/s²), and in a platoon.
  const std::string header = "event_id,k,t_s,spacing_m,v_follower_mps,dv_mps,v_leader_mps\n";
  const auto events = TempFile("events.csv", header + "3,0,0.0,19,8,0,0\n3,1,0.1,19,8,0,75\n3,2,0.2,19,8,0,0\n");
  EXPECT_TRUE(Has(DataErrorMessage([&] { LoadNgsimEventLeaders(events, 0.5); }), events + ":3:7")) << events;
  const auto platoon = TempFile("platoon.csv",
                                "platoon_lane,pos_from_rear,k,t_s,v_mps,a_mps2,space_headway_m\n"
                                "1,0,0,0.0,0,0,20\n1,0,1,0.1,75,0,20\n1,0,2,0.2,0,0,20\n");
  EXPECT_TRUE(Has(DataErrorMessage([&] { LoadNgsimPlatoons(platoon, 0.5); }), platoon + ":3:5"));
  // Through the pool, with the key: a larger world.leader.accel_limit admits it.
  LeaderConfig c;
  c.source = LeaderSource::kDriveCycle;
  c.file = cycle;
  EXPECT_THROW(LoadLeaderPool(c, kData, 0.5, 1), DataError);
  c.accel_limit = 80.0;
  EXPECT_EQ(LoadLeaderPool(c, kData, 0.5, 1).size(), 1);
}

TEST(LeaderSpikes, EveryRealProfileLoadsWithTheDefaultLimit) {
  EXPECT_GT(LoadNgsimEventLeaders(kData + "/ngsim_i80_events/events.csv", 0.5).size(), 300u);
  EXPECT_GT(LoadNgsimPlatoons(kData + "/ngsim_i80_platoons/platoons.csv", 0.5).size(), 0u);
  for (const char* cycle : {"udds", "hwfet", "la92", "nycc", "us06"}) {
    EXPECT_NO_THROW(LoadDriveCycle(kData + "/drive_cycles/" + cycle + ".csv", 0.5)) << cycle;
  }
}

double MaxAbsAccel(const LeaderProfile& p) {
  double worst = 0.0;
  for (double a : p.accel) worst = std::max(worst, std::abs(a));
  return worst;
}

TEST(LeaderStitch, LargeSeamIsBlendedWithinTheBound) {
  const auto a = LeaderProfile::FromSpeeds(1, "a", 0.5, std::vector<double>(5, 20.0));
  const auto b = LeaderProfile::FromSpeeds(2, "b", 0.5, std::vector<double>(41, 6.0));  // 20 s
  // 14 m/s over the 1 s blend asked for would be −14 m/s². Within 4.5 m/s² it needs
  // T ≥ 14 / 4.5 = 3.11 s, i.e. 3.5 s on the 0.5 s grid (1 s + 5 steps).
  const LeaderProfile s = StitchProfiles({a, b}, 1.0, 7, 4.5);
  ASSERT_EQ(s.size(), 5 + 40);
  for (int i = 1; i <= 40; ++i) {
    const double t = 0.5 * i;
    EXPECT_NEAR(s.speed[static_cast<std::size_t>(4 + i)], 6.0 + 14.0 * std::max(0.0, 1.0 - t / 3.5), 1e-12) << i;
  }
  EXPECT_LE(MaxAbsAccel(s), 4.5);
  EXPECT_NEAR(MaxAbsAccel(s), 14.0 / 3.5, 1e-12);
}

TEST(LeaderStitch, SeamTooShortToBlendIsRefusedWithTheIds) {
  const auto a = LeaderProfile::FromSpeeds(11, "a", 0.5, std::vector<double>(5, 20.0));
  const auto b = LeaderProfile::FromSpeeds(12, "b", 0.5, std::vector<double>(5, 6.0));  // 2 s
  try {
    StitchProfiles({a, b}, 1.0, 7, 4.5);
    FAIL() << "a 14 m/s seam was blended in 2 s";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_TRUE(Has(m, "profiles 11 and 12")) << m;
    EXPECT_TRUE(Has(m, "differ by 14 m/s")) << m;
    EXPECT_TRUE(Has(m, "world.leader.stitch_accel_bound = 4.5")) << m;
  }
}

TEST(LeaderStitch, PaperLeaderIsTheFixedFiveSecondBlend) {
  // The paper configs' leader (events 156, 370, 66, 293, stitch_blend 5 s): every seam fits
  // the bound, so the profile is the plain 5 s linear blend, recomputed here from the parts.
  LeaderConfig c;
  c.source = LeaderSource::kNgsimEvents;
  c.ids = {156, 370, 66, 293};
  const LeaderPool parts = LoadLeaderPool(c, kData, 0.5, 1);
  c.stitch = true;
  c.stitch_blend = 5.0;
  const LeaderPool stitched = LoadLeaderPool(c, kData, 0.5, 1);
  ASSERT_EQ(stitched.size(), 1);
  std::vector<double> v = parts.profiles[0].speed;
  for (std::size_t j = 1; j < 4; ++j) {
    const auto& p = parts.profiles[j].speed;
    const double offset = v.back() - p.front();
    for (std::size_t i = 1; i < p.size(); ++i) {
      v.push_back(std::max(0.0, p[i] + offset * std::max(0.0, 1.0 - 0.5 * static_cast<double>(i) / 5.0)));
    }
  }
  EXPECT_EQ(stitched.profiles[0].speed, v);
}

}  // namespace
}  // namespace ecodrive
