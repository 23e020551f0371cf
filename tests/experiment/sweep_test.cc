// Sweep files (expansion, validation) and a sequential sweep in this process: job
// directories, the tables over the seeds against values recomputed here from each job's
// summary.csv / metrics.csv, skipping finished jobs on a rerun, refusing a changed sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "lib/config/config_error.h"
#include "lib/run/atomic_file.h"
#include "lib/sweep/sweep_runner.h"
#include "lib/sweep/sweep_spec.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

const std::string kConfigs = std::string(ECODRIVE_SOURCE_DIR) + "/configs/";

fs::path WriteSweep(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  const fs::path p = dir / "sweep.yaml";
  std::ofstream(p) << text;
  return p;
}

std::string TinySweep() {
  return "name: tiny\nseeds: [3, 4]\ntrain:\n"
         "  - name: rmpc_rl\n    config: " + kConfigs + "quick_train.yaml\n"
         "    set: [\"train.episodes=2\", \"train.validation.every_episodes=0\", \"world.episode_steps=20\"]\n"
         "evaluate:\n"
         "  - name: ev\n    config: " + kConfigs + "quick_eval.yaml\n"
         "    set: [\"eval.controllers=[rmpc, rmpc_rl]\", \"eval.max_cases=2\", \"eval.threads=1\", "
         "\"eval.standstill_distances=[3.0]\"]\n"
         "    policies: {rmpc_rl: rmpc_rl/policy.pt}\n";
}

/// Rows of a CSV file as name → cell maps.
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& p) {
  std::istringstream in(ReadFileBytes(p));
  auto split = [](const std::string& line) {
    std::vector<std::string> c;
    std::istringstream s(line);
    for (std::string x; std::getline(s, x, ',');) c.push_back(x);
    return c;
  };
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(SweepSpecTest, GridTimesSeedsAndPoliciesOfTheSameSeed) {
  const fs::path dir = testing_support::ScratchPath("sweep_spec_grid");
  const fs::path file = WriteSweep(dir, "name: g\nseeds: [1, 2]\ntrain:\n"
                                        "  - name: a\n    config: " + kConfigs + "quick_train.yaml\n"
                                        "    set: [\"train.episodes=2\"]\n"
                                        "    grid: {td3.actor_lr: [0.001, 0.002], td3.gamma: [0.9]}\n"
                                        "  - name: b\n    config: " + kConfigs + "quick_train.yaml\n    seeds: [2]\n"
                                        "evaluate:\n  - name: e\n    config: " + kConfigs + "quick_eval.yaml\n"
                                        "    set: [\"eval.controllers=[rmpc, rmpc_rl]\"]\n    seeds: [2]\n"
                                        "    policies: {rmpc_rl: \"a__td3.actor_lr=0.002__td3.gamma=0.9/policy.pt\"}\n"
                                        "  - name: once\n    config: " + kConfigs + "quick_eval.yaml\n");
  const SweepSpec spec = LoadSweepSpec(file.string());
  std::vector<std::string> ids;
  for (const auto& j : spec.jobs) ids.push_back(j.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"train/a__td3.actor_lr=0.001__td3.gamma=0.9_s1",
                                           "train/a__td3.actor_lr=0.001__td3.gamma=0.9_s2",
                                           "train/a__td3.actor_lr=0.002__td3.gamma=0.9_s1",
                                           "train/a__td3.actor_lr=0.002__td3.gamma=0.9_s2", "train/b_s2", "eval/e_s2",
                                           "eval/once"}));
  EXPECT_EQ(spec.jobs[2].overrides,
            (std::vector<std::string>{"train.episodes=2", "td3.actor_lr=0.002", "td3.gamma=0.9", "seed=1"}));
  EXPECT_EQ(spec.jobs[5].policies,
            (std::vector<std::string>{"rmpc_rl=train/a__td3.actor_lr=0.002__td3.gamma=0.9_s2/policy.pt"}));
  EXPECT_TRUE(spec.jobs[6].policies.empty());
  EXPECT_FALSE(spec.jobs[6].seed.has_value());
  fs::remove_all(dir);
}

TEST(SweepSpecTest, BadSweepFilesNameTheKey) {
  const fs::path dir = testing_support::ScratchPath("sweep_spec_bad");
  const std::string train = "train:\n  - name: a\n    config: " + kConfigs + "quick_train.yaml\n";
  auto message = [&](const std::string& text) {
    try {
      LoadSweepSpec(WriteSweep(dir, text).string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("name: x\nsedes: [1]\n" + train).find("unknown key 'sedes'"), std::string::npos);
  EXPECT_NE(message("name: x\n" + train + "    set: [\"td3.nope=1\"]\n").find("td3.nope"), std::string::npos);
  EXPECT_NE(message("name: x\ntrain:\n  - name: a\n    config: missing.yaml\n").find("train[0].config"),
            std::string::npos);
  EXPECT_NE(message("name: x\nseeds: [1]\n" + train + "    seeds: [2]\n").find("train[0].seeds[0]"), std::string::npos);
  EXPECT_NE(message("name: x\n" + train + "evaluate:\n  - name: e\n    config: " + kConfigs +
                    "quick_eval.yaml\n    policies: {rmpc_rl: zzz/policy.pt}\n")
                .find("evaluate[0].policies.rmpc_rl"),
            std::string::npos);
  // A label that eval.controllers does not have.
  EXPECT_NE(message("name: x\n" + train + "evaluate:\n  - name: e\n    config: " + kConfigs +
                    "quick_eval.yaml\n    policies: {nolabel: a/policy.pt}\n")
                .find("nolabel"),
            std::string::npos);
  EXPECT_NE(message("name: x/y\n" + train).find("key 'name'"), std::string::npos);
  // Seeds are read by the config's integer parser: no hex, exponent or wrap-around.
  for (const std::string seed : {"0x10", "1e3", "9223372036854775808", "2.5"}) {
    const std::string m = message("name: x\nseeds: [" + seed + "]\n" + train);
    EXPECT_NE(m.find("key 'seeds[0]': expected an integer seed"), std::string::npos) << seed << ": " << m;
  }
  // A train entry whose world noise exceeds the MPC's W fails at load, naming entry and key.
  const std::string noisy = message("name: x\n" + train + "    set: [\"world.disturbance.measurement_bound_s=100\"]\n");
  EXPECT_NE(noisy.find("train[0] (train/a)"), std::string::npos) << noisy;
  EXPECT_NE(noisy.find("world.disturbance.measurement_bound_s"), std::string::npos) << noisy;
  fs::remove_all(dir);
}

TEST(SweepRunTest, SequentialSweepWritesJobsAndTablesOverSeedsAndSkipsFinishedJobs) {
  const fs::path dir = testing_support::ScratchPath("sweep_run");
  const SweepSpec spec = LoadSweepSpec(WriteSweep(dir, TinySweep()).string());
  SweepOptions o;
  o.out_dir = dir / "out";
  o.data_dir = ECODRIVE_SHARED_DATA;
  ASSERT_EQ(RunSweep(spec, o), 0);
  for (const char* job : {"train/rmpc_rl_s3", "train/rmpc_rl_s4"}) {
    EXPECT_TRUE(fs::exists(o.out_dir / job / "policy.pt")) << job;
    EXPECT_EQ(ReadCsv(o.out_dir / job / "metrics.csv").size(), 2u) << job;
  }

  // The evaluation table against the per-seed summaries: mean and sample std over the seeds.
  std::vector<double> rl, below;
  for (const char* job : {"eval/ev_s3", "eval/ev_s4"}) {
    double rmpc = 0, mine = 0;
    for (const auto& r : ReadCsv(o.out_dir / job / "summary.csv")) {
      (r.at("controller") == "rmpc" ? rmpc : mine) = std::stod(r.at("mean_kj_per_km"));
    }
    rl.push_back(mine);
    below.push_back(100.0 * (rmpc - mine) / rmpc);
  }
  const auto agg = ReadCsv(o.out_dir / "aggregate_eval.csv");
  ASSERT_EQ(agg.size(), 2u);
  const auto& row = agg[1];
  EXPECT_EQ(row.at("controller"), "rmpc_rl");
  EXPECT_EQ(row.at("seeds"), "2");
  const double mean = (rl[0] + rl[1]) / 2, sd = std::abs(rl[0] - rl[1]) / std::sqrt(2.0);
  EXPECT_NEAR(std::stod(row.at("mean_kj_per_km")), mean, 1e-6 * mean);
  EXPECT_NEAR(std::stod(row.at("std_kj_per_km")), sd, 1e-6 * mean);
  EXPECT_NEAR(std::stod(row.at("below_rmpc_pct")), (below[0] + below[1]) / 2, 1e-6);
  EXPECT_EQ(agg[0].at("std_below_rmpc_pct"), "nan");  // rmpc against itself: none

  // The training table: the last 10 % of 2 episodes is the last one.
  std::vector<double> last;
  for (const char* job : {"train/rmpc_rl_s3", "train/rmpc_rl_s4"})
    last.push_back(std::stod(ReadCsv(o.out_dir / job / "metrics.csv").back().at("return")));
  const auto tr = ReadCsv(o.out_dir / "aggregate_train.csv");
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_NEAR(std::stod(tr[0].at("final_return_mean")), (last[0] + last[1]) / 2, 1e-6 * std::abs(last[0]) + 1e-9);
  EXPECT_NE(ReadFileBytes(o.out_dir / "aggregate.md").find(" ± "), std::string::npos);

  // A rerun does nothing: no job directory is touched.
  const auto before = fs::last_write_time(o.out_dir / "train/rmpc_rl_s3/metrics.csv");
  const std::string cases = ReadFileBytes(o.out_dir / "eval/ev_s4/cases.csv");
  fs::remove(o.out_dir / "eval/ev_s4/cases.csv");  // would be rewritten if the job ran again
  ASSERT_EQ(RunSweep(spec, o), 0);
  EXPECT_EQ(fs::last_write_time(o.out_dir / "train/rmpc_rl_s3/metrics.csv"), before);
  EXPECT_FALSE(fs::exists(o.out_dir / "eval/ev_s4/cases.csv"));
  std::ofstream(o.out_dir / "eval/ev_s4/cases.csv") << cases;

  // The sweep file changed a finished job: refused, nothing rerun.
  std::string changed = TinySweep();
  changed.replace(changed.find("train.episodes=2"), 16, "train.episodes=3");
  const SweepSpec spec2 = LoadSweepSpec(WriteSweep(dir, changed).string());
  EXPECT_THROW(RunSweep(spec2, o), ConfigError);
  fs::remove_all(dir);
}

TEST(SweepRunTest, InterruptedTrainingIsResumedFromItsCheckpointOnRerun) {
  const fs::path dir = testing_support::ScratchPath("sweep_resume");
  std::string text = TinySweep();
  text.replace(text.find("train.episodes=2"), 16, "train.episodes=6");
  const SweepSpec spec = LoadSweepSpec(WriteSweep(dir, text).string());
  SweepOptions ref, o;
  ref.out_dir = dir / "ref";
  o.out_dir = dir / "out";
  ref.data_dir = o.data_dir = ECODRIVE_SHARED_DATA;
  ASSERT_EQ(RunSweep(spec, ref), 0);

  // What a killed rank leaves: a run with checkpoints but not finished (cut from a copy of
  // the finished run), and a claim of an old attempt.
  fs::create_directories(o.out_dir / "train");
  fs::copy(ref.out_dir / "train/rmpc_rl_s3", o.out_dir / "train/rmpc_rl_s3", fs::copy_options::recursive);
  std::vector<fs::path> checkpoints;
  for (const auto& e : fs::directory_iterator(o.out_dir / "train/rmpc_rl_s3/checkpoints")) checkpoints.push_back(e.path());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 2u);
  for (std::size_t i = 1; i < checkpoints.size(); ++i) fs::remove(checkpoints[i]);  // keep the oldest only
  ASSERT_NE(checkpoints[0].filename(), "ckpt-00000006.bin");
  fs::remove(o.out_dir / "train/rmpc_rl_s3/policy.pt");
  fs::create_directories(o.out_dir / ".sweep/claims/old-attempt");
  std::ofstream(o.out_dir / ".sweep/claims/old-attempt/train+rmpc_rl_s3") << "1 12345\n";
  ASSERT_EQ(RunSweep(spec, o), 0);
  EXPECT_NE(ReadFileBytes(o.out_dir / "logs/train+rmpc_rl_s3.log").find("resuming"), std::string::npos);
  EXPECT_FALSE(fs::exists(o.out_dir / ".sweep/claims/old-attempt"));
  for (const char* f : {"aggregate_eval.csv", "aggregate_train.csv", "eval/ev_s3/cases.csv", "eval/ev_s4/cases.csv"})
    EXPECT_EQ(ReadFileBytes(o.out_dir / f), ReadFileBytes(ref.out_dir / f)) << f;
  EXPECT_EQ(testing_support::MetricsWithoutTimings(o.out_dir / "train/rmpc_rl_s3"),
            testing_support::MetricsWithoutTimings(ref.out_dir / "train/rmpc_rl_s3"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ecodrive
