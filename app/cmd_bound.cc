// `ecodrive bound CONFIG --out DIR`: the clairvoyant bound (issue 24 item 2, lib/bound/README.md)
// behind every leader of an evaluation config: per case (leader × T × d0), the CAV inputs of
// minimum holistic energy with the leader's whole trajectory known and the IDM follower
// noise-free, under X, U, the stop row and the time-gap band; the inputs are then replayed in
// the noise-free world and measured by evaluate's own metrics. Writes config.yaml and cases.csv.
// With --recorded FILE: the CAV-only bound behind the segments of a recorded_leaders_LABEL.csv
// instead (app/bound_recorded.h).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/bound_recorded.h"
#include "app/commands.h"
#include "app/config_options.h"
#include "lib/bound/clairvoyant_bound.h"
#include "lib/bound/world_problem.h"
#include "lib/config/config_loader.h"
#include "lib/core/number_format.h"
#include "lib/evaluate/episode_runner.h"
#include "lib/evaluate/evaluation.h"
#include "lib/evaluate/evaluation_cases.h"
#include "lib/run/atomic_file.h"

namespace ecodrive::app {
namespace {

namespace fs = std::filesystem;

struct BoundCommandOptions {
  ConfigOptions config;
  std::string out;
  double time_gap_max = 2.5;
  double standstill_allowance = 2.0;
  double min_gap_ch = bound::kDefaultMinGapCh;
  double band_start_s = 10.0;
  std::string recorded;  ///< recorded_leaders_LABEL.csv: the CAV-only bound behind its segments
};

// Applies the bound's inputs, step by step (the world adds its stop clamp, inactive here).
class InputReplay : public Controller {
 public:
  explicit InputReplay(std::vector<double> u) : u_(std::move(u)) {}
  std::string Name() const override { return "bound"; }
  ControllerOutput Act(const ControllerInput& input) override {
    ControllerOutput out;
    out.u = u_.at(static_cast<std::size_t>(input.k));
    return out;
  }

 private:
  std::vector<double> u_;
};

void RunBound(const BoundCommandOptions& o) {
  const ExperimentConfig config = o.config.Load();
  if (config.world.scenario == WorldScenario::kA)
    throw std::runtime_error(o.config.path + ": world.scenario is A (no CAV); the bound needs B or C");
  const fs::path out(o.out);
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw std::runtime_error("bound: --out " + o.out + " exists and is not an empty directory (choose a new one)");
  const EvaluationCaseSet cases = BuildEvaluationCases(config, "", &std::cerr);
  std::vector<double> d0s = config.eval.standstill_distances;
  if (d0s.empty()) d0s.push_back(config.world.dynamics.standstill_distance);
  fs::create_directories(out);
  WriteFileAtomically(out / "config.yaml", ToYaml(config));

  std::ostringstream csv;
  csv << "case,case_name,leader,d0_m,time_headway_s,steps,cav_kj_per_km,hdv_kj_per_km,holistic_kj_per_km,"
         "nlp_holistic_kj_per_km,mean_time_gap_s,min_gap_pc_m,min_gap_ch_m,constraint_violations,collisions,"
         "max_time_gap_excess_m,status,iterations,solve_s\n";
  std::cerr << "bound: " << cases.cases.size() << " cases x " << d0s.size() << " d0; gap <= " << o.time_gap_max
            << " s * v_c + (d0 + " << o.standstill_allowance << " m) from t = " << o.band_start_s << " s\n";
  for (const EvaluationCase& ec : cases.cases) {
    for (double d0 : d0s) {
      // The case as `ecodrive evaluate` runs it (run_job in evaluation.cc), without noise.
      ExperimentConfig cfg = config;
      cfg.world.episode_steps = ec.steps;
      cfg.world.dynamics.standstill_distance = d0;
      const double gap_pc0 = std::isnan(ec.gap_pc0) ? config.eval.gap_pc : ec.gap_pc0;
      cfg.world.initial.gap_pc = gap_pc0;
      cfg.world.disturbance.enabled = false;
      EnvResetOptions reset;
      reset.profile_index = ec.profile_index;
      reset.time_headway = ec.time_headway;
      reset.gap_pc = gap_pc0;
      reset.speed_c = ec.speed_c0;
      bound::TimeGapBand band;
      band.time_gap_max = o.time_gap_max;
      band.standstill_gap = d0 + o.standstill_allowance;
      band.start_step = static_cast<int>(std::ceil(o.band_start_s / cfg.world.dynamics.tau - 1e-9));
      bound::BoundProblem problem = bound::ProblemFromWorld(cfg.world, cfg.mpc, cases.pool, reset, ec.seed, band);
      problem.min_gap_ch = o.min_gap_ch;
      const bound::BoundSolution sol = bound::SolveClairvoyantBound(problem);

      WorldOptions wo;
      wo.num_envs = 1;
      wo.seed = ec.seed;
      wo.auto_reset = false;
      VecWorld world(cfg.world, cases.pool, wo);
      InputReplay replay(sol.u);
      EpisodeRunOptions ro;
      ro.reset_options = reset;
      const EpisodeTrace trace = RunEpisode(world, 0, replay, ro);
      CaseMetricContext ctx;
      ctx.config = &cfg;
      ctx.transient_s = config.eval.transient_s;
      const CaseResult r = ComputeCaseMetrics(trace, world.CarFollowingState(0), world.State(0), {}, ctx);
      // The band on x(1..N) of the true run.
      double tg_excess = -std::numeric_limits<double>::infinity();
      const auto band_start = static_cast<std::size_t>(std::max(1, band.start_step));
      for (std::size_t k = band_start; k <= trace.rows.size(); ++k) {
        const PhysicalState s = k < trace.rows.size()
                                    ? PhysicalState{trace.rows[k].s_p, trace.rows[k].v_p, trace.rows[k].s_c,
                                                    trace.rows[k].v_c, trace.rows[k].s_h, trace.rows[k].v_h}
                                    : world.State(0);
        tg_excess = std::max(tg_excess, s.s_p - s.s_c - (o.time_gap_max * s.v_c + band.standstill_gap));
      }
      csv << ec.index << "," << ec.name << "," << ec.leader << "," << FormatNumber(d0, kDataNumber) << ","
          << FormatNumber(ec.time_headway, kDataNumber) << "," << r.steps << ","
          << FormatNumber(r.cav_kj_per_km, kDataNumber) << "," << FormatNumber(r.hdv_kj_per_km, kDataNumber) << ","
          << FormatNumber(r.holistic_kj_per_km, kDataNumber) << ","
          << FormatNumber(sol.objective_kj_per_km, kDataNumber) << "," << FormatNumber(r.mean_time_gap_s, kDataNumber)
          << "," << FormatNumber(r.min_gap_pc, kDataNumber) << "," << FormatNumber(r.min_gap_ch, kDataNumber) << ","
          << r.constraint_violations() << "," << r.collisions << "," << FormatNumber(tg_excess, kDataNumber) << ","
          << sol.status << "," << sol.iterations << "," << FormatNumber(sol.seconds, kDataNumber) << "\n";
      std::cerr << "bound: " << ec.name << " d0 " << d0 << ": " << sol.status << " in " << sol.iterations
                << " iterations, " << sol.seconds << " s; holistic " << r.holistic_kj_per_km << " kJ/km (NLP "
                << sol.objective_kj_per_km << "), mean time gap " << r.mean_time_gap_s << " s\n";
      // Each row as it is done: a long run keeps what it has.
      WriteFileAtomically(out / "cases.csv", csv.str());
    }
  }
  std::cout << "results: " << o.out << "/cases.csv\n";
}

}  // namespace

void RegisterBoundCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "bound",
      "Clairvoyant bound (Ipopt) behind the leaders of an evaluation config: minimum holistic energy over CAV "
      "inputs with the leader known and the IDM follower noise-free, under X, U, the stop row and a time-gap band");
  auto o = std::make_shared<BoundCommandOptions>();
  o->config.AddTo(cmd, true);
  cmd->add_option("--time-gap-max", o->time_gap_max, "band s_pc <= TG v_c + d0 + allowance: TG, s (r_t is 0 below 2.5)")
      ->check(InBounds(Positive()));
  cmd->add_option("--standstill-allowance", o->standstill_allowance,
                  "gap allowed at standstill beyond d0, m (the reward's band is gap <= 0 there, which X forbids)")
      ->check(InBounds(NonNegative()));
  cmd->add_option("--band-start-s", o->band_start_s,
                  "the band holds from this time on, s (the start s_pc(0) = eval.gap_pc may be outside it)")
      ->check(InBounds(NonNegative()));
  cmd->add_option("--min-gap-ch", o->min_gap_ch, "CAV-HDV gap kept >= this, m (above world.idm.gap_guard)")
      ->check(InBounds(Positive()));
  cmd->add_option("--recorded", o->recorded,
                  "a recorded_leaders_LABEL.csv of `ecodrive cosim` (cosim.record_leaders): the CAV-only bound behind "
                  "its segments, band at the recorded CAVs' mean time gap unless --time-gap-max is given")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "new output directory: config.yaml, cases.csv (--recorded: and summary.md)")->required();
  cmd->callback([o, cmd] {
    if (o->recorded.empty()) return RunBound(*o);
    RecordedBoundOptions r;
    r.recorded = o->recorded;
    r.out = o->out;
    r.time_gap_max = cmd->count("--time-gap-max") > 0 ? o->time_gap_max : 0.0;
    r.standstill_allowance = o->standstill_allowance;
    r.band_start_s = o->band_start_s;
    r.min_gap_ch = o->min_gap_ch;
    RunRecordedBound(o->config.Load(), r);
  });
}

}  // namespace ecodrive::app
