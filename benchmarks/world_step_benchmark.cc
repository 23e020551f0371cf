// Speed of VecWorld::Step (no certification): constant CAV acceleration, default world
// (scenario C, disturbances on, T̂ estimator on, synthetic leaders). Reports env-steps/s.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "lib/world/leader_loaders.h"
#include "lib/world/vec_world.h"

namespace {

void BM_WorldStep(benchmark::State& state) {
  const int num_envs = static_cast<int>(state.range(0));
  ecodrive::WorldConfig config;
  auto pool = std::make_shared<ecodrive::LeaderPool>(
      ecodrive::LoadLeaderPool(config.leader, "", config.dynamics.tau, 1));
  ecodrive::WorldOptions options;
  options.num_envs = num_envs;
  ecodrive::VecWorld world(config, pool, options);
  std::vector<double> u(static_cast<std::size_t>(num_envs), 0.1);
  ecodrive::StepBatch batch;
  for (auto _ : state) {
    world.Step(u.data(), &batch);
    benchmark::DoNotOptimize(batch.info.data());
  }
  state.SetItemsProcessed(state.iterations() * num_envs);
  state.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * num_envs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WorldStep)->Arg(1)->Arg(64);

}  // namespace

BENCHMARK_MAIN();
