#include "lib/env/vec_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lib/config/config_error.h"
#include "lib/config/config_checker.h"
#include "lib/config/config_loader.h"
#include "lib/safety/tube_mpc.h"
#include "lib/world/leader_loaders.h"
#include "lib/world/observation.h"

namespace ecodrive {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class Enum>
std::vector<std::string> EnumNames() {
  // Enums are contiguous from 0 and ToString answers "unknown" past the last value, so
  // values added to the enum appear here without a change.
  std::vector<std::string> names;
  for (int i = 0; i < 256; ++i) {
    std::string name = ToString(static_cast<Enum>(i));
    if (name == "unknown") break;
    names.push_back(std::move(name));
  }
  return names;
}

}  // namespace

std::vector<std::string> CertificationStatusNames() { return EnumNames<CertificationStatus>(); }
std::vector<std::string> QpOutcomeNames() { return EnumNames<QpOutcome>(); }

VecEnv::VecEnv(const ExperimentConfig& config, const VecEnvOptions& options) : config_(config), options_(options) {
  ValidateExperimentConfig(config_, "VecEnv config");  // a config built in code: the YAML rules
  if (config_.world.scenario == WorldScenario::kA) {
    throw ConfigError("world.scenario: a VecEnv controls the CAV; expected B or C, got A");
  }
  if (options_.num_envs < 1) {
    throw std::invalid_argument("num_envs: expected at least 1, got " + std::to_string(options_.num_envs));
  }
  obs_dim_ = ObservationDim(config_.world.scenario);
  const auto E = static_cast<std::size_t>(options_.num_envs);
  loop_ = std::make_unique<ClosedLoopStep>(config_, options_.num_envs, options_.certified);
  stepping_.assign(E, 1);
  needs_reset_.assign(E, 0);
  const auto D = E * static_cast<std::size_t>(obs_dim_);
  obs_.assign(D, 0.0);
  final_obs_.assign(D, kNaN);
  for (auto* v : {&reward_, &u_rl_, &u_safe_, &u_applied_, &r_c_, &r_h_, &r_t_, &r_s_, &power_c_, &power_h_,
                  &T_hat_, &T_true_, &a_p_, &a_h_, &gap_pc_, &gap_ch_, &solve_ms_, &ep_return_, &ep_energy_c_,
                  &ep_energy_h_, &ep_kjkm_c_, &ep_kjkm_h_, &ep_holistic_, &ep_min_gap_pc_, &ep_min_gap_ch_,
                  &ep_T_error_}) {
    v->assign(E, kNaN);
  }
  x_before_.assign(2 * E, kNaN);
  x_after_.assign(2 * E, kNaN);
  for (auto* v : {&terminated_, &truncated_, &reset_, &collision_, &collision_ch_, &violation_, &tube_flag_,
                  &fallback_, &intervention_, &episode_done_}) {
    v->assign(E, 0);
  }
  for (auto* v : {&k_, &status_, &qp_, &plan_age_, &ep_steps_, &ep_collisions_, &ep_profile_id_}) v->assign(E, 0);
  DefineFields();
}

VecEnv::~VecEnv() = default;

void VecEnv::DefineFields() {
  using T = VecEnvField::Type;
  auto add = [this](const char* name, const char* doc, T type, void* data, int width = 1) {
    fields_.push_back({name, doc, type, width, data});
  };
  add("obs", "observation after the call (SPEC §7 order, m, m/s)", T::kFloat64, obs_.data(), obs_dim_);
  add("reward", "reward of the transition (0 on a reset step)", T::kFloat64, reward_.data());
  add("terminated", "episode ended by a PV-CAV collision (terminate_on_collision only)", T::kBool, terminated_.data());
  add("truncated", "episode ended by the time limit world.episode_steps", T::kBool, truncated_.data());
  add("final_obs", "same-step auto-reset: observation that ended the episode (NaN elsewhere)", T::kFloat64,
      final_obs_.data(), obs_dim_);
  add("reset", "next-step auto-reset: the env was reset on this call, its action ignored", T::kBool, reset_.data());
  add("k", "episode step of the transition (state before it)", T::kInt32, k_.data());
  add("u_rl", "action given, m/s^2 (NaN on a reset step)", T::kFloat64, u_rl_.data());
  add("u_safe", "action sent to the world: certified u_s, or u_rl uncertified, m/s^2", T::kFloat64, u_safe_.data());
  add("u_applied", "CAV acceleration realised after the stop clamp, m/s^2", T::kFloat64, u_applied_.data());
  add("status", "CertificationStatus code (index into status_names; -1: not certified)", T::kInt32,
      status_.data());
  add("fallback", "certified: u_s is not this step's QP solution (shifted plan / K x)", T::kBool, fallback_.data());
  add("qp", "QpOutcome code (index into qp_names; -1: not certified)", T::kInt32, qp_.data());
  add("plan_age", "fallback on the shifted plan: steps since it was certified", T::kInt32, plan_age_.data());
  add("certify_ms", "time spent certifying this env's action, ms", T::kFloat64, solve_ms_.data());
  add("r_c", "reward term of the CAV's energy", T::kFloat64, r_c_.data());
  add("r_h", "reward term of the HDV's (estimated) energy", T::kFloat64, r_h_.data());
  add("r_t", "reward term of traffic efficiency", T::kFloat64, r_t_.data());
  add("r_s", "reward term of safety", T::kFloat64, r_s_.data());
  add("power_c_W", "CAV motor power at step k, W", T::kFloat64, power_c_.data());
  add("power_h_W", "HDV motor power at step k, W", T::kFloat64, power_h_.data());
  add("T_hat", "estimated HDV time headway after the step, s", T::kFloat64, T_hat_.data());
  add("T_true", "the HDV's true time headway, s", T::kFloat64, T_true_.data());
  add("a_p", "PV profile acceleration a_p(k), m/s^2", T::kFloat64, a_p_.data());
  add("a_h", "HDV realised acceleration, m/s^2", T::kFloat64, a_h_.data());
  add("gap_pc", "PV-CAV gap after the step, m", T::kFloat64, gap_pc_.data());
  add("gap_ch", "CAV-HDV gap after the step, m", T::kFloat64, gap_ch_.data());
  add("x_before", "car-following state x(k) = [x1 m, x2 m/s]", T::kFloat64, x_before_.data(), 2);
  add("x_after", "car-following state x(k+1)", T::kFloat64, x_after_.data(), 2);
  add("collision", "PV-CAV gap <= dynamics.collision_gap after the step", T::kBool, collision_.data());
  add("collision_ch", "CAV-HDV gap <= dynamics.collision_gap after the step", T::kBool, collision_ch_.data());
  add("violation", "x(k+1) outside X or u_applied outside U (the trainer's violation count)", T::kBool,
      violation_.data());
  add("tube_flag", "certified: the tube monitor saw a disturbance outside W", T::kBool, tube_flag_.data());
  add("intervention", "|u_safe - u_rl| > 0.1 m/s^2 (kInterventionThreshold: every output's intervention)", T::kBool,
      intervention_.data());
  add("episode_done", "an episode ended on this call (the episode_* fields are valid)", T::kBool,
      episode_done_.data());
  add("episode_return", "sum of rewards of the ended episode", T::kFloat64, ep_return_.data());
  add("episode_steps", "steps of the ended episode", T::kInt32, ep_steps_.data());
  add("episode_energy_c_J", "CAV energy of the ended episode, J", T::kFloat64, ep_energy_c_.data());
  add("episode_energy_h_J", "HDV energy of the ended episode, J", T::kFloat64, ep_energy_h_.data());
  add("episode_kj_per_km_c", "CAV energy per distance of the ended episode, kJ/km", T::kFloat64, ep_kjkm_c_.data());
  add("episode_kj_per_km_h", "HDV energy per distance of the ended episode, kJ/km", T::kFloat64, ep_kjkm_h_.data());
  add("episode_holistic_kj_per_km", "CAV + HDV kJ/km of the ended episode", T::kFloat64, ep_holistic_.data());
  add("episode_min_gap_pc", "minimum PV-CAV gap of the ended episode, m", T::kFloat64, ep_min_gap_pc_.data());
  add("episode_min_gap_ch", "minimum CAV-HDV gap of the ended episode, m", T::kFloat64, ep_min_gap_ch_.data());
  add("episode_collisions", "steps with a PV-CAV collision in the ended episode", T::kInt32, ep_collisions_.data());
  add("episode_mean_abs_T_error", "mean |T_hat - T| of the ended episode, s", T::kFloat64, ep_T_error_.data());
  add("episode_profile_id", "leader profile id of the ended episode", T::kInt32, ep_profile_id_.data());
}

const VecWorld& VecEnv::world() const {
  if (!world_) throw std::logic_error("VecEnv: call reset() first");
  return *world_;
}

void VecEnv::BuildWorld(std::uint64_t seed) {
  if (!pool_ || pool_seed_ != seed) {
    // The trainer draws the (synthetic) pool from the run seed too.
    pool_ = std::make_shared<const LeaderPool>(
        LoadLeaderPool(config_.world.leader, ResolveDataDir(config_), config_.world.dynamics.tau, seed));
    pool_seed_ = seed;
  }
  WorldOptions wo;
  wo.num_envs = options_.num_envs;
  wo.seed = seed;
  wo.terminate_on_collision = options_.terminate_on_collision;
  wo.auto_reset = options_.autoreset == AutoresetMode::kSameStep;  // next-step: reset on the next call
  world_ = std::make_unique<VecWorld>(config_.world, pool_, wo);
}

void VecEnv::ClearStepFields() {
  for (auto* v : {&reward_, &u_rl_, &u_safe_, &u_applied_, &r_c_, &r_h_, &r_t_, &r_s_, &power_c_, &power_h_,
                  &a_p_, &a_h_, &gap_pc_, &gap_ch_, &x_before_, &x_after_, &solve_ms_, &final_obs_, &ep_return_,
                  &ep_energy_c_, &ep_energy_h_, &ep_kjkm_c_, &ep_kjkm_h_, &ep_holistic_, &ep_min_gap_pc_,
                  &ep_min_gap_ch_, &ep_T_error_}) {
    std::fill(v->begin(), v->end(), kNaN);
  }
  std::fill(reward_.begin(), reward_.end(), 0.0);
  for (auto* v : {&terminated_, &truncated_, &reset_, &collision_, &collision_ch_, &violation_, &tube_flag_,
                  &fallback_, &intervention_, &episode_done_}) {
    std::fill(v->begin(), v->end(), 0);
  }
  for (auto* v : {&status_, &qp_}) std::fill(v->begin(), v->end(), -1);
  for (auto* v : {&plan_age_, &ep_steps_, &ep_collisions_, &ep_profile_id_}) std::fill(v->begin(), v->end(), 0);
}

void VecEnv::Reset(std::optional<std::uint64_t> seed, const std::vector<EnvResetOptions>* per_env) {
  const int E = options_.num_envs;
  if (per_env && static_cast<int>(per_env->size()) != E) {
    throw std::invalid_argument("reset options: expected " + std::to_string(E) + " entries, got " +
                                std::to_string(per_env->size()));
  }
  const bool fresh = !world_ || seed.has_value();
  if (fresh) BuildWorld(seed.value_or(options_.seed));  // a new world has reset every env as in training
  for (int e = 0; e < E; ++e) {
    if (per_env) {
      world_->ResetEnv(e, (*per_env)[static_cast<std::size_t>(e)]);
    } else if (!fresh) {
      world_->ResetEnv(e);
    }
    loop_->ResetLane(e);
  }
  std::fill(needs_reset_.begin(), needs_reset_.end(), 0);
  ClearStepFields();
  world_->Observations(obs_.data());
  for (int e = 0; e < E; ++e) {
    k_[static_cast<std::size_t>(e)] = world_->EpisodeStep(e);
    T_hat_[static_cast<std::size_t>(e)] = world_->EstimatedTimeHeadway(e);
    T_true_[static_cast<std::size_t>(e)] = world_->TrueTimeHeadway(e);
  }
}

void VecEnv::Step(const double* u_rl) {
  if (!world_) throw std::logic_error("VecEnv: call reset() before step()");
  const int E = options_.num_envs;
  const bool next_step = options_.autoreset == AutoresetMode::kNextStep;
  for (int e = 0; e < E; ++e) {
    const bool held = next_step && needs_reset_[static_cast<std::size_t>(e)];
    if (!held && !std::isfinite(u_rl[e])) {
      throw std::invalid_argument("actions: the action of env " + std::to_string(e) + " is not finite (" +
                                  std::to_string(u_rl[e]) + ")");
    }
  }
  ClearStepFields();
  // Next-step auto-reset: the env that ended on the last call starts its new episode now
  // and is held (not stepped) by the world on this call.
  for (int e = 0; e < E; ++e) {
    const auto i = static_cast<std::size_t>(e);
    stepping_[i] = 1;
    if (next_step && needs_reset_[i]) {
      world_->ResetEnv(e);
      stepping_[i] = 0;
      reset_[i] = 1;
      needs_reset_[i] = 0;
    }
  }
  // A held env is certified too (the batch takes every env) and its certification forgotten below.
  loop_->Step(*world_, u_rl, stepping_.data(), next_step ? InactiveLanes::kHold : InactiveLanes::kStepWithZero,
              nullptr);
  const StepBatch& batch = loop_->batch();
  for (int e = 0; e < E; ++e) {
    const auto i = static_cast<std::size_t>(e);
    const StepInfo& info = batch.info[i];
    k_[i] = info.k;
    T_true_[i] = world_->TrueTimeHeadway(e);
    if (!stepping_[i]) {
      T_hat_[i] = world_->EstimatedTimeHeadway(e);
      loop_->ResetLane(e);  // forget this call's certification of the held env
      continue;
    }
    const StepRecord& step = loop_->record(e);
    u_rl_[i] = step.u_L;
    u_safe_[i] = step.u_s;
    reward_[i] = info.reward;
    terminated_[i] = info.terminal;
    truncated_[i] = info.truncated;
    u_applied_[i] = info.u_applied;
    r_c_[i] = info.terms.r_c;
    r_h_[i] = info.terms.r_h;
    r_t_[i] = info.terms.r_t;
    r_s_[i] = info.terms.r_s;
    power_c_[i] = info.power_c_W;
    power_h_[i] = info.power_h_W;
    T_hat_[i] = info.T_hat;
    a_p_[i] = info.a_p;
    a_h_[i] = info.a_h;
    gap_pc_[i] = info.gap_pc;
    gap_ch_[i] = info.gap_ch;
    x_before_[2 * i] = info.x_before(0);
    x_before_[2 * i + 1] = info.x_before(1);
    x_after_[2 * i] = info.x_after(0);
    x_after_[2 * i + 1] = info.x_after(1);
    collision_[i] = info.collision;
    collision_ch_[i] = info.collision_ch;
    violation_[i] = step.Violation();
    intervention_[i] = step.Intervened();
    if (loop_->certifies()) {
      const CertifiedAction& c = loop_->certified(e);
      status_[i] = c.status;
      qp_[i] = c.qp;
      fallback_[i] = IsFallback(step.status);
      plan_age_[i] = c.plan_age;
      solve_ms_[i] = step.certify_ms;
      tube_flag_[i] = step.TubeFlag();
    }
    if (info.done) needs_reset_[i] = next_step;
  }
  for (const EpisodeSummary& s : batch.finished) {
    const auto i = static_cast<std::size_t>(s.env);
    episode_done_[i] = 1;
    ep_return_[i] = s.return_total;
    ep_steps_[i] = s.steps;
    ep_energy_c_[i] = s.energy_c_J;
    ep_energy_h_[i] = s.energy_h_J;
    ep_kjkm_c_[i] = s.kj_per_km_c;
    ep_kjkm_h_[i] = s.kj_per_km_h;
    ep_holistic_[i] = s.holistic_kj_per_km;
    ep_min_gap_pc_[i] = s.min_gap_pc;
    ep_min_gap_ch_[i] = s.min_gap_ch;
    ep_collisions_[i] = s.collisions;
    ep_T_error_[i] = s.mean_abs_T_error;
    ep_profile_id_[i] = s.profile_id;
    if (!next_step) {  // same-step: the world has reset the env already
      loop_->ResetLane(s.env);
      const std::size_t D = static_cast<std::size_t>(obs_dim_);
      std::copy_n(batch.next_observation.data() + i * D, D, final_obs_.data() + i * D);
    }
  }
  if (next_step) {
    std::copy(batch.next_observation.begin(), batch.next_observation.end(), obs_.begin());
  } else {
    world_->Observations(obs_.data());
  }
}

void VecEnv::CarFollowingStates(double* out) const {
  const VecWorld& w = world();
  for (int e = 0; e < options_.num_envs; ++e) {
    const Eigen::Vector2d x = w.CarFollowingState(e);
    out[2 * e] = x(0);
    out[2 * e + 1] = x(1);
  }
}

void VecEnv::LeaderPredictions(int horizon, double* out) const {
  const VecWorld& w = world();
  for (int e = 0; e < options_.num_envs; ++e) {
    w.PredictLeaderAcceleration(e, horizon, out + static_cast<std::size_t>(e) * static_cast<std::size_t>(horizon));
  }
}

}  // namespace ecodrive
