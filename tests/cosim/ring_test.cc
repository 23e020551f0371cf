// The ring road end to end in real SUMO (libsumo, headless), 2 minutes simulated (< 1 s):
// the generated ring is L long, the vehicles start evenly spaced, the noise keeps every
// human's acceleration within [−decel, accel], the CAV is driven only after the warm-up, and
// the measures agree with a recomputation from the trajectory file's rows.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lib/config/config_error.h"
#include "lib/config/config_loader.h"
#include "lib/cosim/cosim_outputs.h"
#include "lib/cosim/cosim_run.h"
#include "lib/cosim/scenario_files.h"

namespace ecodrive::cosim {
namespace {

const std::string kConfig = std::string(ECODRIVE_SOURCE_DIR) + "/configs/sumo_ring.yaml";

ExperimentConfig ShortRing() {
  return LoadExperimentConfig(kConfig, {"cosim.duration_s=120", "cosim.ring.warmup_s=40",
                                        "cosim.ring.measure_after_s=10", "cosim.ring.trajectory_period_s=0.5",
                                        "cosim.controllers=[follower_stopper]"});
}

struct Point {
  double t, s, v;
  bool controlled;
};

// ring_trajectories.csv read back: vehicle -> rows in time order.
std::map<std::string, std::vector<Point>> ReadTrajectories(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "run,t_s,vehicle,position_m,speed_m_s,controlled");
  std::map<std::string, std::vector<Point>> out;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string run, t, id, s, v, c;
    std::getline(row, run, ',');
    std::getline(row, t, ',');
    std::getline(row, id, ',');
    std::getline(row, s, ',');
    std::getline(row, v, ',');
    std::getline(row, c, ',');
    out[id].push_back({std::stod(t), std::stod(s), std::stod(v), c == "1"});
  }
  return out;
}

TEST(Ring, ShortRunEndToEnd) {
  const ExperimentConfig config = ShortRing();
  const CosimRingConfig& ring = config.cosim.ring;
  const std::string dir = ::testing::TempDir() + "cosim_ring";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const CosimInputs inputs = PrepareCosimInputs(config, dir);
  const auto specs = ParseCosimControllers(config, {});
  ASSERT_EQ(specs.size(), 1u);
  const CosimRunResult r = RunCosimulation(config, specs[0], inputs);
  WriteCosimOutputs({r}, config, dir + "/out");

  EXPECT_EQ(r.traffic.inserted, ring.vehicles);
  EXPECT_EQ(r.traffic.arrived, 0);
  ASSERT_EQ(r.cases.size(), 1u);
  EXPECT_EQ(r.cases[0].cav, "cav.0");
  EXPECT_NEAR(r.cases[0].depart_s, ring.warmup_s, 1e-9);  // switched on after the warm-up
  EXPECT_EQ(r.ring.collisions + r.ring.collisions_warmup, 0);
  EXPECT_GT(r.ring.min_gap_m, 0.0);

  const double tau = config.world.dynamics.tau, L = ring.length_m;
  const auto traj = ReadTrajectories(dir + "/out/ring_trajectories.csv");
  ASSERT_EQ(static_cast<int>(traj.size()), ring.vehicles);
  // The first rows: at rest one step ago, so each vehicle moved at most accel τ²/2 from its
  // start ℓ + i L/N, and consecutive vehicles are L/N apart along the ring.
  const double first = std::max(config.cosim.human.length, config.cosim.cav_length);
  for (int i = 0; i < ring.vehicles; ++i) {
    const auto& rows = traj.at(RingVehicleId(ring, i));
    EXPECT_NEAR(rows.front().s, first + i * L / ring.vehicles, 0.5 * config.cosim.human.accel * tau * tau + 1e-3);
  }
  // Positions advance by the ballistic step (v_k + v_{k+1}) τ / 2 modulo L, except that the
  // noise replaces SUMO's v_{k+1} after SUMO moved the vehicle: both speeds lie in
  // [v_k − decel τ, v_k + accel τ], so the step differs by at most τ²(accel + decel)/2. A
  // human's acceleration stays within [−decel, accel]; only the CAV after the warm-up is driven.
  const CosimHumanConfig& h = config.cosim.human;
  double max_step_error = 0.0;
  for (const auto& [id, rows] : traj) {
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const bool cav = id == "cav.0";
      EXPECT_EQ(rows[k].controlled, cav && rows[k].t + 1e-9 >= ring.warmup_s) << id << " at " << rows[k].t;
      double ds = rows[k].s - rows[k - 1].s;
      if (ds < -0.5 * L) ds += L;  // a lap
      max_step_error = std::max(max_step_error, std::abs(ds - 0.5 * tau * (rows[k].v + rows[k - 1].v)));
      if (!rows[k].controlled) {
        const double a = (rows[k].v - rows[k - 1].v) / tau;
        EXPECT_GE(a, -h.decel - 1e-3) << id << " at " << rows[k].t;
        EXPECT_LE(a, h.accel + 1e-3) << id << " at " << rows[k].t;
      }
    }
  }
  EXPECT_LE(max_step_error, 0.5 * tau * tau * (h.accel + h.decel) + 2e-3);  // + the file's rounding
  EXPECT_GT(max_step_error, 1e-3);  // the noise did move speeds after SUMO's step
  // velocity std and mean speed recomputed from the rows of the window.
  double std_sum = 0.0, mean_sum = 0.0;
  int steps = 0;
  const std::size_t n_rows = traj.begin()->second.size();
  for (std::size_t k = 0; k < n_rows; ++k) {
    const double t = traj.begin()->second[k].t;
    if (t + 1e-9 < r.ring.window_start_s) continue;
    double sum = 0.0, sq = 0.0;
    for (const auto& [id, rows] : traj) sum += rows[k].v;
    const double mean = sum / ring.vehicles;
    for (const auto& [id, rows] : traj) sq += (rows[k].v - mean) * (rows[k].v - mean);
    std_sum += std::sqrt(sq / ring.vehicles);
    mean_sum += mean;
    ++steps;
  }
  ASSERT_EQ(steps, r.ring.steps);
  EXPECT_NEAR(r.ring.velocity_std, std_sum / steps, 1e-3);  // the file rounds speeds to 1e-4
  EXPECT_NEAR(r.ring.mean_speed, mean_sum / steps, 1e-3);
  EXPECT_NEAR(r.ring.throughput_veh_h, ring.vehicles * r.ring.mean_speed / L * 3600.0, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/ring.csv"));
}

TEST(Ring, NetworkLapIsTheConfiguredLength) {
  ExperimentConfig config = ShortRing();
  config.cosim.ring.length_m = 260.0;
  config.cosim.ring.vehicles = 21;
  const std::string dir = ::testing::TempDir() + "cosim_ring_net";
  std::filesystem::create_directories(dir);
  const std::string net = WriteRingNetwork(config.cosim.ring, dir);
  std::ifstream in(net);
  std::stringstream text;
  text << in.rdbuf();
  // Two lanes of L/2 and no internal (junction) lanes.
  int lanes = 0;
  for (const char* lane : {"ring_a_0", "ring_b_0"}) {
    const auto at = text.str().find(std::string("id=\"") + lane + "\"");
    ASSERT_NE(at, std::string::npos) << lane;
    const auto len = text.str().find("length=\"", at);
    EXPECT_NEAR(std::stod(text.str().substr(len + 8)), 130.0, 1e-6) << lane;
    ++lanes;
  }
  EXPECT_EQ(lanes, 2);
  EXPECT_EQ(text.str().find("id=\":"), std::string::npos);
}

TEST(Ring, TooManyVehiclesIsAConfigErrorNamingTheKey) {
  ExperimentConfig config = ShortRing();
  config.cosim.ring.vehicles = 40;  // 5.75 m each < length 5 + minGap 2
  try {
    ParseCosimControllers(config, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cosim.ring.length_m"), std::string::npos) << e.what();
  }
  config = ShortRing();
  config.cosim.duration_s = 45;  // warm-up 40 + 10
  EXPECT_THROW(ParseCosimControllers(config, {}), ConfigError);
}

}  // namespace
}  // namespace ecodrive::cosim
