// Closed-loop properties of the certified controller (issue 3): over seeds, worst-case
// and random disturbances in W, hard-braking and stop-and-go leaders, the state never
// leaves X, u never leaves U, every certified plan satisfies its constraints, the tube
// monitor sees w ∈ W, and with the default safe d0 no gap reaches 0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include "lib/safety/certifier.h"
#include "lib/safety/tube_monitor.h"
#include "tests/safety/closed_loop_sim.h"

namespace ecodrive {
namespace {

using testing_sim::Disturbance;
using testing_sim::RunLoop;
using testing_sim::RunStats;

struct Scenario {
  std::string leader;
  Disturbance dist;
  bool rl;
};

class ClosedLoop : public ::testing::TestWithParam<Scenario> {
 protected:
  static void SetUpTestSuite() { mpc_ = new TubeMpc(MpcConfig::PaperFormulation(), DynamicsConfig{}); }
  static void TearDownTestSuite() { delete mpc_; }
  static TubeMpc* mpc_;
};
TubeMpc* ClosedLoop::mpc_ = nullptr;

TEST_P(ClosedLoop, StaysInXAndUWithPositiveGap) {
  const DynamicsConfig dyn;
  ASSERT_GT(dyn.standstill_distance, 2.0);  // the safe default
  const int steps = 160;
  const bool braking = GetParam().leader == "braking";
  const std::vector<double> ap = braking ? testing_sim::HardBraking(dyn.tau, steps + 60)
                                         : testing_sim::StopAndGo(dyn.tau, steps + 60);
  const double v_p0 = braking ? 15.0 : 6.0;
  int certified = 0, total = 0, fast = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunStats st = RunLoop(*mpc_, dyn, ap, v_p0, steps, GetParam().dist, GetParam().rl, seed);
    EXPECT_GT(st.min_gap, 0.0) << "collision, seed " << seed;
    certified += st.certified;
    fast += st.fast;
    total += st.steps;
  }
  // With exact predictions and w ∈ W the QP stays feasible (recursive feasibility).
  EXPECT_EQ(certified, total);
  RecordProperty("fast_path_hits", fast);
}

std::string ScenarioName(const ::testing::TestParamInfo<Scenario>& i) {
  static const char* const kDist[] = {"Random", "Vertex", "WorstConstant"};
  return i.param.leader + kDist[static_cast<int>(i.param.dist)] + (i.param.rl ? "RL" : "Pure");
}

INSTANTIATE_TEST_SUITE_P(
    Leaders, ClosedLoop,
    ::testing::Values(Scenario{"braking", Disturbance::kRandom, false},
                      Scenario{"braking", Disturbance::kVertex, true},
                      Scenario{"braking", Disturbance::kWorstConstant, false},
                      Scenario{"stopgo", Disturbance::kRandom, true},
                      Scenario{"stopgo", Disturbance::kVertex, false},
                      Scenario{"stopgo", Disturbance::kWorstConstant, true}),
    ScenarioName);

// ------------------------------------------------------------ batch certifier

// E envs in lockstep, each with its own seed and leader offset; returns every result.
std::vector<std::vector<CertifyResult>> RunBatch(Certifier& cert, int steps, int start = 0,
                                                 std::vector<Eigen::Vector2d>* xs = nullptr) {
  const int E = cert.num_envs(), N = cert.mpc().horizon();
  const DynamicsConfig dyn;
  const auto ap = testing_sim::StopAndGo(dyn.tau, 400);
  std::vector<Eigen::Vector2d> x_local(E, Eigen::Vector2d(10.0, 1.0));
  std::vector<Eigen::Vector2d>& x = xs ? *xs : x_local;
  if (x.empty()) x.assign(E, Eigen::Vector2d(10.0, 1.0));
  std::vector<std::vector<CertifyResult>> out;
  for (int k = start; k < start + steps; ++k) {
    std::vector<CertifyRequest> req(E);
    for (int e = 0; e < E; ++e) {
      req[e].x = x[e];
      req[e].u_rl = std::sin(0.3 * k + e) * 3.0;
      req[e].predicted_ap.resize(N);
      for (int i = 0; i < N; ++i) req[e].predicted_ap(i) = ap[(k + i + 7 * e) % ap.size()];
    }
    if (k == start + 3) req[1].x = Eigen::Vector2d(-2.6, 0.0);  // an infeasible request: fallback
    std::vector<CertifyResult> res;
    cert.CertifyBatch(req, &res);
    const auto& s = cert.mpc().sets();
    for (int e = 0; e < E; ++e) {
      std::mt19937_64 rng(1000 * k + e);  // disturbance depends on (k, e) only
      const Eigen::Vector2d w = testing_sim::DrawW(Disturbance::kRandom, 0.3, rng);
      x[e] = s.dynamics.A * x[e] + s.dynamics.Bc * res[e].u_safe + s.dynamics.B * req[e].predicted_ap(0) + w;
    }
    out.push_back(res);
  }
  return out;
}

bool BitEq(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

void ExpectBitwiseEqual(const std::vector<std::vector<CertifyResult>>& a,
                        const std::vector<std::vector<CertifyResult>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (std::size_t e = 0; e < a[k].size(); ++e) {
      const CertifyResult &p = a[k][e], &q = b[k][e];
      EXPECT_EQ(p.status, q.status);
      EXPECT_TRUE(BitEq(p.u_safe, q.u_safe)) << "k=" << k << " e=" << e;  // bit for bit
      EXPECT_EQ(p.plan.ubar, q.plan.ubar);
      EXPECT_EQ(p.plan.xbar, q.plan.xbar);
      EXPECT_TRUE(BitEq(p.cost, q.cost));
      EXPECT_EQ(p.iterations, q.iterations);
    }
  }
}

TEST(Certifier, ResultsAreBitwiseIdenticalForOneAndTwoThreads) {
  auto mpc = std::make_shared<const TubeMpc>(MpcConfig::PaperFormulation(), DynamicsConfig{});
  Certifier one(mpc, 8, 1), two(mpc, 8, 2);
  EXPECT_EQ(two.threads(), 2);
  const auto a = RunBatch(one, 40);
  const auto b = RunBatch(two, 40);
  ExpectBitwiseEqual(a, b);
  EXPECT_EQ(one.stats().fallback_shifted, 1);  // the injected infeasible request
  EXPECT_EQ(two.stats().fallback_shifted, 1);
  EXPECT_EQ(one.stats().calls, 8 * 40);
}

TEST(Certifier, SaveLoadResumesExactly) {
  auto mpc = std::make_shared<const TubeMpc>(MpcConfig::PaperFormulation(), DynamicsConfig{});
  Certifier full(mpc, 4, 2);
  std::vector<Eigen::Vector2d> xf;
  RunBatch(full, 20, 0, &xf);
  std::stringstream saved;
  full.Save(saved);
  std::vector<Eigen::Vector2d> xr = xf;
  const auto rest_full = RunBatch(full, 20, 20, &xf);
  Certifier resumed(mpc, 4, 1);
  resumed.Load(saved);
  const auto rest_resumed = RunBatch(resumed, 20, 20, &xr);
  ExpectBitwiseEqual(rest_full, rest_resumed);
  EXPECT_EQ(full.stats().calls, resumed.stats().calls);
  Certifier wrong(mpc, 3, 1);
  std::stringstream again;
  full.Save(again);
  EXPECT_THROW(wrong.Load(again), std::runtime_error);
  full.ResetEnv(0);
  EXPECT_FALSE(full.state(0).has_plan());
  EXPECT_TRUE(full.state(1).has_plan());
}

}  // namespace
}  // namespace ecodrive
