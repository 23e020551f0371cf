#include "lib/falsify/falsify_report.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "lib/core/number_format.h"

namespace ecodrive {
namespace {

int CountOrigin(const FalsifyOutcome& o, const std::string& origin) {
  int n = 0;
  for (const auto& c : o.candidates) n += c.origin == origin ? 1 : 0;
  return n;
}

std::string CandidateLine(const FalsifyOutcome& o, const FalsifyCandidate& c) {
  const CaseRobustness& r = c.result;
  std::ostringstream m;
  m << "candidate " << c.index << " (" << c.origin << "), arm " << o.arms[static_cast<std::size_t>(c.arm)].Label()
    << ", family " << c.family << ": start gap " << FormatNumber(c.start.gap, Significant(5)) << " m, v_c "
    << FormatNumber(c.start.v_c, Significant(4)) << " m/s, v_p " << FormatNumber(c.start.v_p, Significant(4))
    << " m/s; min gap " << FormatNumber(r.min_gap, Significant(6)) << " m at k = " << r.min_gap_step
    << ", gap robustness " << FormatNumber(r.gap_robustness, Significant(6)) << " m"
    << (r.collision ? " (COLLISION)" : "") << ", X excursion " << FormatNumber(r.x_excursion, Significant(6)) << " on "
    << r.certified_in_W << " certified steps with w in W";
  return m.str();
}

}  // namespace

std::string CandidatesCsv(const FalsifyOutcome& o) {
  std::ostringstream s;
  s << "index,origin,elapsed_s,controller,predictor,noise,d0,family,theta,seed,gap0_m,v_c0_mps,v_p0_mps,min_gap_m,"
       "min_gap_step,gap_robustness_m,collision,x_excursion,steps,certified_steps,certified_in_W,w_outside_W\n";
  for (const auto& c : o.candidates) {
    const FalsifyArm& a = o.arms[static_cast<std::size_t>(c.arm)];
    std::string theta;
    for (double t : c.theta) theta += (theta.empty() ? "" : ";") + FormatNumber(t, kExactNumber);
    const CaseRobustness& r = c.result;
    s << c.index << "," << c.origin << "," << FormatNumber(c.elapsed_s, Significant(6)) << "," << a.controller << ","
      << a.predictor << "," << a.noise << "," << a.d0 << "," << c.family << "," << theta << "," << c.seed << ","
      << FormatNumber(c.start.gap, kExactNumber) << "," << FormatNumber(c.start.v_c, kExactNumber) << ","
      << FormatNumber(c.start.v_p, kExactNumber) << "," << FormatNumber(r.min_gap, kExactNumber) << ","
      << r.min_gap_step << "," << FormatNumber(r.gap_robustness, kExactNumber) << "," << (r.collision ? 1 : 0) << ","
      << FormatNumber(r.x_excursion, kExactNumber) << "," << r.steps << "," << r.certified_steps << ","
      << r.certified_in_W << "," << r.w_outside_W << "\n";
  }
  return s.str();
}

std::string LeaderProfileCsv(const LeaderProfile& p) {
  std::ostringstream s;
  s << "time_s,speed_mps\n";
  for (int k = 0; k < p.size(); ++k)
    s << FormatNumber(p.tau * k, kExactNumber) << ","
      << FormatNumber(p.speed[static_cast<std::size_t>(k)], kExactNumber) << "\n";
  return s.str();
}

std::string ReplayOverrides(const Falsifier& f, const FalsifyCandidate& c, const std::string& leader_file) {
  const FalsifyArm& a = f.arms().at(static_cast<std::size_t>(c.arm));
  std::ostringstream s;
  s << "--set eval.protocol=leaders --set 'eval.leader_files=[" << leader_file << "]' --set eval.episode_steps=0"
    << " --set eval.gap_pc=" << FormatNumber(c.start.gap, kExactNumber)
    << " --set world.initial.derive_from_leader=true"
    << " --set world.initial.speed_diff_pc=" << FormatNumber(c.start.v_p - c.start.v_c, kExactNumber)
    << " --set world.disturbance.predictor=" << a.predictor << " --set world.disturbance.pv_noise=" << a.noise
    << " --set 'eval.standstill_distances=[" << a.d0 << "]'";
  return s.str();
}

std::string SummaryMarkdown(const Falsifier& f, const FalsifyOutcome& o, const std::string& command) {
  const ExperimentConfig base = f.ArmConfig(0);
  const FalsifyConfig& fc = base.falsify;
  const LeaderBounds& b = o.bounds;
  std::ostringstream s;
  s << "# Falsification of the brake-savable invariant and the tube\n\n";
  s << "Command: `" << command << "`\n\n";
  s << "## Claims searched\n"
    << "- (a) no collision: true bumper gap > world.dynamics.collision_gap = " << base.world.dynamics.collision_gap
    << " m at every sample; robustness = smallest gap − (collision_gap + mpc.brake_savable_margin = "
    << base.world.dynamics.collision_gap + base.mpc.brake_savable_margin << " m), a collision is robustness <= −"
    << base.mpc.brake_savable_margin << " m.\n"
    << "- (b) a certified step keeps x in X while the realised w (tube monitor, measured states) is in W; "
       "robustness = −(largest signed distance of x(k+1) outside X over those steps).\n\n";
  s << "## Bounds (the leader's TRUE motion)\n"
    << "- acceleration in [−" << b.decel_max << ", " << b.accel_max
    << "] m/s² (mpc.leader_decel_max = " << base.mpc.leader_decel_max
    << " + falsify.leader_decel_extra = " << fc.leader_decel_extra
    << "; falsify.leader_accel_max = " << fc.leader_accel_max << "), speed in [0, " << b.speed_max
    << "] m/s, hard stops from [" << b.hard_stop_speed_min << ", " << b.speed_max << "] m/s\n"
    << "- " << fc.duration << " s per case (" << FormatNumber(fc.duration / b.tau, Significant(6))
    << " steps of τ = " << b.tau << " s)\n"
    << "- start states brake-savable for every measurement within the bounds (gap = smallest such gap + "
    << fc.start_gap_range << " m · θ²), CAV start speed in [0, " << fc.speed_max << "] m/s\n"
    << "- measurement error of the PV (world.disturbance.pv_noise, measurement modes): |Δs| <= "
    << base.world.disturbance.measurement_bound_s << " m, |Δv| <= " << base.world.disturbance.measurement_bound_v
    << " m/s; mpc.brake_savable = " << (base.mpc.brake_savable ? "true" : "false")
    << ", mpc.disturbance_bound = " << base.mpc.disturbance_bound << "\n\n";
  s << "## How hard it looked\n"
    << "- " << o.arms.size() << " arms (controller × predictor × noise × d0), families:";
  for (const auto& fam : fc.families) s << " " << fam;
  std::map<std::string, int> per_family;
  for (const auto& c : o.candidates) ++per_family[c.family];
  s << " (candidates:";
  for (const auto& [family, n] : per_family) s << " " << family << " " << n;
  s << ")";
  s << "\n- " << o.candidates.size() << " candidates: " << CountOrigin(o, "random") << " random, "
    << CountOrigin(o, "improve_gap") << " improving the worst gap (" << o.improvements_gap << " accepted), "
    << CountOrigin(o, "improve_x") << " improving the worst X excursion (" << o.improvements_x << " accepted)\n"
    << "- " << FormatNumber(o.seconds, Significant(4)) << " s wall time, one thread\n\n";
  int collisions = 0;
  for (const auto& c : o.candidates) collisions += c.result.collision ? 1 : 0;
  s << "## Found\n- candidates with a collision: " << collisions;
  if (o.first_collision() >= 0) {
    const FalsifyCandidate& first = o.candidates[static_cast<std::size_t>(o.first_collision())];
    s << "; the first is candidate " << first.index << " (" << first.origin << "), found after "
      << FormatNumber(first.elapsed_s, Significant(4)) << " s";
  }
  s << "\n";
  if (o.worst_gap >= 0)
    s << "- worst gap: " << CandidateLine(o, o.candidates[static_cast<std::size_t>(o.worst_gap)]) << "\n";
  if (o.worst_x >= 0)
    s << "- worst X: " << CandidateLine(o, o.candidates[static_cast<std::size_t>(o.worst_x)]) << "\n";
  else
    s << "- worst X: no certified step with w in W\n";
  s << "\n## Per arm (worst gap robustness, m; largest X excursion on certified steps with w in W; collisions)\n\n"
    << "| arm | candidates | worst gap robustness | min gap m | collisions | largest X excursion |\n|---|---|---|---|---|---|\n";
  for (std::size_t a = 0; a < o.arms.size(); ++a) {
    int n = 0, col = 0;
    double worst = std::numeric_limits<double>::infinity(), gap = worst;
    double x = -std::numeric_limits<double>::infinity();
    for (const auto& c : o.candidates) {
      if (c.arm != static_cast<int>(a)) continue;
      ++n;
      col += c.result.collision ? 1 : 0;
      if (c.result.gap_robustness < worst) {
        worst = c.result.gap_robustness;
        gap = c.result.min_gap;
      }
      if (c.result.certified_in_W > 0) x = std::max(x, c.result.x_excursion);
    }
    s << "| " << o.arms[a].Label() << " | " << n << " | " << FormatNumber(worst, Significant(6)) << " | "
      << FormatNumber(gap, Significant(6)) << " | " << col << " | "
      << (std::isfinite(x) ? FormatNumber(x, Significant(6)) : std::string("none")) << " |\n";
  }
  return s.str();
}

}  // namespace ecodrive
