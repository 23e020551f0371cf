#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "lib/evaluate/episode_runner.h"
#include "lib/control/idm_controller.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

WorldConfig QuietWorld() {
  WorldConfig c;
  c.episode_steps = 80;
  c.disturbance.enabled = false;
  return c;
}

LeaderPoolPtr Pool(const WorldConfig& c) {
  return std::make_shared<LeaderPool>(LoadLeaderPool(c.leader, "", c.dynamics.tau, 4));
}

// Applies a constant acceleration and checks what it is given against the world.
class ProbeController : public Controller {
 public:
  explicit ProbeController(double u) : u_(u) {}
  std::string Name() const override { return "probe"; }
  int PredictionHorizon() const override { return 6; }
  std::vector<std::string> ExtraColumns() const override { return {"probe_k"}; }
  void Reset(const VecWorld&, int) override { ++resets; }
  ControllerOutput Act(const ControllerInput& in) override {
    EXPECT_EQ(in.horizon, 6);
    std::vector<double> expected(6);
    in.world->PredictLeaderAcceleration(in.env, 6, expected.data());
    for (int i = 0; i < 6; ++i) EXPECT_EQ(in.a_p_prediction[i], expected[static_cast<std::size_t>(i)]);
    EXPECT_DOUBLE_EQ(in.observation[0], in.state.s_p - in.state.s_c);
    EXPECT_DOUBLE_EQ(in.x(1), in.state.v_p - in.state.v_c);
    ControllerOutput out;
    out.u = u_;
    out.u_rl = 2.0 * u_;
    out.status = CertificationStatus::kFallbackShiftedPlan;
    out.extra = {static_cast<double>(in.k)};
    return out;
  }
  int resets = 0;

 private:
  double u_;
};

TEST(EpisodeRunner, ConstantAccelerationRowsAndSummary) {
  const WorldConfig c = QuietWorld();
  VecWorld world(c, Pool(c), WorldOptions());
  ProbeController probe(0.2);
  const EpisodeTrace trace = RunEpisode(world, 0, probe);
  EXPECT_EQ(probe.resets, 1);
  ASSERT_EQ(trace.rows.size(), 80u);
  double energy = 0.0;
  for (std::size_t k = 0; k < trace.rows.size(); ++k) {
    const TrajectoryRow& r = trace.rows[k];
    EXPECT_EQ(r.k, static_cast<int>(k));
    EXPECT_DOUBLE_EQ(r.u_c, 0.2);
    EXPECT_DOUBLE_EQ(r.u_rl, 0.4);
    EXPECT_EQ(r.status, CertificationStatus::kFallbackShiftedPlan);
    EXPECT_DOUBLE_EQ(r.extra.at(0), static_cast<double>(k));
    if (k > 0) {
      EXPECT_NEAR(r.v_c - trace.rows[k - 1].v_c, 0.1, 1e-12);  // u τ
    }
    EXPECT_DOUBLE_EQ(r.P_c_W, EnergyModel().Power(r.v_c, 0.2));
    energy += r.P_c_W * 0.5;
  }
  const TrajectoryRow& last = trace.rows.back();
  const double distance = (last.s_c + 0.5 * last.v_c + 0.125 * 0.2) - trace.rows.front().s_c;
  EXPECT_NEAR(trace.summary.kj_per_km_c, energy / distance, 1e-9);
  EXPECT_EQ(trace.summary.steps, 80);
}

TEST(EpisodeRunner, IdmControllerIsTheIdmOfTheCavSlot) {
  const WorldConfig c = QuietWorld();
  VecWorld world(c, Pool(c), WorldOptions());
  IdmController idm(c.idm, 1.6);
  const EpisodeTrace trace = RunEpisode(world, 0, idm);
  const IdmModel model(c.idm);
  for (const auto& r : trace.rows)
    EXPECT_DOUBLE_EQ(r.u_cmd, model.Acceleration(1.6, r.v_c, r.s_p - r.s_c, r.v_c - r.v_p));
  EXPECT_EQ(trace.summary.collisions, 0);
}

TEST(EpisodeRunner, TrajectoryCsvHasTheRequiredColumns) {
  const WorldConfig c = QuietWorld();
  VecWorld world(c, Pool(c), WorldOptions());
  ProbeController probe(0.0);
  EpisodeRunOptions options;
  options.reset_options.gap_pc = 15.0;
  const EpisodeTrace trace = RunEpisode(world, 0, probe, options);
  EXPECT_DOUBLE_EQ(trace.rows.front().s_p - trace.rows.front().s_c, 15.0);
  std::ostringstream out;
  WriteTrajectoryCsv(trace, out);
  std::istringstream in(out.str());
  std::string header;
  std::getline(in, header);
  for (const char* col : {"k", "t_s", "s_p", "v_p", "a_p", "s_c", "v_c", "u_c", "s_h", "v_h", "a_h", "x1", "x2",
                          "T_hat", "P_c_W", "P_h_W", "probe_k"}) {
    EXPECT_NE(("," + header + ",").find(std::string(",") + col + ","), std::string::npos) << col;
  }
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 80);
}

}  // namespace
}  // namespace ecodrive
