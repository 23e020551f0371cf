#pragma once
/// @file Config structs of the simulated PV → CAV → HDV world (SPEC §1–§7).
/// Defaults are the paper's, except the standstill distance d0 (see SPEC §2).

#include <array>
#include <string>
#include <vector>

#include "lib/config/bounds.h"
#include "lib/config/config_choice.h"
#include "lib/config/id_split.h"

namespace ecodrive {

/// world.disturbance.predictor: the PV acceleration preview (YAML words in ChoiceWords).
enum class PvPredictor { kNoisyTruth, kTruth, kConstantSpeed, kConstantAccel };
constexpr std::array<ChoiceWord<PvPredictor>, 4> ChoiceWords(PvPredictor) {
  return {{{PvPredictor::kNoisyTruth, "noisy_truth"},
           {PvPredictor::kTruth, "truth"},
           {PvPredictor::kConstantSpeed, "constant_speed"},
           {PvPredictor::kConstantAccel, "constant_accel"}}};
}

/// world.disturbance.pv_noise: where the PV noise enters (YAML words in ChoiceWords).
enum class PvNoiseMode { kTransition, kMeasurement, kMeasurementVertices, kMeasurementOptimistic };
constexpr std::array<ChoiceWord<PvNoiseMode>, 4> ChoiceWords(PvNoiseMode) {
  return {{{PvNoiseMode::kTransition, "transition"},
           {PvNoiseMode::kMeasurement, "measurement"},
           {PvNoiseMode::kMeasurementVertices, "measurement_vertices"},
           {PvNoiseMode::kMeasurementOptimistic, "measurement_optimistic"}}};
}

/// world.reward.efficiency: the shape of the efficiency reward (YAML words in ChoiceWords).
enum class EfficiencyTerm { kCliff, kHinge };
constexpr std::array<ChoiceWord<EfficiencyTerm>, 2> ChoiceWords(EfficiencyTerm) {
  return {{{EfficiencyTerm::kCliff, "cliff"}, {EfficiencyTerm::kHinge, "hinge"}}};
}

/// world.leader.source: where the leader profiles come from (YAML words in ChoiceWords).
enum class LeaderSource { kSynthetic, kNgsimEvents, kNgsimPlatoons, kDriveCycle, kRecorded, kPool };
constexpr std::array<ChoiceWord<LeaderSource>, 6> ChoiceWords(LeaderSource) {
  return {{{LeaderSource::kSynthetic, "synthetic"},
           {LeaderSource::kNgsimEvents, "ngsim_events"},
           {LeaderSource::kNgsimPlatoons, "ngsim_platoons"},
           {LeaderSource::kDriveCycle, "drive_cycle"},
           {LeaderSource::kRecorded, "recorded"},
           {LeaderSource::kPool, "pool"}}};
}

/// world.scenario: A (PV, HDV), B (PV, CAV), C (PV, CAV, HDV) (YAML words in ChoiceWords).
enum class WorldScenario { kA, kB, kC };
constexpr std::array<ChoiceWord<WorldScenario>, 3> ChoiceWords(WorldScenario) {
  return {{{WorldScenario::kA, "A"}, {WorldScenario::kB, "B"}, {WorldScenario::kC, "C"}}};
}

/// Double-integrator vehicles and the constant-time-headway spacing policy (SPEC §2).
struct DynamicsConfig {
  double tau = 0.5;                  ///< controller/simulation step, s
  double headway = 0.5;              ///< h of x1 = s_pc − h·v_c − d0, s
  double standstill_distance = 3.0;  ///< d0, m; 0 reproduces the paper, > 2 keeps gaps > 0
  double collision_gap = 0.0;        ///< a gap ≤ this is a collision, m

  template <class V>
  void Visit(V& v) {
    v.Field("tau", tau, Positive());
    v.Field("headway", headway, NonNegative());
    v.Field("standstill_distance", standstill_distance, NonNegative());
    v.Field("collision_gap", collision_gap, Any());
  }
};

/// Initial conditions of an episode (SPEC §7).
struct InitialStateConfig {
  double gap_pc = 20.0;        ///< s_pc(0), m (evaluation uses 15)
  double gap_ch = 20.0;        ///< s_ch(0), m
  double speed_diff_pc = 1.6416;  ///< v_p(0) − v_c(0), m/s
  double speed_c = 8.5;        ///< v_c(0), m/s (ignored when derive_from_leader)
  double speed_h = 8.0;        ///< v_h(0), m/s (ignored when derive_from_leader)
  /// true: v_c(0) = v_p(0) − speed_diff_pc from the leader profile and
  /// v_h(0) = v_c(0) + (speed_h − speed_c); false: speed_c, speed_h as given.
  bool derive_from_leader = true;

  template <class V>
  void Visit(V& v) {
    v.Field("gap_pc", gap_pc, Positive());
    v.Field("gap_ch", gap_ch, Positive());
    v.Field("speed_diff_pc", speed_diff_pc, Any());
    v.Field("speed_c", speed_c, NonNegative());
    v.Field("speed_h", speed_h, NonNegative());
    v.Field("derive_from_leader", derive_from_leader);
  }
};

/// Disturbances of SPEC §3.
struct DisturbanceConfig {
  bool enabled = true;  ///< false: every disturbance is zero (nominal world)
  /// PV acceleration predictor over the horizon: "constant_speed" (ā_p = 0, the default: a
  /// CAV can run it behind a human-driven leader), "constant_accel" (ā_p = a_p(k)),
  /// "noisy_truth" (the paper's preview: a_p(k+i) + Δa_p, the recorded leader's own future,
  /// which no sensor gives; the configs/paper_*.yaml pin it) or "truth". Safety does not rest
  /// on it (mpc.brake_savable); it is the tube MPC's nominal.
  PvPredictor predictor = PvPredictor::kConstantSpeed;
  double prediction_sigma = 0.1;   ///< σ of Δa_p, m/s²
  double prediction_bound = 0.2;   ///< truncation n_p of Δa_p, m/s²
  double measurement_bound_s = 0.1;  ///< b_s of Δs ~ U[−b_s, b_s], m
  double measurement_bound_v = 0.2;  ///< b_v of Δv ~ U[−b_v, b_v], m/s
  /// Where the PV noise Δ_p = [Δs, Δv] enters. "transition" (SPEC §3, the paper): the PV's own
  /// motion, x_p(k+1) = A (x_p + Δ_p) + B a_p, so a stopped PV moves by up to b_s + τ b_v per
  /// step. Otherwise the PV moves exactly by its profile and Δ_p enters only what the CAV
  /// measures (observation, car-following state x; the true gap decides collisions):
  /// "measurement" (Δ_p drawn as for transition), "measurement_vertices" (each component at
  /// ±its bound, the sign of that draw), "measurement_optimistic" (+b_s, +b_v at every step:
  /// the CAV sees a larger gap and a faster leader than the truth; the falsifier's worst sign).
  PvNoiseMode pv_noise = PvNoiseMode::kTransition;
  double hdv_sigma = 0.1;          ///< σ of the HDV multiplicative noise Δa_h
  double hdv_bound = 0.05;         ///< truncation of Δa_h
  /// true: the noise above may exceed the MPC's W (mpc.disturbance_bound) on purpose, a
  /// stress test; otherwise such a config is refused when a certifier is built from it.
  bool beyond_mpc_bound = false;

  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled);
    v.Choice("predictor", predictor);
    v.Field("prediction_sigma", prediction_sigma, NonNegative());
    v.Field("prediction_bound", prediction_bound, NonNegative());
    v.Field("measurement_bound_s", measurement_bound_s, NonNegative());
    v.Field("measurement_bound_v", measurement_bound_v, NonNegative());
    v.Choice("pv_noise", pv_noise);
    v.Field("hdv_sigma", hdv_sigma, NonNegative());
    v.Field("hdv_bound", hdv_bound, NonNegative());
    v.Field("beyond_mpc_bound", beyond_mpc_bound);
  }
};

/// Polynomial motor power P = Σ p_ij vⁱ aʲ, W (SPEC §4, paper Table I). Key pIJ is the
/// coefficient of v^I a^J.
struct EnergyConfig {
  double p00 = 110.3, p10 = 422.9, p20 = -0.0279, p30 = 0.3557;
  double p01 = 1213.0, p11 = 2484.0, p21 = 1.374, p31 = 0.0;
  double p02 = 2911.0, p12 = 25.19, p22 = 0.0, p32 = 0.0;

  template <class V>
  void Visit(V& v) {
    v.Field("p00", p00); v.Field("p10", p10); v.Field("p20", p20); v.Field("p30", p30);
    v.Field("p01", p01); v.Field("p11", p11); v.Field("p21", p21); v.Field("p31", p31);
    v.Field("p02", p02); v.Field("p12", p12); v.Field("p22", p22); v.Field("p32", p32);
  }
};

/// Intelligent driver model (SPEC §5, paper Table II); T is per driver.
struct IdmConfig {
  double max_accel = 4.0;        ///< a0, m/s²
  double exponent = 4.0;         ///< δ0
  double desired_speed = 25.0;   ///< v_d, m/s
  double min_gap = 2.0;          ///< s0, m
  double comfortable_decel = 5.0;  ///< b0 (magnitude), m/s²
  double time_headway = 1.2;     ///< T of a driver when none is sampled, s
  double gap_guard = 0.1;        ///< the IDM is evaluated at max(s, gap_guard), m

  template <class V>
  void Visit(V& v) {
    v.Field("max_accel", max_accel, Positive());
    v.Field("exponent", exponent, Positive());
    v.Field("desired_speed", desired_speed, Positive());
    v.Field("min_gap", min_gap, NonNegative());
    v.Field("comfortable_decel", comfortable_decel, Positive());
    v.Field("time_headway", time_headway, Positive());
    v.Field("gap_guard", gap_guard, Positive());
  }
};

/// The population of HDV drivers sampled in training: `count` T values evenly
/// spaced in [min, max] (SPEC §5).
struct DriverPopulationConfig {
  double time_headway_min = 0.5;
  double time_headway_max = 3.0;
  int count = 100;
  /// false: every episode uses idm.time_headway instead of sampling.
  bool sample = true;

  template <class V>
  void Visit(V& v) {
    v.Field("time_headway_min", time_headway_min, Positive());
    v.Field("time_headway_max", time_headway_max, Positive());
    v.Field("count", count, AtLeast(1));
    v.Field("sample", sample);
    v.Check(time_headway_min <= time_headway_max, "time_headway_max",
            "time_headway_max >= time_headway_min");
  }
};

/// Online least-squares estimate T̂ of the HDV's time headway (SPEC §6).
struct EstimatorConfig {
  double initial = 1.0;   ///< T̂0 before data exists, s
  double min = 0.5;       ///< lower bound of T̂, s
  double max = 3.0;       ///< upper bound of T̂, s
  int window = 0;         ///< samples kept (0: the whole episode)
  int min_samples = 3;    ///< samples needed before the first fit

  template <class V>
  void Visit(V& v) {
    v.Field("initial", initial, Positive());
    v.Field("min", min, Positive());
    v.Field("max", max, Positive());
    v.Field("window", window, NonNegative());
    v.Field("min_samples", min_samples, AtLeast(1));
    v.Check(min <= initial && initial <= max, "initial", "min <= initial <= max");
  }
};

/// Reward terms r = r_c + r_h + r_t + r_s (SPEC §7).
struct RewardConfig {
  double alpha_c = 1.0 / 30000.0;  ///< weight of CAV energy, 1/J
  double alpha_h = 1.0 / 30000.0;  ///< weight of (estimated) HDV energy, 1/J
  double alpha_t = 1.0 / 25.0;     ///< weight of the gap when the time gap is large, 1/m
  /// |r_c|, |r_h| per step are clipped to this (paper: 1, i.e. |P| ≤ 60 kW at α = 1/30000,
  /// τ = 0.5 s). A full-throttle burst (P ≈ 190 kW at 20 m/s, 3 m/s²) then costs no more
  /// than a 60 kW one, while braking regains up to +1: trained over fast leaders the policy
  /// learns accelerate/brake cycles that the reward calls cheap and kJ/km does not. A value
  /// above max |α P τ| (e.g. 10) makes r_c, r_h the exact energy.
  double energy_clip = 1.0;
  /// Shape of r_t. "cliff" (the paper, SPEC §7): −α_t s_pc once TG = s_pc / v_c reaches
  /// time_gap_threshold, else 0; a policy then rides just under the threshold, where one more
  /// metre of gap costs α_t s_pc at once (results/eval_pool_s4). "hinge": a penalty on the
  /// excess e = max(0, s_pc − (hinge_standstill_gap + time_gap_threshold v_c)) over a reference
  /// gap (e.g. a human driver's IDM equilibrium s0 + T v), r_t = −α_t e − α_t2 e²: continuous,
  /// so a smoothing buffer costs in proportion to its size. configs/traffic_rmpc_rl.yaml says
  /// why it uses the linear term alone (α_t2 = 0).
  EfficiencyTerm efficiency = EfficiencyTerm::kCliff;
  double time_gap_threshold = 2.5;   ///< TG above which r_t applies (hinge: the reference T), s
  double hinge_standstill_gap = 3.0;  ///< the hinge's reference gap at v_c = 0, m
  double alpha_t2 = 0.0;              ///< the hinge's quadratic weight, 1/(m² step)
  double ttc_threshold = 4.0;        ///< TTC below which r_s applies, s
  double ttc_floor = 0.01;           ///< TTC is clamped to at least this, s
  double collision_penalty = -500.0;  ///< unfiltered RL: reward of a collision step

  template <class V>
  void Visit(V& v) {
    v.Field("alpha_c", alpha_c, NonNegative());
    v.Field("alpha_h", alpha_h, NonNegative());
    v.Field("alpha_t", alpha_t, NonNegative());
    v.Field("energy_clip", energy_clip, Positive());
    v.Choice("efficiency", efficiency);
    v.Field("time_gap_threshold", time_gap_threshold, Positive());
    v.Field("hinge_standstill_gap", hinge_standstill_gap, NonNegative());
    v.Field("alpha_t2", alpha_t2, NonNegative());
    v.Field("ttc_threshold", ttc_threshold, Positive());
    v.Field("ttc_floor", ttc_floor, Positive());
    v.Field("collision_penalty", collision_penalty, AtMost(0.0));
  }
};

/// Seeded synthetic leader: cruise, accelerations, braking and stop-and-go phases.
struct SyntheticLeaderConfig {
  double duration = 200.0;     ///< s
  double initial_speed = 10.0;  ///< m/s
  double max_speed = 20.0;     ///< m/s
  double max_accel = 2.0;      ///< m/s²
  double max_decel = 3.0;      ///< magnitude, m/s²
  double max_jerk = 2.0;       ///< m/s³
  double stop_probability = 0.15;  ///< chance a phase is a stop-and-go

  template <class V>
  void Visit(V& v) {
    v.Field("duration", duration, Positive());
    v.Field("initial_speed", initial_speed, NonNegative());
    v.Field("max_speed", max_speed, Positive());
    v.Field("max_accel", max_accel, Positive());
    v.Field("max_decel", max_decel, Positive());
    v.Field("max_jerk", max_jerk, Positive());
    v.Field("stop_probability", stop_probability, Between(0.0, 1.0));
  }
};

/// Where the PV's speed profiles come from.
struct LeaderConfig {
  /// "synthetic" (embedded, seeded), "ngsim_events", "ngsim_platoons", "drive_cycle",
  /// "recorded" (`file`: a recorded_leaders_LABEL.csv of `ecodrive cosim`), or
  /// "pool": the profiles of every file in `pool_files` plus `pool_synthetic` synthetic
  /// ones, each cut into consecutive pieces of `window_length` s (see LoadLeaderPool).
  LeaderSource source = LeaderSource::kSynthetic;
  /// File, relative to the data directory (empty: the source's standard file).
  /// For drive_cycle, e.g. "drive_cycles/udds.csv".
  std::string file;
  std::vector<int> ids;      ///< events / platoon lanes to use (empty: all)
  double window_start = 0.0;   ///< s into each profile
  double window_length = 0.0;  ///< s (0: to the end)
  int pool_size = 8;         ///< synthetic: number of profiles generated
  /// Concatenate the selected profiles (in `ids` order) into ONE profile before the window
  /// is taken; each junction is made continuous in speed by an offset fading linearly over
  /// `stitch_blend` seconds. How a 150 s leader is built from the short NGSIM events.
  bool stitch = false;
  double stitch_blend = 5.0;  ///< s (the shortest blend; see stitch_accel_bound)
  /// m/s²: a seam blend that would make the leader accelerate or brake harder than this
  /// (where the data itself does not) is lengthened; refused when no blend fits. The
  /// default is the leader bound the certifier assumes (mpc.leader_decel_max).
  double stitch_accel_bound = 4.5;
  /// m/s²: a data row whose speed changes faster than this from the previous row of the
  /// same profile is rejected at load as a spike (file, line). With margin above all real
  /// data: raw NGSIM speeds at 0.1 s reach 16 m/s² (measurement noise, platoons) and 6.1
  /// (event leaders), the EPA cycles 3.9; no road vehicle sustains 30 m/s² (≈ 3 g).
  double accel_limit = 30.0;
  SyntheticLeaderConfig synthetic;
  /// NGSIM events (ngsim_events, and the events file of a pool): only ids the split keeps.
  IdSplit split;
  /// source pool: files relative to the data directory or absolute (the source follows from
  /// the path: drive_cycles/…, ngsim_i80_platoons/…, ngsim_i80_events/…, recorded_leaders…)
  std::vector<std::string> pool_files;
  int pool_synthetic = 0;  ///< source pool: synthetic profiles added (seeded from the run seed)

  template <class V>
  void Visit(V& v) {
    v.Choice("source", source);
    v.Field("file", file);
    v.Field("ids", ids, AtLeast(0));
    v.Field("window_start", window_start, NonNegative());
    v.Field("window_length", window_length, NonNegative());
    v.Field("pool_size", pool_size, AtLeast(1));
    v.Field("stitch", stitch);
    v.Field("stitch_blend", stitch_blend, NonNegative());
    v.Field("stitch_accel_bound", stitch_accel_bound, Positive());
    v.Field("accel_limit", accel_limit, Positive());
    v.Field("synthetic", synthetic);
    v.Field("split", split);
    v.Field("pool_files", pool_files);
    v.Field("pool_synthetic", pool_synthetic, NonNegative());
    v.Check(source != LeaderSource::kRecorded || !file.empty(), "file",
            "a recorded_leaders*.csv file for source 'recorded'");
    v.Check(source != LeaderSource::kPool || window_length > 0.0, "window_length",
            "window_length > 0 for source 'pool'");
    v.Check(source != LeaderSource::kPool || !pool_files.empty() || pool_synthetic > 0, "pool_files",
            "at least one file or pool_synthetic > 0 for source 'pool'");
  }
};

/// The whole world.
struct WorldConfig {
  /// A: PV → HDV (no CAV); B: CAV optimises its own energy; C: CAV + HDV (full MDP).
  WorldScenario scenario = WorldScenario::kC;
  int episode_steps = 300;
  DynamicsConfig dynamics;
  InitialStateConfig initial;
  DisturbanceConfig disturbance;
  EnergyConfig energy;
  IdmConfig idm;
  DriverPopulationConfig drivers;
  EstimatorConfig estimator;
  RewardConfig reward;
  LeaderConfig leader;

  template <class V>
  void Visit(V& v) {
    v.Choice("scenario", scenario);
    v.Field("episode_steps", episode_steps, AtLeast(1));
    v.Field("dynamics", dynamics);
    v.Field("initial", initial);
    v.Field("disturbance", disturbance);
    v.Field("energy", energy);
    v.Field("idm", idm);
    v.Field("drivers", drivers);
    v.Field("estimator", estimator);
    v.Field("reward", reward);
    v.Field("leader", leader);
  }
};

}  // namespace ecodrive
