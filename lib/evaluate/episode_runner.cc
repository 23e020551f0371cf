#include "lib/evaluate/episode_runner.h"

#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "lib/core/csv_line.h"
#include "lib/core/number_format.h"
#include "lib/loop/closed_loop_step.h"

namespace ecodrive {

EpisodeTrace RunEpisode(VecWorld& world, int env, Controller& controller, const EpisodeRunOptions& options) {
  if (options.reset) world.ResetEnv(env, options.reset_options);
  controller.Reset(world, env);
  EpisodeTrace trace;
  trace.controller = controller.Name();
  trace.extra_columns = controller.ExtraColumns();
  ClosedLoopStep step(options.constraints, world.num_envs());
  std::vector<Controller*> controllers(static_cast<std::size_t>(world.num_envs()), nullptr);
  controllers[static_cast<std::size_t>(env)] = &controller;  // the other envs step with u = 0
  for (;;) {
    const double T_true = world.TrueTimeHeadway(env);  // before the step: the last one auto-resets the env
    step.Step(world, controllers.data(), InactiveLanes::kStepWithZero, nullptr);
    const ControllerInput& in = step.input(env);
    ControllerOutput& out = step.output(env);
    const StepBatch& batch = step.batch();
    const StepInfo& info = batch.info[static_cast<std::size_t>(env)];
    TrajectoryRow row;
    row.k = in.k;
    row.t_s = in.t_s;
    row.s_p = in.state.s_p;
    row.v_p = in.state.v_p;
    row.a_p = info.a_p;
    row.s_c = in.state.s_c;
    row.v_c = in.state.v_c;
    row.u_c = info.u_applied;
    row.s_h = in.state.s_h;
    row.v_h = in.state.v_h;
    row.a_h = info.a_h;
    row.x1 = in.x(0);
    row.x2 = in.x(1);
    row.T_hat = in.T_hat;
    row.T_true = T_true;
    row.P_c_W = info.power_c_W;
    row.P_h_W = info.power_h_W;
    row.reward = info.reward;
    row.r_c = info.terms.r_c;
    row.r_h = info.terms.r_h;
    row.r_t = info.terms.r_t;
    row.r_s = info.terms.r_s;
    row.gap_pc = info.gap_pc;
    row.gap_ch = info.gap_ch;
    row.collision = info.collision;
    row.u_cmd = out.u;
    row.u_rl = out.u_rl;
    row.status = out.status;
    row.preview_beyond_bound = out.preview_beyond_bound;
    row.x_nom1 = out.x_nominal0(0);
    row.x_nom2 = out.x_nominal0(1);
    row.solve_time_s = out.solve_time_s;
    row.extra = std::move(out.extra);
    trace.rows.push_back(std::move(row));
    if (info.done) {
      for (const auto& s : batch.finished)
        if (s.env == env) trace.summary = s;
      break;
    }
  }
  return trace;
}

std::vector<std::string> TrajectoryColumns() {
  return {"k",     "t_s",   "s_p",    "v_p",    "a_p",    "s_c",      "v_c",    "u_c",
          "s_h",   "v_h",   "a_h",    "x1",     "x2",     "T_hat",    "P_c_W",  "P_h_W",
          "T_true", "reward", "r_c",  "r_h",    "r_t",    "r_s",      "gap_pc", "gap_ch",
          "collision", "u_cmd", "u_rl", "status", "x_nom1", "x_nom2", "solve_time_ms"};
}

void WriteTrajectoryCsv(const EpisodeTrace& trace, std::ostream& out) {
  std::vector<std::string> header = TrajectoryColumns();
  header.insert(header.end(), trace.extra_columns.begin(), trace.extra_columns.end());
  out << JoinCsvLine(header);
  auto num = [](double v) { return FormatNumber(v, kDataNumber); };
  for (const auto& r : trace.rows) {
    // clang-format off
    std::vector<std::string> cells = {
        std::to_string(r.k), num(r.t_s),    num(r.s_p),    num(r.v_p),    num(r.a_p),    num(r.s_c),
        num(r.v_c),          num(r.u_c),    num(r.s_h),    num(r.v_h),    num(r.a_h),    num(r.x1),
        num(r.x2),           num(r.T_hat),  num(r.P_c_W),  num(r.P_h_W),  num(r.T_true), num(r.reward),
        num(r.r_c),          num(r.r_h),    num(r.r_t),    num(r.r_s),    num(r.gap_pc), num(r.gap_ch),
        r.collision ? "1" : "0", num(r.u_cmd), num(r.u_rl), StatusText(r.status), num(r.x_nom1), num(r.x_nom2),
        num(1e3 * r.solve_time_s)};
    // clang-format on
    for (double v : r.extra) cells.push_back(num(v));
    out << JoinCsvLine(cells);
  }
}

void WriteTrajectoryCsv(const EpisodeTrace& trace, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  WriteTrajectoryCsv(trace, out);
  out.flush();
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::string FormatEpisodeSummary(const EpisodeSummary& s) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "steps " << s.steps << " (profile id " << s.profile_id << ", HDV T " << s.time_headway << " s, final T_hat "
    << s.final_T_hat << " s, mean |T_hat - T| " << std::setprecision(3) << s.mean_abs_T_error << " s)\n"
    << std::setprecision(2);
  o << "energy: CAV " << s.kj_per_km_c << " kJ/km, HDV " << s.kj_per_km_h << " kJ/km, holistic "
    << s.holistic_kj_per_km << " kJ/km\n";
  o << "distance: CAV " << s.distance_c_m << " m, HDV " << s.distance_h_m << " m\n";
  o << "min gap PV-CAV " << s.min_gap_pc << " m, CAV-HDV " << s.min_gap_ch << " m; collisions PV-CAV "
    << s.collisions << ", CAV-HDV " << s.collisions_ch << (s.ended_by_collision ? " (ended by collision)" : "")
    << "\n";
  o << "return " << std::setprecision(3) << s.return_total << "\n";
  return o.str();
}

}  // namespace ecodrive
