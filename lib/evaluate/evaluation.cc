#include "lib/evaluate/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "lib/config/config_loader.h"
#include "lib/control/constraint_check.h"
#include "lib/control/controller_registry.h"
#include "lib/core/csv_line.h"
#include "lib/core/number_format.h"
#include "lib/distributed/communicator.h"
#include "lib/distributed/work_on_demand.h"
#include "lib/evaluate/case_result_bytes.h"
#include "lib/evaluate/steady_state_energy.h"
#include "lib/loop/step_tally.h"
#include "lib/run/atomic_file.h"
#include "lib/run/progress_reporter.h"
#include "lib/safety/tube_monitor.h"
#include "lib/safety/tube_mpc.h"
#include "lib/safety/tube_sets.h"
#include "lib/safety/tube_sets_json.h"
#include "lib/world/energy.h"

namespace ecodrive {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Passes everything to the wrapped controller and records ā_p(0|k) of every step (asking
/// for a one-step prediction if the controller needs none, for the tube monitor).
class PredictionRecorder : public Controller {
 public:
  explicit PredictionRecorder(Controller& inner) : inner_(inner) {}
  std::string Name() const override { return inner_.Name(); }
  int PredictionHorizon() const override { return std::max(1, inner_.PredictionHorizon()); }
  std::vector<std::string> ExtraColumns() const override { return inner_.ExtraColumns(); }
  void Reset(const VecWorld& world, int env) override {
    ap0_.clear();
    inner_.Reset(world, env);
  }
  ControllerOutput Act(const ControllerInput& input) override {
    ap0_.push_back(input.horizon > 0 && input.a_p_prediction ? input.a_p_prediction[0] : kNaN);
    ControllerOutput out;
    if (inner_.PredictionHorizon() == 0) {
      ControllerInput in = input;
      in.a_p_prediction = nullptr;
      in.horizon = 0;
      out = inner_.Act(in);
    } else {
      out = inner_.Act(input);
    }
    // A tube MPC's own ā_p(0|k) (preview memory, standstill-aware) is what its w is about.
    if (std::isfinite(out.a_p0_model)) ap0_.back() = out.a_p0_model;
    return out;
  }
  const std::vector<double>& ap0() const { return ap0_; }

 private:
  Controller& inner_;
  std::vector<double> ap0_;
};

struct Job {
  int case_pos;
  int controller;
  int d0;
};

std::string SafeName(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return s;
}

}  // namespace

std::vector<ControllerSpec> ParseControllerSpecs(const ExperimentConfig& config,
                                                 const std::vector<std::string>& policies) {
  std::vector<std::string> all = config.eval.policies;
  all.insert(all.end(), policies.begin(), policies.end());
  return ParseControllerSpecs(config.eval.controllers, all, {"eval.controllers", "eval.policies / --policy", true}, config);
}

std::vector<std::string> CaseResult::Columns() {
  return {"case",
          "case_name",
          "leader",
          "controller",
          "scenario",
          "d0_m",
          "event_id",
          "time_headway_s",
          "steps",
          "seed",
          "cav_kj_per_km",
          "hdv_kj_per_km",
          "holistic_kj_per_km",
          "cav_kj_per_km_steady",
          "hdv_kj_per_km_steady",
          "holistic_kj_per_km_steady",
          "min_gap_pc_m",
          "min_gap_ch_m",
          "min_ttc_s",
          "constraint_violations",
          "state_violations",
          "input_violations",
          "collisions",
          "collisions_ch",
          "fallbacks",
          "fallbacks_shifted_plan",
          "fallbacks_backup_brake",
          "fallbacks_linear_feedback",
          "fallbacks_invalid_input",
          "tube_flags",
          "max_w_excess",
          "mean_abs_rl_correction",
          "p95_abs_rl_correction",
          "frac_rl_correction_above_0.1",
          "mean_abs_T_error_s",
          "final_T_hat_s",
          "recorded_follower_kj_per_km",
          "recorded_follower_kj_per_km_steady",
          "violations_certified_in_W",
          "preview_flags",
          "prediction_error_flags",
          "mean_time_gap_s",
          "max_speed_c_mps",
          "time_above_speed_limit_s",
          "cav_kj_per_km_steady_kinetic_neutral",
          "hdv_kj_per_km_steady_kinetic_neutral",
          "holistic_kj_per_km_steady_kinetic_neutral",
          "recorded_follower_kj_per_km_steady_kinetic_neutral"};
}

std::vector<std::string> CaseResult::Values() const {
  return {std::to_string(case_index),
          case_name,
          leader,
          controller,
          ChoiceText(scenario),
          FormatNumber(d0, kDataNumber),
          std::to_string(event_id),
          FormatNumber(time_headway, kDataNumber),
          std::to_string(steps),
          std::to_string(seed),
          FormatNumber(cav_kj_per_km, kDataNumber),
          FormatNumber(hdv_kj_per_km, kDataNumber),
          FormatNumber(holistic_kj_per_km, kDataNumber),
          FormatNumber(cav_kj_per_km_steady, kDataNumber),
          FormatNumber(hdv_kj_per_km_steady, kDataNumber),
          FormatNumber(holistic_kj_per_km_steady, kDataNumber),
          FormatNumber(min_gap_pc, kDataNumber),
          FormatNumber(min_gap_ch, kDataNumber),
          FormatNumber(min_ttc, kDataNumber),
          std::to_string(constraint_violations()),
          std::to_string(state_violations),
          std::to_string(input_violations),
          std::to_string(collisions),
          std::to_string(collisions_ch),
          std::to_string(fallbacks),
          std::to_string(fallbacks_shifted_plan),
          std::to_string(fallbacks_backup_brake),
          std::to_string(fallbacks_linear_feedback),
          std::to_string(fallbacks_invalid_input),
          std::to_string(tube_flags),
          FormatNumber(max_w_excess, kDataNumber),
          FormatNumber(mean_abs_rl_correction, kDataNumber),
          FormatNumber(p95_abs_rl_correction, kDataNumber),
          FormatNumber(frac_rl_correction_above, kDataNumber),
          FormatNumber(mean_abs_T_error, kDataNumber),
          FormatNumber(final_T_hat, kDataNumber),
          FormatNumber(recorded_follower_kj_per_km, kDataNumber),
          FormatNumber(recorded_follower_kj_per_km_steady, kDataNumber),
          std::to_string(violations_certified_in_W),
          std::to_string(preview_flags),
          std::to_string(prediction_error_flags),
          FormatNumber(mean_time_gap_s, kDataNumber),
          FormatNumber(max_speed_c, kDataNumber),
          FormatNumber(time_above_speed_limit_s, kDataNumber),
          FormatNumber(cav_kj_per_km_steady_kinetic_neutral, kDataNumber),
          FormatNumber(hdv_kj_per_km_steady_kinetic_neutral, kDataNumber),
          FormatNumber(holistic_kj_per_km_steady_kinetic_neutral, kDataNumber),
          FormatNumber(recorded_follower_kj_per_km_steady_kinetic_neutral, kDataNumber)};
}

CaseResult ComputeCaseMetrics(const EpisodeTrace& trace, const Eigen::Vector2d& x_final,
                              const PhysicalState& final_state, const std::vector<double>& ap0,
                              const CaseMetricContext& ctx) {
  const ExperimentConfig& cfg = *ctx.config;
  const bool no_cav = cfg.world.scenario == WorldScenario::kA;
  const double tau = cfg.world.dynamics.tau;
  const EpisodeSummary& s = trace.summary;
  const auto& rows = trace.rows;
  const int n = static_cast<int>(rows.size());
  CaseResult r;
  r.scenario = cfg.world.scenario;
  r.d0 = cfg.world.dynamics.standstill_distance;
  r.steps = n;
  r.cav_kj_per_km = no_cav ? kNaN : s.kj_per_km_c;
  r.hdv_kj_per_km = s.kj_per_km_h;
  r.holistic_kj_per_km = s.holistic_kj_per_km;
  // Gaps at k = 0..N from the positions (A: PV–HDV); collisions count k = 1..N.
  const double collision_gap = cfg.world.dynamics.collision_gap;
  r.min_gap_pc = std::numeric_limits<double>::infinity();
  r.min_gap_ch = no_cav ? kNaN : std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) {
    const PhysicalState st = k < n ? PhysicalState{rows[k].s_p, rows[k].v_p, rows[k].s_c, rows[k].v_c, rows[k].s_h,
                                                   rows[k].v_h}
                                   : final_state;
    const double gap_pc = no_cav ? st.s_p - st.s_h : st.s_p - st.s_c;
    r.min_gap_pc = std::min(r.min_gap_pc, gap_pc);
    if (k > 0 && gap_pc <= collision_gap) ++r.collisions;
    if (!no_cav) {
      const double gap_ch = st.s_c - st.s_h;
      r.min_gap_ch = std::min(r.min_gap_ch, gap_ch);
      if (k > 0 && gap_ch <= collision_gap) ++r.collisions_ch;
    }
  }
  r.mean_abs_T_error = s.mean_abs_T_error;
  r.final_T_hat = s.final_T_hat;

  // Energy without the initial transient: steps k ≥ k0, distance from the position at k0.
  const int k0 = FirstSteadyStep(ctx.transient_s, tau);
  r.cav_kj_per_km_steady = r.hdv_kj_per_km_steady = r.holistic_kj_per_km_steady = kNaN;
  r.cav_kj_per_km_steady_kinetic_neutral = r.hdv_kj_per_km_steady_kinetic_neutral =
      r.holistic_kj_per_km_steady_kinetic_neutral = kNaN;
  if (k0 < n) {
    double e_c = 0.0, e_h = 0.0;
    for (int k = k0; k < n; ++k) {
      e_c += rows[k].P_c_W * tau;
      e_h += rows[k].P_h_W * tau;
    }
    const EnergyModel energy(cfg.world.energy);
    auto kinetic_change = [&](double v_start, double v_end) { return energy.KineticEnergy(v_end) - energy.KineticEnergy(v_start); };
    const double d_h = s.distance_h_m - (rows[k0].s_h - rows[0].s_h);
    r.hdv_kj_per_km_steady = d_h > 0.0 ? e_h / d_h : kNaN;
    r.hdv_kj_per_km_steady_kinetic_neutral =
        d_h > 0.0 ? (e_h - kinetic_change(rows[k0].v_h, final_state.v_h)) / d_h : kNaN;
    if (no_cav) {
      r.holistic_kj_per_km_steady = r.hdv_kj_per_km_steady;
      r.holistic_kj_per_km_steady_kinetic_neutral = r.hdv_kj_per_km_steady_kinetic_neutral;
    } else {
      const double d_c = s.distance_c_m - (rows[k0].s_c - rows[0].s_c);
      r.cav_kj_per_km_steady = d_c > 0.0 ? e_c / d_c : kNaN;
      r.holistic_kj_per_km_steady = r.cav_kj_per_km_steady + r.hdv_kj_per_km_steady;
      r.cav_kj_per_km_steady_kinetic_neutral =
          d_c > 0.0 ? (e_c - kinetic_change(rows[k0].v_c, final_state.v_c)) / d_c : kNaN;
      r.holistic_kj_per_km_steady_kinetic_neutral =
          r.cav_kj_per_km_steady_kinetic_neutral + r.hdv_kj_per_km_steady_kinetic_neutral;
    }
  }

  // Constraint violations of x(1..N) and of the applied input; TTC; decisions.
  std::unique_ptr<TubeMonitor> monitor;
  if (ctx.sets && !no_cav) monitor = std::make_unique<TubeMonitor>(*ctx.sets);
  r.min_ttc = std::numeric_limits<double>::infinity();
  r.max_w_excess = monitor ? -std::numeric_limits<double>::infinity() : kNaN;
  double t_sum = 0.0, t_max = 0.0;
  double time_gap_sum = 0.0;
  int time_gap_steps = 0;
  const double speed_limit = cfg.mpc.speed_limit;
  const double prediction_bound = cfg.world.disturbance.prediction_bound;
  StepTally tally;
  tally.corrections.reserve(rows.size());
  for (int k = 0; k < n; ++k) {
    const TrajectoryRow& row = rows[k];
    const Eigen::Vector2d x_next =
        k + 1 < n ? Eigen::Vector2d(rows[k + 1].x1, rows[k + 1].x2) : x_final;
    StepRecord step;
    step.u_L = row.u_rl;
    step.u_s = row.u_cmd;
    step.status = row.status;
    step.preview_beyond_bound = row.preview_beyond_bound;
    step.x_in_X = InStateSet(cfg.mpc, Eigen::Vector2d(row.x1, row.x2));
    step.x_next_in_X = InStateSet(cfg.mpc, x_next);
    step.u_applied_in_U = no_cav || !std::isfinite(row.u_c) || InInputSet(cfg.mpc, row.u_c);
    // The vehicle behind the PV (A: the HDV): its gap, speed and closing speed.
    const double gap = no_cav ? row.s_p - row.s_h : row.s_p - row.s_c;
    const double v_own = no_cav ? row.v_h : row.v_c;
    const double closing = v_own - row.v_p;
    r.max_speed_c = std::max(r.max_speed_c, v_own);
    if (speed_limit > 0.0 && v_own > speed_limit) r.time_above_speed_limit_s += tau;
    if (v_own >= 1.0) {
      time_gap_sum += gap / v_own;
      ++time_gap_steps;
    }
    if (gap <= 0.0) r.min_ttc = 0.0;
    else if (closing > 1e-9) r.min_ttc = std::min(r.min_ttc, gap / closing);
    t_sum += 1e3 * row.solve_time_s;
    t_max = std::max(t_max, 1e3 * row.solve_time_s);
    if (monitor) {
      const double ap = k < static_cast<int>(ap0.size()) && std::isfinite(ap0[k]) ? ap0[k] : row.a_p;
      const TubeMonitorStep st = monitor->Record(Eigen::Vector2d(row.x1, row.x2), row.u_c, ap, x_next);
      step.w_in_W = st.inside;
      step.prediction_error = std::abs(ap - row.a_p) > prediction_bound;
      r.max_w_excess = std::max(r.max_w_excess, st.excess);
    }
    tally.Add(step);
  }
  r.state_violations = tally.state_violations;
  r.input_violations = tally.input_violations;
  r.fallbacks = tally.fallbacks;
  r.fallbacks_shifted_plan = tally.fallbacks_shifted_plan;
  r.fallbacks_backup_brake = tally.fallbacks_backup_brake;
  r.fallbacks_linear_feedback = tally.fallbacks_linear_feedback;
  r.fallbacks_invalid_input = tally.fallbacks_invalid_input;
  r.tube_flags = tally.tube_flags;
  r.violations_certified_in_W = tally.violations_certified_in_W;
  r.preview_flags = tally.preview_flags;
  r.prediction_error_flags = tally.prediction_error_flags;
  r.mean_time_gap_s = time_gap_steps > 0 ? time_gap_sum / time_gap_steps : kNaN;
  r.decision_ms_mean = n > 0 ? t_sum / n : 0.0;
  r.decision_ms_max = t_max;
  const InterventionStats iv = tally.Interventions();
  r.mean_abs_rl_correction = iv.mean;
  r.p95_abs_rl_correction = iv.p95;
  r.frac_rl_correction_above = iv.frac_above;
  return r;
}

void WriteCasesCsv(const std::vector<CaseResult>& rows, const std::string& path) {
  std::ostringstream o;
  o << JoinCsvLine(CaseResult::Columns());
  for (const auto& r : rows) o << JoinCsvLine(r.Values());
  WriteFileAtomically(path, o.str());
}

void WriteTimingCsv(const EvaluationResult& result, const std::string& path) {
  std::ostringstream o;
  o << "case,controller,d0_m,rank,cert_ms_mean,cert_ms_max\n";
  for (std::size_t i = 0; i < result.rows.size(); ++i) {
    const CaseResult& r = result.rows[i];
    o << r.case_index << "," << r.controller << "," << FormatNumber(r.d0, kDataNumber) << ","
      << (i < result.row_ranks.size() ? result.row_ranks[i] : 0) << "," << FormatNumber(r.decision_ms_mean, kDataNumber)
      << "," << FormatNumber(r.decision_ms_max, kDataNumber) << "\n";
  }
  WriteFileAtomically(path, o.str());
}

std::vector<std::size_t> LongestJobsFirst(const std::vector<int>& job_steps) {
  std::vector<std::size_t> order(job_steps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return job_steps[a] > job_steps[b]; });
  return order;
}

EvaluationResult RunEvaluation(const ExperimentConfig& config, const EvaluationOptions& options) {
  namespace fs = std::filesystem;
  if (options.out_dir.empty()) throw std::invalid_argument("evaluate: no output directory");
  distributed::SingleProcessCommunicator single;
  distributed::Communicator& comm = options.communicator ? *options.communicator : single;
  const bool root = comm.is_root();
  std::ostream* log = root ? options.log : nullptr;
  EvaluationResult result;
  result.ranks = comm.size();
  // Bad controllers, policies (missing, non-finite) or noise beyond W fail before anything
  // is written; bad data below remove the output directory again if this call created it.
  result.controllers = ParseControllerSpecs(config, options.policies);
  CheckPolicyFiles(result.controllers);
  const bool created_out_dir = !fs::exists(options.out_dir);
  fs::create_directories(options.out_dir);
  if (root) WriteFileAtomically(fs::path(options.out_dir) / "config.yaml", ToYaml(config));

  // Sets of the tube monitor (they depend on the MPC config and τ, h only, not on d0),
  // computed before the calibration: the other ranks compute them while rank 0 calibrates,
  // so they join the work sooner.
  std::shared_ptr<const TubeSets> sets;
  if (std::any_of(result.controllers.begin(), result.controllers.end(),
                  [](const ControllerSpec& s) { return s.scenario != WorldScenario::kA; }))
    sets = std::make_shared<const TubeSets>(ComputeTubeSets(config.mpc, config.world.dynamics));

  const auto t_cal = std::chrono::steady_clock::now();
  try {
    // With a calibration cache in DIR, rank 0 reads it (calibrating again if it is stale)
    // and the other ranks then read it (exact digits). Without one, every rank calibrates at
    // once (the same deterministic fit) rather than wait for rank 0's; only rank 0 writes it.
    const bool cached =
        comm.Broadcast(root && fs::exists(fs::path(options.out_dir) / "calibration.csv") ? "1" : "0") == "1";
    if (root) result.cases = BuildEvaluationCases(config, options.out_dir, log);
    else if (!cached) result.cases = BuildEvaluationCases(config, "", nullptr);
    if (cached) {
      comm.Barrier();
      if (!root) result.cases = BuildEvaluationCases(config, options.out_dir, nullptr);
    }
  } catch (...) {
    std::error_code ec;
    if (root && created_out_dir) fs::remove_all(options.out_dir, ec);
    throw;
  }
  result.calibration_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cal).count();
  result.standstill_distances = config.eval.standstill_distances;
  if (result.standstill_distances.empty()) {
    result.standstill_distances.push_back(config.world.dynamics.standstill_distance);
  } else if (log && result.standstill_distances != std::vector<double>{config.world.dynamics.standstill_distance}) {
    // Not silent: a --set world.dynamics.standstill_distance is overridden by the list.
    *log << "evaluate: d0 from eval.standstill_distances [";
    for (std::size_t i = 0; i < result.standstill_distances.size(); ++i) *log << (i ? ", " : "") << result.standstill_distances[i];
    *log << "] m; world.dynamics.standstill_distance = " << config.world.dynamics.standstill_distance
         << " m is not used (set eval.standstill_distances=[] to use it)\n";
  }

  const auto& cases = result.cases.cases;
  const auto& specs = result.controllers;
  const auto& d0s = result.standstill_distances;

  if (sets) {
    std::ostringstream json;
    WriteTubeSetsJson(*sets, config.mpc.mrpi_epsilon, json);
    if (root) WriteFileAtomically(fs::path(options.out_dir) / "tube_sets.json", json.str());
  }

  // Cases whose trajectories are written: the nearest to each requested T.
  std::vector<std::uint8_t> record(cases.size(), 0);
  if (options.write_trajectories) {
    for (double T : config.eval.trajectory_time_headways) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < cases.size(); ++i)
        if (std::abs(cases[i].time_headway - T) < std::abs(cases[best].time_headway - T)) best = i;
      record[best] = 1;
    }
    fs::create_directories(fs::path(options.out_dir) / "trajectories");
  }

  std::vector<Job> jobs;
  for (int c = 0; c < static_cast<int>(cases.size()); ++c)
    for (int j = 0; j < static_cast<int>(specs.size()); ++j)
      for (int d = 0; d < static_cast<int>(d0s.size()); ++d) jobs.push_back({c, j, d});
  result.rows.resize(jobs.size());
  // An episode's cost grows with its length (the controllers' costs differ too, but by the
  // same factor in every case): longest first, so the last jobs handed out are short ones.
  std::vector<int> job_steps;
  for (const Job& job : jobs) job_steps.push_back(cases[static_cast<std::size_t>(job.case_pos)].steps);
  const std::vector<std::size_t> order = LongestJobsFirst(job_steps);

  const int threads = std::max(1, std::min<int>(config.eval.threads, static_cast<int>(std::max<std::size_t>(1, jobs.size()))));
  result.threads = threads;
  if (log)
    *log << "evaluate: " << cases.size() << " cases x " << specs.size() << " controllers x " << d0s.size()
         << " d0 = " << jobs.size() << " episodes on " << comm.size() << " rank(s) x " << threads
         << " threads (protocol " << result.cases.protocol << "; leader: " << result.cases.leader_description << ")\n";

  std::unique_ptr<ProgressReporter> progress;  // on rank 0, counting every rank's episodes
  if (options.progress && root)
    progress = std::make_unique<ProgressReporter>(static_cast<std::int64_t>(jobs.size()), *options.progress,
                                                  options.live_progress, 10.0,
                                                  ProgressUnits{"evaluation", "episodes", "steps"});
  std::int64_t done = 0, steps = 0;
  auto on_progress = [&](std::int64_t d, std::int64_t s) {
    done = d;
    steps = s;
    if (progress) progress->Update(d, s, "");
  };

  // Controllers of each worker thread, built on first use per (controller, d0); the tube
  // MPC models (immutable; they differ only by d0 here) are shared by every thread and
  // controller of this process.
  std::vector<std::map<std::pair<int, int>, std::unique_ptr<Controller>>> controllers(static_cast<std::size_t>(threads));
  std::mutex tube_mpc_mutex;
  std::map<int, std::shared_ptr<const TubeMpc>> tube_mpc_of_d0;
  auto shared_tube_mpc = [&](int d0, const ExperimentConfig& cfg) {
    std::lock_guard<std::mutex> lock(tube_mpc_mutex);
    auto& mpc = tube_mpc_of_d0[d0];
    if (!mpc) mpc = std::make_shared<const TubeMpc>(cfg.mpc, cfg.world.dynamics);
    return mpc;
  };
  auto run_job = [&](std::size_t i, int worker) -> std::int64_t {
    const Job& job = jobs[i];
    const EvaluationCase& ec = cases[static_cast<std::size_t>(job.case_pos)];
    const ControllerSpec& spec = specs[static_cast<std::size_t>(job.controller)];
    ExperimentConfig cfg = config;
    cfg.world.scenario = spec.scenario.value();  // evaluation specs always carry one
    cfg.world.episode_steps = ec.steps;
    cfg.world.dynamics.standstill_distance = d0s[static_cast<std::size_t>(job.d0)];
    const double gap_pc0 = std::isnan(ec.gap_pc0) ? config.eval.gap_pc : ec.gap_pc0;
    cfg.world.initial.gap_pc = gap_pc0;
    cfg.mpc.threads = 1;  // parallelism is over cases
    auto& ctrl = controllers[static_cast<std::size_t>(worker)][{job.controller, job.d0}];
    if (!ctrl) {
      ControllerOptions co;
      co.policy_path = spec.policy;
      if (FindController(spec.factory).certified) co.tube_mpc = shared_tube_mpc(job.d0, cfg);
      ctrl = MakeController(spec.factory, cfg, co);
    }
    WorldOptions wo;
    wo.num_envs = 1;
    wo.seed = ec.seed;
    wo.auto_reset = false;
    VecWorld world(cfg.world, result.cases.pool, wo);
    EpisodeRunOptions ro;
    ro.reset_options.profile_index = ec.profile_index;
    ro.reset_options.time_headway = ec.time_headway;
    ro.reset_options.gap_pc = gap_pc0;
    ro.reset_options.speed_c = ec.speed_c0;
    ro.constraints = cfg.mpc;
    PredictionRecorder recorder(*ctrl);
    EpisodeTrace trace = RunEpisode(world, 0, recorder, ro);
    CaseMetricContext ctx;
    ctx.config = &cfg;
    ctx.sets = sets.get();
    ctx.transient_s = config.eval.transient_s;
    CaseResult row = ComputeCaseMetrics(trace, world.CarFollowingState(0), world.State(0), recorder.ap0(), ctx);
    row.case_index = ec.index;
    row.case_name = ec.name;
    row.leader = ec.leader;
    row.controller = spec.label;
    row.event_id = ec.event_id;
    row.time_headway = ec.time_headway;
    row.seed = ec.seed;
    row.recorded_follower_kj_per_km = ec.recorded_follower_kj_per_km;
    row.recorded_follower_kj_per_km_steady = ec.recorded_follower_kj_per_km_steady;
    row.recorded_follower_kj_per_km_steady_kinetic_neutral = ec.recorded_follower_kj_per_km_steady_kinetic_neutral;
    if (record[static_cast<std::size_t>(job.case_pos)]) {
      std::ostringstream name;
      name << SafeName(ec.name) << "__" << SafeName(spec.label);
      if (d0s.size() > 1) name << "__d0_" << d0s[static_cast<std::size_t>(job.d0)];
      WriteTrajectoryCsv(trace, (fs::path(options.out_dir) / "trajectories" / (name.str() + ".csv")).string());
    }
    const std::int64_t n = row.steps;
    result.rows[i] = std::move(row);
    return n;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();  // CPU time of this process (all its threads)
  // Jobs are handed out on demand (rank 0 coordinates): a rank whose jobs run slower gets fewer.
  const distributed::OnDemandShare share = distributed::RunOnDemand(comm, order, threads, run_job, on_progress);
  if (progress) progress->Finish(done, steps, "done");

  // Gather every rank's rows (exact bytes) into job order on every rank.
  std::vector<std::pair<std::size_t, CaseResult>> own;
  own.reserve(share.items.size());
  for (std::size_t i : share.items) own.emplace_back(i, std::move(result.rows[i]));
  const std::string own_bytes = CaseResultsToBytes(own);
  const double work_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  comm.Barrier();  // ranks done early wait idle here, not spinning inside the gather
  const std::vector<std::string> shards = comm.AllGather(own_bytes);
  for (const std::string& t :
       comm.AllGather(FormatNumber(work_s, kDataNumber) + " " + FormatNumber(cpu_s, kDataNumber) + " " +
                      FormatNumber(share.busy_s, kDataNumber) + " " + std::to_string(share.items.size()))) {
    std::istringstream in(t);
    double w = 0.0, c = 0.0, b = 0.0;
    std::size_t n = 0;
    in >> w >> c >> b >> n;
    result.rank_work_s.push_back(w);
    result.rank_cpu_s.push_back(c);
    result.rank_busy_s.push_back(b);
    result.rank_jobs.push_back(n);
  }
  result.row_ranks.assign(jobs.size(), -1);
  for (int r = 0; r < static_cast<int>(shards.size()); ++r)
    for (auto& [i, row] : CaseResultsFromBytes(shards[static_cast<std::size_t>(r)])) {
      if (i >= jobs.size() || result.row_ranks[i] != -1)
        throw std::runtime_error("evaluate: rank " + std::to_string(r) + " sent row " + std::to_string(i) +
                                 ", which no rank or another rank too ran");
      result.steps += row.steps;
      result.rows[i] = std::move(row);
      result.row_ranks[i] = r;
    }
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (result.row_ranks[i] < 0) throw std::runtime_error("evaluate: no rank sent row " + std::to_string(i));
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (root) {
    WriteCasesCsv(result.rows, (fs::path(options.out_dir) / "cases.csv").string());
    WriteTimingCsv(result, (fs::path(options.out_dir) / "timing.csv").string());
  }
  return result;
}

}  // namespace ecodrive
