#include "lib/control/controller_registry.h"
#include "lib/train/policy_validation.h"

#include <stdexcept>

#include "lib/evaluate/steady_state_energy.h"
#include "lib/loop/closed_loop_step.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

struct PolicyValidator::Impl {
  ExperimentConfig config;
  LeaderPoolPtr pool;
  std::vector<double> T;
  std::unique_ptr<ClosedLoopStep> loop;  // built once: the tube sets are offline data
};

PolicyValidator::PolicyValidator(const ExperimentConfig& config, LeaderPoolPtr pool) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = config;
  m.pool = std::move(pool);
  if (!m.pool || m.pool->size() == 0) throw std::invalid_argument("PolicyValidator: empty leader pool");
  // The training population's spacing (VecWorld), or its one fixed driver.
  const auto& d = config.world.drivers;
  const int cases = config.train.validation.cases;
  const int n = cases > 0 ? cases : (d.sample ? d.count : 1);
  for (int i = 0; i < n; ++i) {
    if (!d.sample) {
      m.T.push_back(config.world.idm.time_headway);
    } else {
      m.T.push_back(n == 1 ? d.time_headway_min
                           : d.time_headway_min + (d.time_headway_max - d.time_headway_min) * i / (n - 1));
    }
  }
  m.loop = std::make_unique<ClosedLoopStep>(config, n, FindController(ChoiceText(config.train.algorithm)).certified);
}

PolicyValidator::~PolicyValidator() = default;

int PolicyValidator::episodes() const { return static_cast<int>(impl_->T.size()); }
const std::vector<double>& PolicyValidator::time_headways() const { return impl_->T; }

ValidationResult PolicyValidator::Run(const PolicyFunction& policy) {
  Impl& m = *impl_;
  const int n = episodes();
  WorldOptions wo;
  wo.num_envs = n;
  wo.seed = static_cast<std::uint64_t>(m.config.train.validation.seed);
  wo.terminate_on_collision = !m.loop->certifies();
  wo.auto_reset = false;
  VecWorld world(m.config.world, m.pool, wo);
  for (int e = 0; e < n; ++e) {
    EnvResetOptions r;
    r.profile_index = e % m.pool->size();
    r.time_headway = m.T[static_cast<std::size_t>(e)];
    world.ResetEnv(e, r);
    m.loop->ResetLane(e);
  }
  const int dim = world.observation_dim();
  std::vector<float> obs(static_cast<std::size_t>(n) * dim);
  std::vector<float> actions(n);
  std::vector<double> u_rl(n);
  std::vector<std::uint8_t> running(n, 1);
  std::vector<StepTally> tallies(static_cast<std::size_t>(n));
  const int k0 = FirstSteadyStep(m.config.train.validation.transient_s, m.config.world.dynamics.tau);
  std::vector<SteadyStateTally> steady(static_cast<std::size_t>(n), SteadyStateTally(k0, m.config.world.dynamics.tau));
  std::vector<PhysicalState> before(static_cast<std::size_t>(n));
  const StepBatch& batch = m.loop->batch();
  ValidationResult result;
  result.episodes = n;
  int remaining = n;
  while (remaining > 0) {
    world.Observations(obs.data());
    policy(obs.data(), n, actions.data());
    for (int e = 0; e < n; ++e) u_rl[e] = running[e] ? static_cast<double>(actions[e]) : 0.0;
    for (int e = 0; e < n; ++e) before[e] = world.State(e);
    m.loop->Step(world, u_rl.data(), running.data(), InactiveLanes::kStepWithZero, tallies.data());
    for (int e = 0; e < n; ++e) {
      if (!running[e]) continue;
      const StepInfo& info = batch.info[e];
      steady[e].Add(info.k, before[e].s_c, before[e].s_h, info.power_c_W, info.power_h_W, info.gap_pc);
    }
    for (const EpisodeSummary& s : batch.finished) {
      if (!running[s.env]) continue;  // an env past its end (no auto reset) reports again
      running[s.env] = 0;
      --remaining;
      SteadyStateTally& t = steady[static_cast<std::size_t>(s.env)];
      const PhysicalState end = world.State(s.env);
      t.End(end.s_c, end.s_h);
      // Scenario A has no CAV: its holistic figure is the HDV's (EpisodeSummary).
      const double steady_kj =
          m.config.world.scenario == WorldScenario::kA ? t.hdv_kj_per_km() : t.holistic_kj_per_km();
      result.mean_holistic_kj_per_km_steady += steady_kj / n;
      result.mean_gap_pc_steady += t.mean_gap_pc() / n;
      result.mean_return += s.return_total / n;
      result.mean_holistic_kj_per_km += s.holistic_kj_per_km / n;
      result.mean_cav_kj_per_km += s.kj_per_km_c / n;
      result.mean_hdv_kj_per_km += s.kj_per_km_h / n;
      result.collisions += s.collisions;
      result.constraint_violations += tallies[static_cast<std::size_t>(s.env)].violation_steps;
      result.fallbacks += tallies[static_cast<std::size_t>(s.env)].fallbacks;
    }
  }
  switch (m.config.train.validation.metric) {
    case ValidationMetric::kReturn: result.score = result.mean_return; break;
    case ValidationMetric::kHolisticKjPerKm: result.score = -result.mean_holistic_kj_per_km; break;
    case ValidationMetric::kHolisticKjPerKmSteady: result.score = -result.mean_holistic_kj_per_km_steady; break;
  }
  return result;
}

}  // namespace ecodrive
