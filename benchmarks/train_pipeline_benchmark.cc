// The whole training pipeline at the paper's settings (N = 50, batch 16, the paper's
// networks): certified transitions per second, the split of wall time between acting,
// certification, the world and learning, and the projected time of the paper-scale run
// (5000 episodes x 300 steps = 1.5 M certified transitions, one TD3 update each).
//
//   build/bin/train_pipeline_benchmark                      # E = 1, 2, 8 x 1 and 2 threads
//   build/bin/train_pipeline_benchmark --benchmark_filter='E:1/'  # the paper's loop, 1 or 2 update threads
//   build/bin/train_pipeline_benchmark --benchmark_filter='E:8'
//
// Each iteration runs `steps` vectorised steps of one Trainer (no checkpoints, no export),
// continuing the same run, so the replay buffer fills and the actions evolve as in training.
#include <benchmark/benchmark.h>

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "lib/config/config_loader.h"
#include "lib/train/trainer.h"
#include "lib/rl/math_threads.h"

namespace ecodrive {
namespace {

constexpr double kPaperTransitions = 5000.0 * 300.0;

double CpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_TrainPipeline(benchmark::State& state) {
  LimitMathThreads(1);
  const int E = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const std::string algorithm = state.range(2) ? "rmpc_rl" : "rl";
  ExperimentConfig config = LoadExperimentConfig("", {});  // the paper's defaults (SPEC)
  config.data_dir = ECODRIVE_SHARED_DATA;
  config.train.algorithm = ParseChoice<TrainAlgorithm>(algorithm).value();
  config.train.num_envs = E;
  config.mpc.threads = threads;
  config.td3.update_threads = static_cast<int>(state.range(3));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("ecodrive_train_bench_" + std::to_string(::getpid()) + "_" +
                                     std::to_string(E) + "_" + std::to_string(threads) + "_" +
                                     std::to_string(state.range(3)) + std::to_string(state.range(4)) + algorithm);
  std::filesystem::remove_all(dir);
  TrainerOptions options;
  options.run_dir = dir;
  options.export_policy = false;
  options.overlap_learning = state.range(4) != 0;
  Trainer trainer(config, options);
  TrainSessionLimits limits;
  limits.write_checkpoints = false;
  limits.max_steps = std::max(1, 1200 / E);  // ~1200 transitions per iteration
  TrainTimeSplit sum;
  double transitions = 0;
  const double thread_cpu0 = CpuSeconds(CLOCK_THREAD_CPUTIME_ID), process_cpu0 = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
  for (auto _ : state) {
    const TrainResult r = trainer.Run(limits);
    transitions += static_cast<double>(r.session_transitions);
    sum.act += r.time.act;
    sum.certify += r.time.certify;
    sum.world += r.time.world;
    sum.learn += r.time.learn;
    sum.checkpoint += r.time.checkpoint;
    sum.total += r.time.total;
  }
  const double rate = transitions / sum.total;
  // CPU time per transition of the loop's thread and of the whole process (all threads,
  // spin waits included): the machine-load-independent figures.
  state.counters["main_cpu_us_per_transition"] = 1e6 * (CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - thread_cpu0) / transitions;
  state.counters["process_cpu_us_per_transition"] =
      1e6 * (CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - process_cpu0) / transitions;
  state.counters["transitions_per_s"] = rate;
  state.counters["act_pct"] = 100.0 * sum.act / sum.total;
  state.counters["certify_pct"] = 100.0 * sum.certify / sum.total;
  state.counters["world_pct"] = 100.0 * sum.world / sum.total;
  state.counters["learn_pct"] = 100.0 * sum.learn / sum.total;
  state.counters["us_per_transition"] = 1e6 / rate;
  state.counters["paper_scale_min"] = kPaperTransitions / rate / 60.0;
  std::filesystem::remove_all(dir);
}

// Args: E, certifier threads, certified (1) or unfiltered rl (0), td3.update_threads,
// TrainerOptions::overlap_learning. E = 1 without overlap and one update thread is the plain
// sequential loop: its CPU time per transition is the single-core figure; with two update
// threads it is the paper's exact loop on two cores (Q2's passes beside Q1's, bitwise equal).
BENCHMARK(BM_TrainPipeline)
    ->ArgNames({"E", "threads", "certified", "update_threads", "overlap"})
    ->Args({1, 1, 1, 1, 0})
    ->Args({1, 1, 1, 2, 0})
    ->Args({1, 1, 1, 1, 1})
    ->Args({1, 1, 1, 2, 1})
    ->Args({2, 2, 1, 1, 1})
    ->Args({8, 1, 1, 1, 1})
    ->Args({8, 2, 1, 1, 1})
    ->Args({8, 2, 0, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace
}  // namespace ecodrive

BENCHMARK_MAIN();
