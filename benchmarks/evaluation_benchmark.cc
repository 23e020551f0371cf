// Speed of `ecodrive evaluate` on the paper protocol (configs/eval_paper.yaml): a subset of
// the calibrated drivers × {idm, idm_c, rmpc} at both d0, full 300-step episodes, N = 50.
// Reports episodes/s and the projected wall time of the full case set (387 drivers × the
// controllers × 2 d0), so the ≤ 5 min target of issue 5 can be checked from the numbers.
//   build/bin/evaluation_benchmark --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "lib/config/config_loader.h"
#include "lib/evaluate/evaluation.h"

namespace {

namespace fs = std::filesystem;

void BM_EvaluatePaperProtocol(benchmark::State& state) {
  ecodrive::ExperimentConfig c =
      ecodrive::LoadExperimentConfig(std::string(ECODRIVE_SOURCE_DIR) + "/configs/eval_paper.yaml");
  c.data_dir = ECODRIVE_SHARED_DATA;
  c.eval.controllers = {"idm", "idm_c:idm:C", "rmpc"};
  c.eval.max_cases = static_cast<int>(state.range(1));
  c.eval.threads = static_cast<int>(state.range(0));
  const fs::path dir = fs::temp_directory_path() / "ecodrive_evaluation_benchmark";
  ecodrive::EvaluationOptions o;
  o.out_dir = dir.string();
  o.write_trajectories = false;
  ecodrive::RunEvaluation(c, o);  // calibration cache and warm-up outside the timed loop
  std::int64_t episodes = 0, full = 0;
  for (auto _ : state) {
    const ecodrive::EvaluationResult r = ecodrive::RunEvaluation(c, o);
    episodes += static_cast<std::int64_t>(r.rows.size());
    full = static_cast<std::int64_t>(r.cases.calibrated_in_range) *
           static_cast<std::int64_t>(r.controllers.size() * r.standstill_distances.size());
  }
  state.counters["episodes_per_s"] = benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
  state.counters["full_set_episodes"] = static_cast<double>(full);
  fs::remove_all(dir);
}
BENCHMARK(BM_EvaluatePaperProtocol)->Args({1, 20})->Args({2, 20})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
