#pragma once
/// @file The bound behind the project's own world: the problem of one evaluation case (start
/// state and leader trajectory from a noise-free VecWorld reset as `ecodrive evaluate` resets
/// it) and the true-model replay of the bound's inputs in that world.

#include <cstdint>
#include <vector>

#include "lib/bound/clairvoyant_bound.h"
#include "lib/config/mpc_config.h"
#include "lib/world/vec_world.h"

namespace ecodrive::bound {

/// The world's states k = 0..N and what it applied, under given CAV inputs.
struct WorldRun {
  std::vector<PhysicalState> states;  ///< k = 0..N
  std::vector<double> u_applied;      ///< after the world's stop clamp, k = 0..N−1
  EpisodeSummary summary;
};

/// `world` as the case runs it (scenario B/C, episode_steps = N, d0); disturbances are switched
/// off here (the bound is noise-free). `reset.time_headway` must be set.
WorldRun RunInputsInWorld(WorldConfig world, LeaderPoolPtr pool, const EnvResetOptions& reset, std::uint64_t seed,
                          const std::vector<double>& u);

/// The bound's problem of that case: X and U from `mpc`, the world's IDM (T = reset.time_headway) and energy model.
BoundProblem ProblemFromWorld(const WorldConfig& world, const MpcConfig& mpc, LeaderPoolPtr pool,
                              const EnvResetOptions& reset, std::uint64_t seed, const TimeGapBand& band);

}  // namespace ecodrive::bound
