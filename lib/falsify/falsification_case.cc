#include "lib/falsify/falsification_case.h"

#include <algorithm>
#include <limits>
#include <vector>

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
  const double tau = world.model().tau;
  const int horizon = controller.PredictionHorizon();
  std::vector<double> obs(static_cast<std::size_t>(world.observation_dim()));
  std::vector<double> prediction(static_cast<std::size_t>(std::max(horizon, 1)));
  TubeMonitor monitor(mpc.sets());
  StepBatch batch;
  CaseRobustness r;
  r.min_gap = start.gap;
  r.x_excursion = -std::numeric_limits<double>::infinity();
  for (bool done = false; !done;) {
    ControllerInput in;
    in.world = &world;
    in.env = 0;
    in.k = world.EpisodeStep(0);
    in.t_s = tau * in.k;
    world.Observation(0, obs.data());
    in.observation = obs.data();
    in.observation_dim = world.observation_dim();
    in.x = world.CarFollowingState(0);
    if (horizon > 0) {
      world.PredictLeaderAcceleration(0, horizon, prediction.data());
      in.a_p_prediction = prediction.data();
      in.horizon = horizon;
    }
    in.state = world.State(0);
    in.T_hat = world.EstimatedTimeHeadway(0);
    const ControllerOutput out = controller.Act(in);
    world.Step(&out.u, &batch);
    const StepInfo& info = batch.info[0];
    ++r.steps;
    if (info.gap_pc < r.min_gap) {
      r.min_gap = info.gap_pc;
      r.min_gap_step = info.k + 1;
    }
    r.collision = r.collision || info.gap_pc <= collision_gap;
    // As the certification stage monitors it: the certified input, the ā_p(0|k) the QP used.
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
