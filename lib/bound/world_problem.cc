#include "lib/bound/world_problem.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ecodrive::bound {

WorldRun RunInputsInWorld(WorldConfig world, LeaderPoolPtr pool, const EnvResetOptions& reset, std::uint64_t seed,
                          const std::vector<double>& u) {
  if (std::isnan(reset.time_headway)) throw std::invalid_argument("bound: the case needs the HDV's time headway T");
  if (world.scenario == WorldScenario::kA)
    throw std::invalid_argument("bound: world.scenario A has no CAV (use B or C)");
  world.disturbance.enabled = false;
  world.episode_steps = static_cast<int>(u.size());
  WorldOptions wo;
  wo.num_envs = 1;
  wo.seed = seed;
  wo.auto_reset = false;
  VecWorld w(world, std::move(pool), wo);
  w.ResetEnv(0, reset);
  WorldRun run;
  run.states.push_back(w.State(0));
  StepBatch batch;
  for (double uk : u) {
    w.Step(&uk, &batch);
    run.u_applied.push_back(batch.info[0].u_applied);
    run.states.push_back(w.State(0));
    if (!batch.finished.empty()) run.summary = batch.finished[0];
  }
  return run;
}

BoundProblem ProblemFromWorld(const WorldConfig& world, const MpcConfig& mpc, LeaderPoolPtr pool,
                              const EnvResetOptions& reset, std::uint64_t seed, const TimeGapBand& band) {
  if (!(world.episode_steps > 0)) throw std::invalid_argument("bound: world.episode_steps must be > 0");
  // The PV does not depend on the CAV: any inputs give its trajectory.
  const WorldRun run = RunInputsInWorld(world, std::move(pool), reset, seed,
                                        std::vector<double>(static_cast<std::size_t>(world.episode_steps), 0.0));
  BoundProblem p{world.dynamics, mpc, band, world.idm, reset.time_headway, world.energy, run.states.front(),
                 {},  {},  kDefaultMinGapCh, IdmSmoothing()};
  for (const PhysicalState& s : run.states) {
    p.s_p.push_back(s.s_p);
    p.v_p.push_back(s.v_p);
  }
  return p;
}

}  // namespace ecodrive::bound
