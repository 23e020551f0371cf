// The C++ side of the Python API's speed targets (python/benchmarks/python_api_benchmark.py
// measures the same calls from Python): at E = 64, default world and mpc (N = 50) with
// mpc.threads = 1,
//   BM_WorldStep64          VecWorld::Step alone (the uncertified reference),
//   BM_VecEnvStep/0|1       lib/env VecEnv::Step uncertified / certified,
//   BM_CertifierBatch64     safety Certifier::CertifyBatch of 64 independent rows (fresh
//                           states, as ecodrive.Certifier and `ecodrive certify` do).
// Actions: a constant 0.1 m/s² (as world_step_benchmark), the same from Python.
//   build/bin/vec_env_benchmark --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "lib/config/config_loader.h"
#include "lib/env/vec_env.h"
#include "lib/safety/certifier.h"
#include "lib/world/leader_loaders.h"

namespace ecodrive {
namespace {

constexpr int kEnvs = 64;

ExperimentConfig BenchmarkConfig() { return LoadExperimentConfig("", {"mpc.threads=1"}); }

void BM_WorldStep64(benchmark::State& state) {
  const ExperimentConfig config = BenchmarkConfig();
  auto pool = std::make_shared<LeaderPool>(LoadLeaderPool(config.world.leader, "", config.world.dynamics.tau, 1));
  WorldOptions options;
  options.num_envs = kEnvs;
  VecWorld world(config.world, pool, options);
  const std::vector<double> u(kEnvs, 0.1);
  StepBatch batch;
  for (auto _ : state) {
    world.Step(u.data(), &batch);
    benchmark::DoNotOptimize(batch.info.data());
  }
}
BENCHMARK(BM_WorldStep64)->Unit(benchmark::kMicrosecond);

void BM_VecEnvStep(benchmark::State& state) {
  VecEnvOptions options;
  options.num_envs = kEnvs;
  options.certified = state.range(0) != 0;
  VecEnv env(BenchmarkConfig(), options);
  env.Reset();
  const std::vector<double> u(kEnvs, 0.1);
  for (auto _ : state) {
    env.Step(u.data());
    benchmark::DoNotOptimize(env.obs());
  }
  state.SetLabel(options.certified ? "certified" : "uncertified");
}
BENCHMARK(BM_VecEnvStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_CertifierBatch64(benchmark::State& state) {
  const ExperimentConfig config = BenchmarkConfig();
  auto mpc = std::make_shared<const TubeMpc>(config.mpc, config.world.dynamics);
  Certifier certifier(mpc, kEnvs, 1);
  std::vector<CertifyRequest> requests(kEnvs);
  for (int i = 0; i < kEnvs; ++i) {  // the states python_api_benchmark.py certifies
    requests[static_cast<std::size_t>(i)].x = Eigen::Vector2d(-1.0 + 10.0 * i / (kEnvs - 1.0), -3.0 + 6.0 * std::fmod(0.618 * i, 1.0));
    requests[static_cast<std::size_t>(i)].u_rl = 3.0 * std::sin(static_cast<double>(i));
    requests[static_cast<std::size_t>(i)].predicted_ap = Eigen::VectorXd::Zero(mpc->horizon());
  }
  std::vector<CertifyResult> results;
  for (auto _ : state) {
    certifier.ResetAll();
    certifier.CertifyBatch(requests, &results);
    benchmark::DoNotOptimize(results.data());
  }
}
BENCHMARK(BM_CertifierBatch64)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ecodrive

BENCHMARK_MAIN();
