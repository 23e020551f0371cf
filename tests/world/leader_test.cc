#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

const std::string kData = ECODRIVE_SHARED_DATA;

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(ECODRIVE_BINARY_DIR) + "/world_test_" + name;
  std::ofstream(path) << text;
  return path;
}

// Expects a DataError whose message contains every fragment.
template <class F>
void ExpectDataError(F f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no DataError";
  } catch (const DataError& e) {
    for (const auto& frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

TEST(ResampleLinear, InterpolatesAnyInterval) {
  const auto y = ResampleLinear({0.0, 1.0, 3.0}, {0.0, 2.0, 6.0}, 0.5);
  ASSERT_EQ(y.size(), 7u);
  EXPECT_DOUBLE_EQ(y[1], 1.0);
  EXPECT_DOUBLE_EQ(y[3], 3.0);
  EXPECT_DOUBLE_EQ(y[6], 6.0);
  const auto z = ResampleLinear({0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6}, {0, 1, 2, 3, 4, 5, 6}, 0.5);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_NEAR(z[1], 5.0, 1e-12);
}

TEST(LeaderProfile, AccelerationsAndBeyondTheEnd) {
  const auto p = LeaderProfile::FromSpeeds(3, "t", 0.5, {10.0, 11.0, 10.0});
  EXPECT_DOUBLE_EQ(p.Accel(0), 2.0);
  EXPECT_DOUBLE_EQ(p.Accel(1), -2.0);
  EXPECT_DOUBLE_EQ(p.Accel(2), 0.0);
  EXPECT_DOUBLE_EQ(p.Speed(10), 10.0);
  EXPECT_DOUBLE_EQ(p.Accel(10), 0.0);
  const auto w = WindowProfile(p, 0.5, 0.5);
  ASSERT_EQ(w.size(), 2);
  EXPECT_DOUBLE_EQ(w.speed[0], 11.0);
  EXPECT_THROW(WindowProfile(p, 5.0, 0.0), std::invalid_argument);
}

TEST(Loaders, RealNgsimEvents) {
  const auto leaders = LoadNgsimEventLeaders(kData + "/ngsim_i80_events/events.csv", 0.5);
  ASSERT_EQ(leaders.size(), 403u);
  EXPECT_EQ(leaders[0].id, 0);
  // Event 0 starts with v_leader = 6.1191 m/s; 15–50 s events give 31–101 samples at 0.5 s.
  EXPECT_NEAR(leaders[0].speed[0], 6.1191, 1e-12);
  for (const auto& p : leaders) {
    EXPECT_GE(p.size(), 31);
    EXPECT_LE(p.size(), 101);
  }
  const auto pairs = LoadNgsimEventPairs(kData + "/ngsim_i80_events/events.csv");
  ASSERT_EQ(pairs.size(), 403u);
  EXPECT_NEAR(pairs[0].gap_m[0], 19.5502, 1e-12);
  EXPECT_NEAR(pairs[0].v_follower[1], 8.4694, 1e-12);
}

TEST(Loaders, RealPlatoonsAndDriveCycles) {
  const auto lanes = LoadNgsimPlatoons(kData + "/ngsim_i80_platoons/platoons.csv", 0.5);
  ASSERT_EQ(lanes.size(), 4u);
  for (const auto& l : lanes) {
    ASSERT_EQ(l.vehicles.size(), 5u);
    EXPECT_EQ(l.vehicles.back().pos_from_rear, 4);
    EXPECT_GE(l.vehicles.back().speed.size(), 48u);  // ≥ 24 s
  }
  const auto leaders = LoadNgsimPlatoonLeaders(kData + "/ngsim_i80_platoons/platoons.csv", 0.5);
  ASSERT_EQ(leaders.size(), 4u);
  EXPECT_EQ(leaders[0].speed, lanes[0].vehicles[4].speed);
  const auto udds = LoadDriveCycle(kData + "/drive_cycles/udds.csv", 0.5);
  EXPECT_EQ(udds.size(), 2 * 1369 + 1);  // 0…1369 s at 1 s → 0.5 s
  EXPECT_DOUBLE_EQ(udds.speed[0], 0.0);
}

TEST(Loaders, LeaderPoolSelectionAndWindow) {
  LeaderConfig c;
  c.source = LeaderSource::kNgsimEvents;
  c.ids = {5, 2};
  c.window_start = 1.0;
  c.window_length = 10.0;
  const LeaderPool pool = LoadLeaderPool(c, kData, 0.5, 1);
  ASSERT_EQ(pool.size(), 2);
  EXPECT_EQ(pool.profiles[0].id, 5);
  EXPECT_EQ(pool.profiles[1].id, 2);
  EXPECT_EQ(pool.profiles[0].size(), 21);
  EXPECT_EQ(pool.IndexOfId(2), 1);
  EXPECT_THROW(pool.IndexOfId(99), std::invalid_argument);
  c.ids = {100000};
  EXPECT_THROW(LoadLeaderPool(c, kData, 0.5, 1), std::invalid_argument);
  LeaderConfig cycle;
  cycle.source = LeaderSource::kDriveCycle;
  cycle.file = "drive_cycles/us06.csv";
  EXPECT_EQ(LoadLeaderPool(cycle, kData, 0.5, 1).size(), 1);
}

TEST(IdSplit, KeepsResiduesOnly) {
  IdSplit s;
  EXPECT_TRUE(s.Keeps(7));  // modulus 0: everything
  s.modulus = 5;
  s.residues = {0, 2};
  EXPECT_TRUE(s.Keeps(10));
  EXPECT_TRUE(s.Keeps(12));
  EXPECT_FALSE(s.Keeps(13));
  EXPECT_TRUE(s.Keeps(-3));  // −3 mod 5 = 2
}

// A data directory made for the test: 4 events of 4 s (ids 0..3, speeds 1, 2, 3, 4 m/s) and
// a 10 s drive cycle at 5 m/s.
std::string PoolDataDir() {
  const std::string dir = std::string(ECODRIVE_BINARY_DIR) + "/world_test_pool";
  std::filesystem::create_directories(dir + "/ngsim_i80_events");
  std::filesystem::create_directories(dir + "/drive_cycles");
  std::ofstream ev(dir + "/ngsim_i80_events/events.csv");
  ev << "event_id,k,t_s,spacing_m,v_follower_mps,dv_mps,v_leader_mps\n";
  for (int e = 0; e < 4; ++e)
    for (int k = 0; k <= 40; ++k) ev << e << "," << k << "," << 0.1 * k << ",10,1,0," << (e + 1) << "\n";
  std::ofstream cy(dir + "/drive_cycles/flat.csv");
  cy << "time_s,speed_mps\n";
  for (int t = 0; t <= 10; ++t) cy << t << ",5\n";
  return dir;
}

TEST(Loaders, MixedPoolStitchesSplitEventsAndCutsPieces) {
  const std::string dir = PoolDataDir();
  LeaderConfig c;
  c.source = LeaderSource::kPool;
  c.pool_files = {"ngsim_i80_events/events.csv", "drive_cycles/flat.csv"};
  c.split.modulus = 2;
  c.split.residues = {0};  // events 0 and 2
  c.window_length = 3.0;
  c.stitch_blend = 1.0;
  c.pool_synthetic = 1;
  c.synthetic.duration = 7.0;
  const LeaderPool pool = LoadLeaderPool(c, dir, 0.5, 1);
  // Events 0 and 2 each last 4 s ≥ 3 s: one group each, cut to 3 s (7 samples). The cycle
  // (10 s) gives pieces [0, 3], [3, 6], [6, 9]; the synthetic leader (7 s) [0, 3], [3, 6].
  ASSERT_EQ(pool.size(), 2 + 3 + 2);
  for (int i = 0; i < pool.size(); ++i) {
    EXPECT_EQ(pool.profiles[i].id, i);
    EXPECT_EQ(pool.profiles[i].size(), 7);
  }
  EXPECT_DOUBLE_EQ(pool.profiles[0].speed[3], 1.0);  // event 0
  EXPECT_DOUBLE_EQ(pool.profiles[1].speed[3], 3.0);  // event 2 (1 and 3 are not in the split)
  EXPECT_NE(pool.profiles[1].source.find("events 2"), std::string::npos) << pool.profiles[1].source;
  for (int i = 2; i < 5; ++i) EXPECT_DOUBLE_EQ(pool.profiles[i].speed[0], 5.0);
  EXPECT_NE(pool.profiles[6].source.find("synthetic"), std::string::npos);
  // Events shorter than the window are stitched: 3 events of 4 s for a 10 s window, with the
  // speed continuous at each junction.
  c.split = IdSplit{};
  c.pool_files = {"ngsim_i80_events/events.csv"};
  c.pool_synthetic = 0;
  c.window_length = 10.0;
  const LeaderPool stitched = LoadLeaderPool(c, dir, 0.5, 1);
  ASSERT_EQ(stitched.size(), 1);  // events 0, 1, 2 (12 s) → one 10 s profile; event 3 alone is too short
  EXPECT_EQ(stitched.profiles[0].size(), 21);
  EXPECT_DOUBLE_EQ(stitched.profiles[0].speed[0], 1.0);
  EXPECT_DOUBLE_EQ(stitched.profiles[0].speed[8], 1.0);  // t = 4 s: the junction keeps event 0's speed
  EXPECT_DOUBLE_EQ(stitched.profiles[0].speed[11], 2.0);  // 1.5 s after it, past the 1 s blend
  c.window_length = 100.0;
  EXPECT_THROW(LoadLeaderPool(c, dir, 0.5, 1), std::invalid_argument);
  // The plain ngsim_events source applies the split too.
  LeaderConfig ev;
  ev.source = LeaderSource::kNgsimEvents;
  ev.file = "ngsim_i80_events/events.csv";
  ev.split.modulus = 4;
  ev.split.residues = {3};
  const LeaderPool one = LoadLeaderPool(ev, dir, 0.5, 1);
  ASSERT_EQ(one.size(), 1);
  EXPECT_EQ(one.profiles[0].id, 3);
}

TEST(Loaders, BrokenFilesNameFileLineColumn) {
  const std::string header = "event_id,k,t_s,spacing_m,v_follower_mps,dv_mps,v_leader_mps\n";
  const auto bad_number = TempFile("bad_number.csv", header + "0,0,0.0,19.5,8.5,-2.4,6.1\n0,1,0.1,19.3,8.4,-2.3,abc\n");
  ExpectDataError([&] { LoadNgsimEventLeaders(bad_number, 0.5); },
                  {bad_number + ":3:7", "v_leader_mps", "expected a finite number", "'abc'"});
  const auto short_row = TempFile("short_row.csv", header + "0,0,0.0,19.5,8.5\n");
  ExpectDataError([&] { LoadNgsimEventLeaders(short_row, 0.5); }, {short_row + ":2:", "expected 7 comma-separated fields, got 5"});
  const auto no_column = TempFile("no_column.csv", "event_id,k,t_s\n0,0,0\n");
  ExpectDataError([&] { LoadNgsimEventLeaders(no_column, 0.5); }, {no_column + ":1", "'v_leader_mps'"});
  const auto time_back = TempFile("time_back.csv", header + "0,0,0.0,19.5,8.5,-2.4,6.1\n0,1,0.2,19.3,8.4,-2.3,6.1\n0,2,0.1,19.3,8.4,-2.3,6.1\n");
  ExpectDataError([&] { LoadNgsimEventLeaders(time_back, 0.5); }, {time_back + ":4:3", "increasing"});
  const auto split = TempFile("split.csv", header + "0,0,0.0,1,1,0,6\n1,0,0.0,1,1,0,6\n0,1,0.1,1,1,0,6\n");
  ExpectDataError([&] { LoadNgsimEventLeaders(split, 0.5); }, {split + ":4:1", "contiguous"});
  const auto frac_id = TempFile("frac_id.csv", header + "0.5,0,0.0,1,1,0,6\n");
  ExpectDataError([&] { LoadNgsimEventLeaders(frac_id, 0.5); }, {frac_id + ":2:1", "integer"});
  const auto cycle = TempFile("cycle.csv", "time_s,speed_mps\n0,1\n1,900\n");
  ExpectDataError([&] { LoadDriveCycle(cycle, 0.5); }, {cycle + ":3:2", "speed"});
  const auto empty = TempFile("empty.csv", "");
  ExpectDataError([&] { LoadDriveCycle(empty, 0.5); }, {empty, "header"});
  ExpectDataError([&] { LoadDriveCycle(kData + "/does_not_exist.csv", 0.5); }, {"does_not_exist.csv", "cannot open"});
  const auto platoon = TempFile("platoon.csv", "platoon_lane,pos_from_rear,k,t_s,v_mps,a_mps2,space_headway_m\n1,0,0,0.0,9,0,x\n");
  ExpectDataError([&] { LoadNgsimPlatoons(platoon, 0.5); }, {platoon + ":2:7", "space_headway_m"});
}

// D14: spreadsheet byte-order marks are stripped, a column given twice is an error (it
// silently used the last one), hex numbers are not numbers.
TEST(Loaders, ByteOrderMarkDuplicateColumnsAndHex) {
  const auto bom = TempFile("bom.csv", "\xEF\xBB\xBFtime_s,speed_mps\n0,5\n1,6\n");
  EXPECT_EQ(LoadDriveCycle(bom, 0.5).Speed(0), 5.0);
  const auto twice = TempFile("twice.csv", "time_s,speed_mps,speed_mps\n0,5,7\n1,6,7\n");
  ExpectDataError([&] { LoadDriveCycle(twice, 0.5); }, {twice + ":1", "'speed_mps' appears twice", "columns 2 and 3"});
  const auto hex = TempFile("hex.csv", "time_s,speed_mps\n0,0x5\n1,6\n");
  ExpectDataError([&] { LoadDriveCycle(hex, 0.5); }, {hex + ":2:2", "'0x5'"});
  // One row is no profile; an event of one sample is named with its file and line.
  const auto one = TempFile("one_row.csv", "time_s,speed_mps\n0,5\n");
  ExpectDataError([&] { LoadDriveCycle(one, 0.5); }, {one + ":2:1", "at least 2 samples"});
  const std::string header = "event_id,k,t_s,spacing_m,v_follower_mps,dv_mps,v_leader_mps\n";
  const auto lone = TempFile("lone_event.csv", header + "0,0,0.0,19.5,8.5,-2.4,6.1\n0,1,0.1,19.3,8.4,-2.3,6.1\n1,0,0.0,9,8,0,8\n");
  ExpectDataError([&] { LoadNgsimEventPairs(lone); }, {lone + ":4:1", "at least 2 samples per event"});
  const auto negative = TempFile("negative_gap.csv", header + "0,0,0.0,19.5,8.5,-2.4,6.1\n0,1,0.1,-3,8.4,-2.3,6.1\n");
  ExpectDataError([&] { LoadNgsimEventPairs(negative); }, {negative + ":3:4", "spacing >= 0"});
}

// Recorded car-following segments (`ecodrive cosim` with cosim.record_leaders): values worked
// out by hand; the source follows from the file name wherever the file lies.
const std::string kRecordedHeader = "segment,run,cav,leader,k,t_s,gap_m,v_cav_mps,v_leader_mps\n";

// Two segments sampled at 1 s: 3 s behind h.7 (20 → 22 m/s) and 2 s behind h.9 (25 m/s).
const std::string kTwoSegments = kRecordedHeader +
                                 "0,idm,cav.1,h.7,0,10,30,19,20\n"
                                 "0,idm,cav.1,h.7,1,11,31,19.5,21\n"
                                 "0,idm,cav.1,h.7,2,12,32,20,22\n"
                                 "0,idm,cav.1,h.7,3,13,33,21,22\n"
                                 "1,idm,cav.4,h.9,0,50,40,24,25\n"
                                 "1,idm,cav.4,h.9,1,51,40,24,25\n"
                                 "1,idm,cav.4,h.9,2,52,40,25,25\n";

TEST(RecordedLeaders, HandMadeFileLoadsAsProfilesPairsAndPool) {
  const std::string path = TempFile("recorded_leaders_idm.csv", kTwoSegments);
  EXPECT_EQ(LeaderSourceOfPath(path), LeaderSource::kRecorded);
  EXPECT_EQ(LeaderSourceOfPath("runs/events_2400/recorded_leaders_idm.csv"), LeaderSource::kRecorded);
  EXPECT_EQ(LeaderSourceOfPath("ngsim_i80_events/events.csv"), LeaderSource::kNgsimEvents);

  // At τ = 0.5 s the speeds are the linear interpolation of the 1 s samples.
  const auto profiles = LoadRecordedLeaders(path, 0.5);
  ASSERT_EQ(profiles.size(), 2u);
  EXPECT_EQ(profiles[0].id, 0);
  EXPECT_EQ(profiles[1].id, 1);
  EXPECT_EQ(profiles[0].source, "recorded:world_test_recorded_leaders_idm.csv");
  const std::vector<double> v0 = {20.0, 20.5, 21.0, 21.5, 22.0, 22.0, 22.0};
  ASSERT_EQ(profiles[0].speed.size(), v0.size());
  for (std::size_t k = 0; k < v0.size(); ++k) EXPECT_NEAR(profiles[0].speed[k], v0[k], 1e-12) << k;
  EXPECT_EQ(profiles[1].speed.size(), 5u);

  const auto pairs = LoadRecordedPairs(path);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].event_id, 1);
  EXPECT_EQ(pairs[0].t_s, (std::vector<double>{10, 11, 12, 13}));
  EXPECT_EQ(pairs[0].gap_m, (std::vector<double>{30, 31, 32, 33}));
  EXPECT_EQ(pairs[0].v_follower, (std::vector<double>{19, 19.5, 20, 21}));
  EXPECT_EQ(pairs[1].v_leader, (std::vector<double>{25, 25, 25}));

  // As its own source, and as a pool file cut into 1 s pieces: 3 + 2.
  LeaderConfig one;
  one.source = LeaderSource::kRecorded;
  one.file = path;
  EXPECT_EQ(LoadLeaderPool(one, "/nonexistent", 0.5, 1).size(), 2);
  LeaderConfig pool;
  pool.source = LeaderSource::kPool;
  pool.pool_files = {path};
  pool.window_length = 1.0;
  const LeaderPool pieces = LoadLeaderPool(pool, "/nonexistent", 0.5, 1);
  ASSERT_EQ(pieces.size(), 5);
  EXPECT_NEAR(pieces.profiles[1].speed[0], 21.0, 1e-12);  // 11 s of segment 0
  EXPECT_NEAR(pieces.profiles[3].speed[2], 25.0, 1e-12);
  EXPECT_NE(pieces.profiles[0].source.find("recorded:world_test_recorded_leaders_idm.csv"), std::string::npos);

  one.file.clear();
  EXPECT_THROW(LeaderFilePath(one, "/data"), std::invalid_argument);
}

TEST(RecordedLeaders, SegmentsShorterThanTheWindowAreStitchedThenCut) {
  const std::string path = TempFile("recorded_leaders_stitch.csv", kTwoSegments);
  LeaderConfig pool;
  pool.source = LeaderSource::kPool;
  pool.pool_files = {path};
  pool.window_length = 4.0;  // longer than either segment (3 s, 2 s), shorter than both
  pool.stitch_blend = 1.0;
  // By hand: segment 1 (25 m/s) is offset by (22 − 25)(1 − t/1 s) over its first second and
  // its first sample replaces segment 0's last: 20 … 22, 22, 23.5, 25, 25, 25 (5 s); one
  // piece of 4 s from 0.
  const LeaderPool pieces = LoadLeaderPool(pool, "/nonexistent", 0.5, 1);
  ASSERT_EQ(pieces.size(), 1);
  const std::vector<double> v = {20.0, 20.5, 21.0, 21.5, 22.0, 22.0, 22.0, 23.5, 25.0};
  ASSERT_EQ(pieces.profiles[0].speed.size(), v.size());
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_NEAR(pieces.profiles[0].speed[k], v[k], 1e-12) << k;
  EXPECT_NE(pieces.profiles[0].source.find("segments 0,1"), std::string::npos) << pieces.profiles[0].source;
}

TEST(LeaderFiles, PathsRelativeToTheWorkingDirectoryAreKept) {
  LeaderConfig c;
  c.source = LeaderSource::kDriveCycle;
  c.file = "drive_cycles/udds.csv";
  EXPECT_EQ(LeaderFilePath(c, "/data"), "/data/drive_cycles/udds.csv");
  c.file = "./results/traffic/leaders/recorded_leaders_s101.csv";
  EXPECT_EQ(LeaderFilePath(c, "/data"), c.file);
  c.file = "../elsewhere/udds.csv";
  EXPECT_EQ(LeaderFilePath(c, "/data"), c.file);
  c.file = "/abs/udds.csv";
  EXPECT_EQ(LeaderFilePath(c, "/data"), c.file);
}

TEST(RecordedLeaders, BrokenFilesNameFileLineColumn) {
  const auto negative = TempFile("recorded_leaders_neg.csv", kRecordedHeader + "0,idm,c,h,0,0,5,1,1\n0,idm,c,h,1,0.5,-1,1,1\n");
  ExpectDataError([&] { LoadRecordedPairs(negative); }, {negative + ":3:7", "gap >= 0"});
  const auto split = TempFile("recorded_leaders_split.csv",
                                  kRecordedHeader + "0,idm,c,h,0,0,5,1,1\n1,idm,c,h,0,0,5,1,1\n0,idm,c,h,1,0.5,5,1,1\n");
  ExpectDataError([&] { LoadRecordedLeaders(split, 0.5); }, {split + ":4:1", "segment 0", "contiguous"});
  const auto lone = TempFile("recorded_leaders_lone.csv", kRecordedHeader + "0,idm,c,h,0,0,5,1,1\n");
  ExpectDataError([&] { LoadRecordedLeaders(lone, 0.5); }, {lone + ":2:1", "at least 2 samples per segment"});
  const auto no_speed = TempFile("recorded_leaders_nospeed.csv", "segment,t_s\n0,0\n");
  ExpectDataError([&] { LoadRecordedLeaders(no_speed, 0.5); }, {no_speed + ":1", "'v_leader_mps'"});
  const auto spike = TempFile("recorded_leaders_spike.csv", kRecordedHeader + "0,idm,c,h,0,0,5,1,1\n0,idm,c,h,1,0.5,5,1,40\n");
  ExpectDataError([&] { LoadRecordedLeaders(spike, 0.5, 30.0); }, {spike + ":3:9", "spike"});
}

TEST(SyntheticLeader, SeededWithinAccelerationAndJerkBounds) {
  SyntheticLeaderConfig c;
  c.duration = 2000.0;
  c.stop_probability = 0.3;
  const auto a = GenerateSyntheticLeader(c, 0.5, 9, 0);
  const auto b = GenerateSyntheticLeader(c, 0.5, 9, 0);
  const auto other = GenerateSyntheticLeader(c, 0.5, 9, 1);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_NE(a.speed, other.speed);
  ASSERT_EQ(a.size(), 4001);
  int stopped = 0, jerk_violations = 0;
  double max_v = 0.0;
  for (int k = 0; k + 1 < a.size(); ++k) {
    const double acc = a.Accel(k);
    EXPECT_LE(acc, c.max_accel + 1e-9);
    EXPECT_GE(acc, -c.max_decel - 1e-9);
    if (k > 0 && std::abs(acc - a.Accel(k - 1)) / 0.5 > c.max_jerk + 1e-9) ++jerk_violations;
    stopped += a.speed[static_cast<std::size_t>(k)] == 0.0;
    max_v = std::max(max_v, a.speed[static_cast<std::size_t>(k)]);
  }
  EXPECT_GT(stopped, 10);          // stop-and-go phases happen
  EXPECT_LE(max_v, c.max_speed + 1e-12);
  EXPECT_EQ(jerk_violations, 0);
}

}  // namespace
}  // namespace ecodrive
