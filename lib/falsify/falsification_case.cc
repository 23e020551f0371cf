#include "lib/falsify/falsification_case.h"

#include <algorithm>
#include <limits>

#include "lib/loop/closed_loop_step.h"
#include "lib/safety/tube_monitor.h"
#include "lib/world/vec_world.h"

namespace ecodrive {

double DistanceOutsideStateSet(const MpcConfig& c, const Eigen::Vector2d& x) {
  double d = std::max(c.x1_min - x(0), c.x2_min - x(1));
  if (c.x2_max_hard) d = std::max(d, x(1) - c.x2_max);
  return d;
}

CaseRobustness RunFalsificationCase(const ExperimentConfig& config, const LeaderProfile& profile,
                                    const StartState& start, Controller& controller, const TubeMpc& mpc,
                                    std::uint64_t seed) {
  auto pool = std::make_shared<LeaderPool>();
  pool->profiles.push_back(profile);
  WorldOptions options;
  options.num_envs = 1;
  options.seed = seed;
  options.auto_reset = false;
  VecWorld world(config.world, pool, options);
  EnvResetOptions reset;
  reset.profile_index = 0;
  reset.gap_pc = start.gap;
  reset.speed_c = start.v_c;
  reset.time_headway = config.world.idm.time_headway;
  world.ResetEnv(0, reset);
  controller.Reset(world, 0);

  const double collision_gap = config.world.dynamics.collision_gap;
  // The one closed-loop step, acting by the controller (a certified one certifies itself);
  // the tube monitor here is the falsifier's own: w against the certified input and the
  // ā_p(0|k) its QP used, on the measured states, as the certification stage monitors it.
  ClosedLoopStep step(config.mpc, 1);
  Controller* const controllers[] = {&controller};
  TubeMonitor monitor(mpc.sets());
  CaseRobustness r;
  r.min_gap = start.gap;
  r.x_excursion = -std::numeric_limits<double>::infinity();
  for (bool done = false; !done;) {
    step.Step(world, controllers, InactiveLanes::kStepWithZero, nullptr);
    const ControllerOutput& out = step.output(0);
    const StepInfo& info = step.batch().info[0];
    ++r.steps;
    if (info.gap_pc < r.min_gap) {
      r.min_gap = info.gap_pc;
      r.min_gap_step = info.k + 1;
    }
    r.collision = r.collision || info.gap_pc <= collision_gap;
    const bool w_in_W = monitor.Record(info.x_before, out.u, out.a_p0_model, info.x_after).inside;
    r.w_outside_W += w_in_W ? 0 : 1;
    if (out.status == CertificationStatus::kCertified) {
      ++r.certified_steps;
      if (w_in_W) {
        ++r.certified_in_W;
        r.x_excursion = std::max(r.x_excursion, DistanceOutsideStateSet(mpc.config(), info.x_after));
      }
    }
    done = info.done;
  }
  r.gap_robustness = r.min_gap - (collision_gap + mpc.config().brake_savable_margin);
  return r;
}

}  // namespace ecodrive
