#include "lib/world/vec_world.h"

#include <cmath>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "lib/core/binary_io.h"
#include "lib/world/disturbance.h"
#include "lib/world/observation.h"
#include "lib/world/random.h"
#include "lib/world/vehicle.h"

namespace ecodrive {
namespace {

// The scenario's letter (A, B, C): its byte in a saved world state.
char ScenarioLetter(WorldScenario s) { return ChoiceText(s)[0]; }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t kMagic = 0x45434f574f524c44ULL;  // "ECOWORLD"
constexpr std::uint32_t kVersion = 1;
constexpr const char* kState = "world state";  // names the saved state in read errors

}  // namespace

VecWorld::VecWorld(const WorldConfig& config, LeaderPoolPtr pool, const WorldOptions& options)
    : config_(config),
      options_(options),
      pool_(std::move(pool)),
      model_(config.dynamics),
      energy_(config.energy),
      idm_(config.idm),
      estimator_(config.estimator, config.idm, config.dynamics.tau),
      num_envs_(options.num_envs),
      obs_dim_(ObservationDim(config.scenario)),
      scenario_(config.scenario) {
  if (num_envs_ < 1) throw std::invalid_argument("VecWorld: num_envs must be >= 1");
  if (!pool_ || pool_->size() == 0) throw std::invalid_argument("VecWorld: empty leader pool");
  if (ChoiceWordOrNull(scenario_) == nullptr) throw std::invalid_argument("VecWorld: scenario must be A, B or C");
  for (const auto& p : pool_->profiles)
    if (std::abs(p.tau - config.dynamics.tau) > 1e-12)
      throw std::invalid_argument("VecWorld: leader profile " + std::to_string(p.id) +
                                  " is sampled at a different tau than world.dynamics.tau");
  const auto& d = config.drivers;
  for (int i = 0; i < d.count; ++i)
    T_values_.push_back(d.count == 1 ? d.time_headway_min
                                     : d.time_headway_min + (d.time_headway_max - d.time_headway_min) * i /
                                                                (d.count - 1));
  const auto n = static_cast<std::size_t>(num_envs_);
  stream_seed_.resize(n);
  rng_.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    stream_seed_[e] = StreamSeed(options.seed, static_cast<std::uint64_t>(options.first_env_index) + e);
    rng_[e].seed(stream_seed_[e]);
  }
  for (auto* v : {&s_p_, &v_p_, &s_c_, &v_c_, &s_h_, &v_h_, &T_, &return_, &min_gap_pc_, &min_gap_ch_,
                  &abs_T_err_})
    v->assign(n, 0.0);
  noise_in_measurement_ = PvNoiseInMeasurement(config.disturbance);
  measured_ds_.assign(n, 0.0);
  measured_dv_.assign(n, 0.0);
  k_.assign(n, 0);
  profile_.assign(n, 0);
  episode_.assign(n, 0);
  est_.resize(n);
  acc_c_.resize(n);
  acc_h_.resize(n);
  collisions_.assign(n, 0);
  collisions_ch_.assign(n, 0);
  ended_by_collision_.assign(n, 0);
  for (std::size_t e = 0; e < n; ++e) episode_[e] = ~std::uint64_t{0};  // first reset → 0
  ResetAll();
}

std::size_t VecWorld::Idx(int env) const {
  if (env < 0 || env >= num_envs_) throw std::out_of_range("VecWorld: env index " + std::to_string(env));
  return static_cast<std::size_t>(env);
}

void VecWorld::ResetAll() {
  for (int e = 0; e < num_envs_; ++e) ResetEnv(e);
}

void VecWorld::ResetEnv(int env, const EnvResetOptions& o) {
  const std::size_t e = Idx(env);
  auto& rng = rng_[e];
  int profile = o.profile_index;
  if (profile < 0) profile = UniformIndex(rng, pool_->size());
  if (profile >= pool_->size()) throw std::out_of_range("VecWorld: profile index " + std::to_string(profile));
  double T = o.time_headway;
  if (std::isnan(T)) {
    T = config_.drivers.sample ? T_values_[static_cast<std::size_t>(UniformIndex(rng, static_cast<int>(T_values_.size())))]
                               : config_.idm.time_headway;
  }
  if (noise_in_measurement_) {
    const PvNoise error = MeasurementError(SamplePvNoise(rng, config_.disturbance), config_.disturbance);
    measured_ds_[e] = error.ds;
    measured_dv_[e] = error.dv;
  }
  const auto& init = config_.initial;
  const double gap_pc = std::isnan(o.gap_pc) ? init.gap_pc : o.gap_pc;
  const double gap_ch = std::isnan(o.gap_ch) ? init.gap_ch : o.gap_ch;
  const double v_p0 = pool_->profiles[static_cast<std::size_t>(profile)].Speed(0);
  double v_c0 = init.speed_c, v_h0 = init.speed_h;
  if (init.derive_from_leader) {
    v_c0 = std::max(0.0, v_p0 - init.speed_diff_pc);
    v_h0 = std::max(0.0, v_c0 + (init.speed_h - init.speed_c));
  }
  if (!std::isnan(o.speed_c)) {
    v_c0 = std::max(0.0, o.speed_c);
    v_h0 = std::max(0.0, v_c0 + (init.speed_h - init.speed_c));
  }
  profile_[e] = profile;
  T_[e] = T;
  k_[e] = 0;
  ++episode_[e];
  v_p_[e] = v_p0;
  if (scenario_ == WorldScenario::kA) {
    s_h_[e] = 0.0;
    v_h_[e] = v_c0;
    s_p_[e] = gap_pc;
    s_c_[e] = v_c_[e] = kNaN;
    min_gap_ch_[e] = kNaN;
    min_gap_pc_[e] = gap_pc;
  } else {
    s_h_[e] = 0.0;
    v_h_[e] = v_h0;
    s_c_[e] = gap_ch;
    v_c_[e] = v_c0;
    s_p_[e] = gap_ch + gap_pc;
    min_gap_pc_[e] = gap_pc;
    min_gap_ch_[e] = gap_ch;
  }
  estimator_.Reset(&est_[e]);
  acc_c_[e] = EnergyAccount();
  acc_h_[e] = EnergyAccount();
  return_[e] = 0.0;
  abs_T_err_[e] = 0.0;
  collisions_[e] = collisions_ch_[e] = 0;
  ended_by_collision_[e] = 0;
}

VehicleState VecWorld::MeasuredPv(std::size_t e) const {
  // Without a measurement mode the truth itself (no + 0.0, which would turn −0.0 into 0.0).
  if (!noise_in_measurement_) return {s_p_[e], v_p_[e]};
  return {s_p_[e] + measured_ds_[e], v_p_[e] + measured_dv_[e]};
}

void VecWorld::WriteObservation(std::size_t e, double* out) const {
  const VehicleState p = MeasuredPv(e);
  if (scenario_ == WorldScenario::kA) {  // no CAV: the HDV follows the PV
    WriteFollowingObservation(3, p.s - s_h_[e], 0.0, p.v, v_h_[e], 0.0, out);
  } else {
    WriteFollowingObservation(obs_dim_, p.s - s_c_[e], s_c_[e] - s_h_[e], p.v, v_c_[e], v_h_[e], out);
  }
}

void VecWorld::Observations(double* out) const {
  for (std::size_t e = 0; e < static_cast<std::size_t>(num_envs_); ++e)
    WriteObservation(e, out + e * static_cast<std::size_t>(obs_dim_));
}

void VecWorld::Observations(float* out) const {
  double tmp[5];
  for (std::size_t e = 0; e < static_cast<std::size_t>(num_envs_); ++e) {
    WriteObservation(e, tmp);
    for (int j = 0; j < obs_dim_; ++j) out[e * static_cast<std::size_t>(obs_dim_) + static_cast<std::size_t>(j)] = static_cast<float>(tmp[j]);
  }
}

void VecWorld::Observation(int env, double* out) const { WriteObservation(Idx(env), out); }

Eigen::Vector2d VecWorld::CarFollowingState(int env) const {
  const std::size_t e = Idx(env);
  const VehicleState p = MeasuredPv(e);
  if (scenario_ == WorldScenario::kA) return model_.State(p.s, p.v, s_h_[e], v_h_[e]);
  return model_.State(p.s, p.v, s_c_[e], v_c_[e]);
}

void VecWorld::PredictLeaderAcceleration(int env, int horizon, double* out) const {
  const std::size_t e = Idx(env);
  const std::uint64_t key =
      Mix64(stream_seed_[e] ^ Mix64(episode_[e] * 0x100000001b3ULL + static_cast<std::uint64_t>(k_[e]) + 0x7f4a7c15ULL));
  PredictPvAcceleration(pool_->profiles[static_cast<std::size_t>(profile_[e])], k_[e], horizon,
                        config_.disturbance, key, out);
}

std::vector<double> VecWorld::PredictLeaderAcceleration(int env, int horizon) const {
  std::vector<double> out(static_cast<std::size_t>(horizon > 0 ? horizon : 0));
  PredictLeaderAcceleration(env, horizon, out.data());
  return out;
}

PhysicalState VecWorld::State(int env) const {
  const std::size_t e = Idx(env);
  return {s_p_[e], v_p_[e], s_c_[e], v_c_[e], s_h_[e], v_h_[e]};
}

double VecWorld::LeaderAcceleration(int env) const {
  const std::size_t e = Idx(env);
  return pool_->profiles[static_cast<std::size_t>(profile_[e])].Accel(k_[e]);
}

void VecWorld::Step(const double* u_applied, StepBatch* out) { Step(u_applied, out, nullptr); }

void VecWorld::Step(const double* u_applied, StepBatch* out, const std::uint8_t* active) {
  const auto n = static_cast<std::size_t>(num_envs_);
  out->info.resize(n);
  out->next_observation.resize(n * static_cast<std::size_t>(obs_dim_));
  out->finished.clear();
  const double tau = model_.tau;
  const auto& dist = config_.disturbance;
  const auto& rc = config_.reward;
  const double collision_gap = config_.dynamics.collision_gap;
  const bool has_cav = scenario_ != WorldScenario::kA;
  for (std::size_t e = 0; e < n; ++e) {
    StepInfo& info = out->info[e];
    if (active && !active[e]) {
      info = StepInfo();
      info.k = k_[e];
      WriteObservation(e, out->next_observation.data() + e * static_cast<std::size_t>(obs_dim_));
      continue;
    }
    const LeaderProfile& profile = pool_->profiles[static_cast<std::size_t>(profile_[e])];
    const int k = k_[e];
    info.k = k;
    info.a_p = profile.Accel(k);
    const VehicleState p0{s_p_[e], v_p_[e]}, h0{s_h_[e], v_h_[e]};
    const VehicleState c0{s_c_[e], v_c_[e]};
    // The HDV's leader: the CAV, or the PV in scenario A.
    const VehicleState lead0 = has_cav ? c0 : p0;
    // The PV's follower, whose car-following state x is reported: the CAV, or the HDV in A.
    const VehicleState follower0 = has_cav ? c0 : h0;
    const VehicleState measured0 = MeasuredPv(e);
    info.x_before = model_.State(measured0.s, measured0.v, follower0.s, follower0.v);
    abs_T_err_[e] += std::abs(est_[e].estimate - T_[e]);

    // Random draws, always in this order.
    const PvNoise pv_noise = SamplePvNoise(rng_[e], dist);
    const double hdv_factor = SampleHdvNoiseFactor(rng_[e], dist);

    // CAV.
    VehicleState c1 = c0;
    if (has_cav) {
      if (!std::isfinite(u_applied[e]))
        throw std::invalid_argument("VecWorld::Step: CAV acceleration of env " + std::to_string(e) +
                                    " is not finite");
      info.u_applied = EffectiveAcceleration(c0.v, u_applied[e], tau);
      info.power_c_W = energy_.Power(c0.v, info.u_applied);
      c1 = StepVehicle(c0, info.u_applied, tau);
    } else {
      info.u_applied = kNaN;
      info.power_c_W = 0.0;
    }
    // HDV (IDM behind its leader, multiplicative noise, stop clamp).
    const double gap_h = lead0.s - h0.s;
    const double dv_h = h0.v - lead0.v;
    info.a_h = EffectiveAcceleration(h0.v, hdv_factor * idm_.Acceleration(T_[e], h0.v, gap_h, dv_h), tau);
    info.power_h_W = energy_.Power(h0.v, info.a_h);
    info.a_h_estimated = idm_.Acceleration(est_[e].estimate, h0.v, gap_h, dv_h);
    const VehicleState h1 = StepVehicle(h0, info.a_h, tau);
    // PV.
    const VehicleState p1 = StepPv(p0, info.a_p, noise_in_measurement_ ? PvNoise{} : pv_noise, tau);

    // Rewards (energy terms on step k, gap terms on the state after the step).
    info.terms = RewardTerms();
    if (has_cav) {
      info.terms.r_c = EnergyReward(rc.alpha_c, info.power_c_W, tau, rc.energy_clip);
      if (scenario_ == WorldScenario::kC)
        info.terms.r_h = EnergyReward(rc.alpha_h, energy_.Power(h0.v, info.a_h_estimated), tau, rc.energy_clip);
      info.terms.r_t = EfficiencyReward(rc, p1.s - c1.s, c1.v);
      info.terms.r_s = SafetyReward(rc, p1.s - c1.s, p1.v, c1.v);
    }

    // T̂ from the HDV's observed speed change.
    estimator_.Update(&est_[e], h0.v, gap_h, lead0.v, h1.v);
    info.T_hat = est_[e].estimate;

    // Commit the new state.
    s_p_[e] = p1.s; v_p_[e] = p1.v;
    s_h_[e] = h1.s; v_h_[e] = h1.v;
    if (has_cav) { s_c_[e] = c1.s; v_c_[e] = c1.v; }
    if (noise_in_measurement_) {
      const PvNoise error = MeasurementError(pv_noise, dist);
      measured_ds_[e] = error.ds;
      measured_dv_[e] = error.dv;
    }
    const VehicleState follower1 = has_cav ? c1 : h1;
    const VehicleState measured1 = MeasuredPv(e);
    info.x_after = model_.State(measured1.s, measured1.v, follower1.s, follower1.v);
    info.gap_pc = p1.s - follower1.s;
    info.gap_ch = has_cav ? c1.s - h1.s : kNaN;
    info.collision = info.gap_pc <= collision_gap;
    info.collision_ch = has_cav && info.gap_ch <= collision_gap;
    info.reward = info.terms.Total();
    info.terminal = false;
    if (info.collision && options_.terminate_on_collision && has_cav) {
      info.reward = rc.collision_penalty;
      info.terminal = true;
    }

    // Accounting.
    if (has_cav) acc_c_[e].Add(info.power_c_W, tau, c1.s - c0.s);
    acc_h_[e].Add(info.power_h_W, tau, h1.s - h0.s);
    return_[e] += info.reward;
    min_gap_pc_[e] = std::min(min_gap_pc_[e], info.gap_pc);
    if (has_cav) min_gap_ch_[e] = std::min(min_gap_ch_[e], info.gap_ch);
    collisions_[e] += info.collision ? 1 : 0;
    collisions_ch_[e] += info.collision_ch ? 1 : 0;
    ended_by_collision_[e] = info.terminal ? 1 : 0;
    k_[e] = k + 1;
    info.truncated = !info.terminal && k_[e] >= config_.episode_steps;
    info.done = info.terminal || info.truncated;
    WriteObservation(e, out->next_observation.data() + e * static_cast<std::size_t>(obs_dim_));
    if (info.done) {
      out->finished.push_back(Summarise(e));
      if (options_.auto_reset) ResetEnv(static_cast<int>(e));
    }
  }
}

EpisodeSummary VecWorld::Summarise(std::size_t e) const {
  EpisodeSummary s;
  s.env = static_cast<int>(e);
  s.episode = episode_[e];
  s.profile_index = profile_[e];
  s.profile_id = pool_->profiles[static_cast<std::size_t>(profile_[e])].id;
  s.steps = k_[e];
  s.time_headway = T_[e];
  s.mean_abs_T_error = k_[e] > 0 ? abs_T_err_[e] / k_[e] : 0.0;
  s.final_T_hat = est_[e].estimate;
  s.return_total = return_[e];
  const bool has_cav = scenario_ != WorldScenario::kA;
  s.energy_c_J = has_cav ? acc_c_[e].energy_J : kNaN;
  s.distance_c_m = has_cav ? acc_c_[e].distance_m : kNaN;
  s.kj_per_km_c = has_cav ? acc_c_[e].KjPerKm() : kNaN;
  s.energy_h_J = acc_h_[e].energy_J;
  s.distance_h_m = acc_h_[e].distance_m;
  s.kj_per_km_h = acc_h_[e].KjPerKm();
  s.holistic_kj_per_km = has_cav ? s.kj_per_km_c + s.kj_per_km_h : s.kj_per_km_h;
  s.min_gap_pc = min_gap_pc_[e];
  s.min_gap_ch = min_gap_ch_[e];
  s.collisions = collisions_[e];
  s.collisions_ch = collisions_ch_[e];
  s.ended_by_collision = ended_by_collision_[e] != 0;
  return s;
}

void VecWorld::Save(std::ostream& out) const {
  namespace io = binary_io;
  io::Write(out, kMagic);
  io::Write(out, kVersion);
  io::Write<std::int32_t>(out, num_envs_);
  io::Write<std::int32_t>(out, pool_->size());
  io::Write(out, ScenarioLetter(scenario_));  // one char, as the states written before the enum
  io::Write(out, options_.seed);
  io::Write<std::int32_t>(out, options_.first_env_index);
  for (const auto* v : {&s_p_, &v_p_, &s_c_, &v_c_, &s_h_, &v_h_, &T_, &return_, &min_gap_pc_, &min_gap_ch_,
                        &abs_T_err_})
    io::WriteVector(out, *v);
  io::WriteVector(out, k_);
  io::WriteVector(out, profile_);
  io::WriteVector(out, episode_);
  io::WriteVector(out, collisions_);
  io::WriteVector(out, collisions_ch_);
  io::WriteVector(out, ended_by_collision_);
  io::WriteVector(out, acc_c_);
  io::WriteVector(out, acc_h_);
  if (noise_in_measurement_) {  // only then: the transition-mode state keeps its bytes
    io::WriteVector(out, measured_ds_);
    io::WriteVector(out, measured_dv_);
  }
  for (std::size_t e = 0; e < rng_.size(); ++e) {
    io::WriteEngine(out, rng_[e]);
    est_[e].Save(out);
  }
}

void VecWorld::Load(std::istream& in) {
  namespace io = binary_io;
  if (io::Read<std::uint64_t>(in, kState) != kMagic) throw std::runtime_error("VecWorld::Load: not a world state");
  if (io::Read<std::uint32_t>(in, kState) != kVersion) throw std::runtime_error("VecWorld::Load: unsupported version");
  const auto n = io::Read<std::int32_t>(in, kState);
  const auto pool_size = io::Read<std::int32_t>(in, kState);
  const auto scenario = io::Read<char>(in, kState);
  const auto seed = io::Read<std::uint64_t>(in, kState);
  const auto first = io::Read<std::int32_t>(in, kState);
  if (n != num_envs_ || pool_size != pool_->size() || scenario != ScenarioLetter(scenario_) || seed != options_.seed ||
      first != options_.first_env_index) {
    std::ostringstream m;
    m << "VecWorld::Load: state of a different world (envs " << n << " vs " << num_envs_ << ", pool "
      << pool_size << " vs " << pool_->size() << ", scenario " << scenario << " vs " << scenario_ << ")";
    throw std::runtime_error(m.str());
  }
  for (auto* v : {&s_p_, &v_p_, &s_c_, &v_c_, &s_h_, &v_h_, &T_, &return_, &min_gap_pc_, &min_gap_ch_,
                  &abs_T_err_})
    io::ReadVector(in, v, kState);
  io::ReadVector(in, &k_, kState);
  io::ReadVector(in, &profile_, kState);
  io::ReadVector(in, &episode_, kState);
  io::ReadVector(in, &collisions_, kState);
  io::ReadVector(in, &collisions_ch_, kState);
  io::ReadVector(in, &ended_by_collision_, kState);
  io::ReadVector(in, &acc_c_, kState);
  io::ReadVector(in, &acc_h_, kState);
  if (noise_in_measurement_) {
    io::ReadVector(in, &measured_ds_, kState);
    io::ReadVector(in, &measured_dv_, kState);
  }
  for (std::size_t e = 0; e < rng_.size(); ++e) {
    io::ReadEngine(in, &rng_[e], kState);
    est_[e].Load(in);
  }
  const std::size_t count = rng_.size();
  bool sizes_ok = k_.size() == count && profile_.size() == count && episode_.size() == count &&
                  collisions_.size() == count && collisions_ch_.size() == count &&
                  ended_by_collision_.size() == count && acc_c_.size() == count && acc_h_.size() == count &&
                  measured_ds_.size() == count && measured_dv_.size() == count;
  for (const auto* v : {&s_p_, &v_p_, &s_c_, &v_c_, &s_h_, &v_h_, &T_, &return_, &min_gap_pc_, &min_gap_ch_,
                        &abs_T_err_})
    sizes_ok = sizes_ok && v->size() == count;
  for (std::size_t e = 0; sizes_ok && e < count; ++e)
    sizes_ok = profile_[e] >= 0 && profile_[e] < pool_->size();
  if (!sizes_ok) throw std::runtime_error("VecWorld::Load: corrupt state");
}

}  // namespace ecodrive
