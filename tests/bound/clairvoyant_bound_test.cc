#include "lib/bound/clairvoyant_bound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <iostream>
#include <random>

#include "lib/bound/world_problem.h"
#include "lib/config/experiment_config.h"
#include "lib/control/controller_registry.h"
#include "lib/evaluate/episode_runner.h"
#include "lib/world/energy.h"
#include "lib/world/idm.h"
#include "lib/world/vehicle.h"

namespace ecodrive::bound {
namespace {

constexpr double kTimeGapMax = 2.5;

// A constant-speed leader (10 m/s) of n steps, the evaluation start (s_pc = 15 m), scenario C.
struct Case {
  ExperimentConfig config;
  LeaderPoolPtr pool;
  EnvResetOptions reset;
  double standstill_gap = 5.0;
};

Case ConstantLeader(int n, double d0) {
  Case c;
  c.config.world.scenario = WorldScenario::kC;
  c.config.world.episode_steps = n;
  c.config.world.dynamics.standstill_distance = d0;
  c.config.world.disturbance.enabled = false;
  auto pool = std::make_shared<LeaderPool>();
  pool->profiles.push_back(LeaderProfile::FromSpeeds(0, "constant", 0.5, std::vector<double>(static_cast<std::size_t>(n + 1), 10.0)));
  c.pool = pool;
  c.reset.profile_index = 0;
  c.reset.time_headway = 1.2;
  c.reset.gap_pc = 15.0;
  c.standstill_gap = d0 + 2.0;
  return c;
}

BoundProblem ProblemOf(const Case& c) {
  TimeGapBand band;
  band.time_gap_max = kTimeGapMax;
  band.standstill_gap = c.standstill_gap;
  return ProblemFromWorld(c.config.world, c.config.mpc, c.pool, c.reset, 1, band);
}

// Every constraint of the bound on a world run, with tolerance tol; the worst excess otherwise.
double WorstExcess(const Case& c, const WorldRun& run) {
  const auto& m = c.config.mpc;
  const auto& dyn = c.config.world.dynamics;
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < run.u_applied.size(); ++k) {
    worst = std::max({worst, run.u_applied[k] - m.u_max, m.u_min - run.u_applied[k]});
    const PhysicalState& s = run.states[k + 1];
    const double gap = s.s_p - s.s_c;
    const double x1 = gap - dyn.headway * s.v_c - dyn.standstill_distance, x2 = s.v_p - s.v_c;
    worst = std::max({worst, m.x1_min - x1, x2 - m.x2_max, m.x2_min - x2, -s.v_c,
                      gap - (kTimeGapMax * s.v_c + c.standstill_gap)});
  }
  return worst;
}

double ControllerHolistic(const Case& c, const std::string& name, WorldRun* run) {
  auto controller = MakeController(name, c.config, ControllerOptions());
  WorldOptions wo;
  wo.num_envs = 1;
  wo.seed = 1;
  wo.auto_reset = false;
  VecWorld world(c.config.world, c.pool, wo);
  EpisodeRunOptions ro;
  ro.reset_options = c.reset;
  const EpisodeTrace trace = RunEpisode(world, 0, *controller, ro);
  std::vector<double> u;
  for (const auto& row : trace.rows) u.push_back(row.u_cmd);
  *run = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, u);
  EXPECT_NEAR(run->summary.holistic_kj_per_km, trace.summary.holistic_kj_per_km, 1e-9);
  return trace.summary.holistic_kj_per_km;
}

TEST(SmoothModels, PowerIsTheWorldsPolynomialAndTheIdmIsWithinItsSmoothingBound) {
  const EnergyConfig ec;
  const EnergyModel energy(ec);
  const IdmConfig ic;
  const IdmModel idm(ic);
  const IdmSmoothing sm;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> v(0.0, 30.0), a(-3.0, 3.0), gap(1.0, 60.0), dv(-5.0, 5.0);
  for (int i = 0; i < 200; ++i) {
    const double vi = v(rng), ai = a(rng);
    using D = Dual2<4>;
    EXPECT_NEAR(MotorPower(ec, D::Constant(vi), D::Constant(ai)).v, energy.Power(vi, ai), 1e-9 * (1 + std::abs(energy.Power(vi, ai))));
    const double vh = v(rng), vl = std::max(0.0, vh - dv(rng)), g = gap(rng);
    const double truth = EffectiveAcceleration(vh, idm.Acceleration(1.2, vh, g, vh - vl), 0.5);
    const double smooth = SmoothFollowerAcceleration(ic, 1.2, 0.5, sm, D::Constant(g), D::Constant(vl), D::Constant(0.0),
                                                     D::Constant(vh)).v;
    // s* is raised by at most eps_s ln2: a·2 s* δ/s² more braking; the stop clamp by eps_a ln2.
    const double s_star_bound = ic.max_accel * 2.0 * (ic.min_gap + 1.2 * vh + 40.0) * sm.eps_s * std::log(2.0) / (g * g);
    EXPECT_LE(smooth - truth, sm.eps_a * std::log(2.0) + 1e-12);
    EXPECT_GE(smooth - truth, -s_star_bound - 1e-9);
  }
}

// Holistic (follower weight 1), CAV-only (0) and in between.
class BoundNlpDerivatives : public ::testing::TestWithParam<double> {};

TEST_P(BoundNlpDerivatives, MatchFiniteDifferences) {
  const Case c = ConstantLeader(4, 3.0);
  BoundProblem problem = ProblemOf(c);
  problem.follower_weight = GetParam();
  const BoundNlpFunctions f(problem);
  std::vector<double> x = f.Simulate({0.3, -0.5, 1.0, -1.2});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (double& xi : x) xi += jitter(rng);  // off the dynamics manifold: every term matters
  const int n = f.num_variables(), m = f.num_constraints();
  std::vector<double> lambda(static_cast<std::size_t>(m));
  for (double& l : lambda) l = jitter(rng) * 10.0;
  const double sigma = 0.7;
  const auto grad = f.ObjectiveGradient(x);
  const auto jac = f.DenseJacobian(x);
  const auto hess = f.DenseLagrangianHessian(x, sigma, lambda);
  auto lagrangian_grad = [&](const std::vector<double>& y) {
    std::vector<double> g = f.ObjectiveGradient(y);
    for (double& gi : g) gi *= sigma;
    const auto J = f.DenseJacobian(y);
    for (int r = 0; r < m; ++r)
      for (int i = 0; i < n; ++i) g[static_cast<std::size_t>(i)] += lambda[static_cast<std::size_t>(r)] * J[static_cast<std::size_t>(r * n + i)];
    return g;
  };
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    std::vector<double> xp = x, xm = x;
    xp[static_cast<std::size_t>(i)] += h;
    xm[static_cast<std::size_t>(i)] -= h;
    EXPECT_NEAR(grad[static_cast<std::size_t>(i)], (f.Objective(xp) - f.Objective(xm)) / (2 * h), 1e-4) << "variable " << i;
    const auto gp = f.Constraints(xp), gm = f.Constraints(xm);
    for (int r = 0; r < m; ++r)
      EXPECT_NEAR(jac[static_cast<std::size_t>(r * n + i)], (gp[static_cast<std::size_t>(r)] - gm[static_cast<std::size_t>(r)]) / (2 * h), 1e-5)
          << "row " << r << " variable " << i;
    const auto lp = lagrangian_grad(xp), lm = lagrangian_grad(xm);
    for (int j = 0; j < n; ++j)
      EXPECT_NEAR(hess[static_cast<std::size_t>(j * n + i)], (lp[static_cast<std::size_t>(j)] - lm[static_cast<std::size_t>(j)]) / (2 * h), 1e-3)
          << "hessian " << j << "," << i;
  }
}

INSTANTIATE_TEST_SUITE_P(FollowerWeights, BoundNlpDerivatives, ::testing::Values(1.0, 0.3, 0.0));

// The CAV-only bound (follower_weight 0) uses no more CAV energy than the holistic one, which
// uses no more holistic energy than the CAV-only one; the CAV-only NLP objective is the CAV's
// true kJ/km (the CAV's model is not smoothed).
TEST(ClairvoyantBound, CavOnlyAndHolisticOptimaOrderEachOther) {
  Case c = ConstantLeader(30, 3.0);
  c.reset.gap_pc = 22.0;  // inside the band (2.5 s · 8.4 m/s + 5 m) from the start
  BoundProblem holistic = ProblemOf(c), cav_only = holistic;
  cav_only.follower_weight = 0.0;
  const BoundSolution h = SolveClairvoyantBound(holistic), o = SolveClairvoyantBound(cav_only);
  ASSERT_TRUE(h.solved && o.solved) << h.status << " " << o.status;
  const EpisodeSummary hs = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, h.u).summary;
  const EpisodeSummary os = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, o.u).summary;
  // Both optima share one feasible set; the world's HDV is the unsmoothed IDM (ε ln 2 apart).
  EXPECT_LE(os.kj_per_km_c, hs.kj_per_km_c + 1e-4);
  EXPECT_LE(hs.holistic_kj_per_km, os.holistic_kj_per_km + 1e-3);
  EXPECT_NEAR(o.objective_kj_per_km, os.kj_per_km_c, 1e-6);
  std::cout << "CAV-only: CAV " << os.kj_per_km_c << " holistic " << os.holistic_kj_per_km << "; holistic: CAV "
            << hs.kj_per_km_c << " holistic " << hs.holistic_kj_per_km << "\n";
}

TEST(ClairvoyantBound, BelowIdmCAndRmpcAndFeasibleInTheWorldBehindAConstantLeader) {
  const Case c = ConstantLeader(20, 3.0);
  const BoundSolution sol = SolveClairvoyantBound(ProblemOf(c));
  ASSERT_TRUE(sol.solved) << sol.status;
  const WorldRun bound_run = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, sol.u);
  // Ipopt's interior point meets the constraints to its tolerances (constr_viol_tol, bound_relax_factor).
  EXPECT_LE(WorstExcess(c, bound_run), 1e-5);
  const double bound = bound_run.summary.holistic_kj_per_km;
  // The smoothed model's optimum and the true model's energy of the same inputs.
  EXPECT_NEAR(sol.objective_kj_per_km, bound, 0.5);
  for (const std::string name : {"idm", "rmpc"}) {
    WorldRun run;
    const double reference = ControllerHolistic(c, name, &run);
    // A valid upper reference only if it is itself in the bound's feasible set.
    ASSERT_LE(WorstExcess(c, run), 1e-6) << name;
    EXPECT_LE(bound, reference) << name;
    std::cout << name << " " << reference << " kJ/km, bound " << bound << " (NLP " << sol.objective_kj_per_km << ", "
              << sol.iterations << " iterations)\n";
  }
}

TEST(ClairvoyantBound, MatchesABruteForceGridOnTwoSteps) {
  // s_pc(0) = 27 m: the time-gap band binds, so the optimum is not a corner of U × U.
  Case c = ConstantLeader(2, 3.0);
  c.reset.gap_pc = 27.0;
  const BoundSolution sol = SolveClairvoyantBound(ProblemOf(c));
  ASSERT_TRUE(sol.solved) << sol.status;
  const double bound = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, sol.u).summary.holistic_kj_per_km;
  // Grid over (u0, u1) ∈ U², true world, feasible points only; then a finer grid around the best.
  double best = std::numeric_limits<double>::infinity(), bu0 = 0, bu1 = 0;
  auto search = [&](double c0, double c1, double half, int n) {
    const double step = 2 * half / n;
    const double lo0 = c0, lo1 = c1;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const std::vector<double> u = {std::clamp(lo0 - half + i * step, -3.0, 3.0), std::clamp(lo1 - half + j * step, -3.0, 3.0)};
        const WorldRun run = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, u);
        if (WorstExcess(c, run) > 0) continue;
        if (run.summary.holistic_kj_per_km < best) {
          best = run.summary.holistic_kj_per_km;
          bu0 = u[0];
          bu1 = u[1];
        }
      }
  };
  search(0.0, 0.0, 3.0, 60);
  search(bu0, bu1, 0.1, 40);
  ASSERT_TRUE(std::isfinite(best));
  std::cout << "bound " << bound << " grid " << best << " u " << sol.u[0] << "," << sol.u[1] << " grid u " << bu0 << "," << bu1 << "\n";
  // The optimum is on the band's boundary, which grid points reach only to their spacing (0.005 m/s²):
  // the bound is below every feasible grid point and within 0.1 % (2 steps: a short distance, large kJ/km).
  EXPECT_LE(bound, best);
  EXPECT_LE(best - bound, 1e-3 * best);
  EXPECT_NEAR(sol.u[0], bu0, 0.01);
  EXPECT_NEAR(sol.u[1], bu1, 0.01);
}

TEST(ClairvoyantBound, RefusesABadProblem) {
  BoundProblem p;
  EXPECT_THROW(SolveClairvoyantBound(p), std::invalid_argument);
  p.s_p = {0.0, 5.0};
  p.v_p = {10.0};
  EXPECT_THROW(SolveClairvoyantBound(p), std::invalid_argument);
  BoundProblem fast = ProblemOf(ConstantLeader(10, 3.0));
  fast.terminal_speed_c = 10.0 - fast.mpc.x2_min + 0.1;  // faster than X's speed rows allow behind 10 m/s
  EXPECT_THROW(SolveClairvoyantBound(fast), std::invalid_argument);
}

// A fixed end speed holds, and costs at least as much as a free one (a subset of the set).
TEST(ClairvoyantBound, TerminalSpeedIsMetAndCostsNoLess) {
  const Case c = ConstantLeader(30, 3.0);
  BoundProblem free_end = ProblemOf(c), fixed = free_end;
  fixed.terminal_speed_c = 10.5;
  const BoundSolution f = SolveClairvoyantBound(free_end), t = SolveClairvoyantBound(fixed);
  ASSERT_TRUE(f.solved && t.solved) << f.status << " " << t.status;
  const WorldRun run = RunInputsInWorld(c.config.world, c.pool, c.reset, 1, t.u);
  EXPECT_NEAR(run.states.back().v_c, 10.5, 1e-6);
  EXPECT_GE(t.objective_kj_per_km, f.objective_kj_per_km - 1e-6);
}

}  // namespace
}  // namespace ecodrive::bound
