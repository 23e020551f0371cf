// `mpirun -n 2 ecodrive evaluate` against a one-process run of the same config: cases.csv and
// summary.csv byte for byte (case seeds included), both ranks did work (timing.csv), and the
// exact row bytes the ranks exchange round-trip every field.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>

#include "lib/core/binary_io.h"
#include "lib/evaluate/case_result_bytes.h"
#include "tests/distributed/mpi_test_support.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;
using testing_support::CsvCells;
using testing_support::ReadText;
using testing_support::RunEcodrive;

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ecodrive_mpi_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(CaseResultBytesTest, RoundTripKeepsEveryFieldBitwise) {
  CaseResult a;
  a.case_index = 7;
  a.case_name = "driver_1,\"x\"";
  a.leader = "nycc";
  a.controller = "rmpc_rl";
  a.scenario = WorldScenario::kB;
  a.d0 = 3.0;
  a.event_id = 156;
  a.time_headway = 1.2345678901234567;
  a.steps = 300;
  a.seed = std::numeric_limits<std::uint64_t>::max() - 5;
  a.cav_kj_per_km = std::numeric_limits<double>::quiet_NaN();
  a.hdv_kj_per_km = 1.0 / 3.0;
  a.min_ttc = std::numeric_limits<double>::infinity();
  a.max_w_excess = -std::numeric_limits<double>::infinity();
  a.state_violations = 2;
  a.collisions_ch = 9;
  a.decision_ms_mean = 0.123456789012345;
  a.decision_ms_max = 4.5;
  CaseResult b = a;
  b.case_index = 8;
  b.holistic_kj_per_km = 1157.14;
  const auto back = CaseResultsFromBytes(CaseResultsToBytes({{3, a}, {11, b}}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, 3u);
  EXPECT_EQ(back[1].first, 11u);
  EXPECT_EQ(back[0].second.Values(), a.Values());
  EXPECT_EQ(back[1].second.Values(), b.Values());
  EXPECT_TRUE(std::isnan(back[0].second.cav_kj_per_km));
  EXPECT_TRUE(SameBits(back[0].second.hdv_kj_per_km, a.hdv_kj_per_km));
  EXPECT_TRUE(SameBits(back[0].second.time_headway, a.time_headway));
  EXPECT_TRUE(SameBits(back[0].second.decision_ms_mean, a.decision_ms_mean));
  EXPECT_EQ(back[0].second.seed, a.seed);
}

TEST(CaseResultBytesTest, TruncatedBytesAreRejected) {
  CaseResult a;
  a.case_name = "c";
  const std::string bytes = CaseResultsToBytes({{0, a}});
  EXPECT_THROW(CaseResultsFromBytes(bytes.substr(0, bytes.size() - 3)), binary_io::SerializationError);
  EXPECT_THROW(CaseResultsFromBytes(bytes + "x"), binary_io::SerializationError);
}

TEST(ShardedEvaluationTest, TwoRanksWriteTheOneProcessFilesByteForByte) {
  const fs::path single = Scratch("eval_single"), sharded = Scratch("eval_sharded");
  // 8 cases x 3 controllers x 2 d0 = 48 jobs, handed out on demand; rank 1's first job is
  // kept for it (RunOnDemand), so both ranks run jobs however late rank 1 starts.
  const std::vector<std::string> common = {"evaluate", std::string(ECODRIVE_SOURCE_DIR) + "/configs/eval_paper.yaml",
                                           "--data-dir", ECODRIVE_SHARED_DATA, "--quiet", "--threads", "1",
                                           "--set", "eval.max_cases=8",
                                           "--set", "eval.controllers=[idm, rmpc, \"rmpc_b:rmpc:B\"]"};
  auto with_out = [&](const fs::path& out) {
    auto a = common;
    a.push_back("--out");
    a.push_back(out.string());
    return a;
  };
  ASSERT_EQ(RunEcodrive(with_out(single), 0, single.string() + ".log"), 0) << ReadText(single.string() + ".log");
  ASSERT_EQ(RunEcodrive(with_out(sharded), 2, sharded.string() + ".log"), 0) << ReadText(sharded.string() + ".log");

  for (const char* f : {"cases.csv", "summary.csv", "tube_sets.json", "calibration.csv"}) {
    const std::string a = ReadText(single / f), b = ReadText(sharded / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f << " differs between 1 and 2 ranks";
  }
  const auto cases = CsvCells(ReadText(single / "cases.csv"));
  ASSERT_EQ(cases.size(), 49u);  // header + 48 rows
  EXPECT_EQ(cases[0][9], "seed");
  std::set<std::string> seeds;
  for (std::size_t i = 1; i < cases.size(); ++i) seeds.insert(cases[i][9]);
  EXPECT_EQ(seeds.size(), 8u);  // one seed per case, shared by its controllers

  // timing.csv: one row per cases.csv row, same keys, and both ranks ran rows.
  const auto timing = CsvCells(ReadText(sharded / "timing.csv"));
  ASSERT_EQ(timing.size(), cases.size());
  EXPECT_EQ(timing[0], (std::vector<std::string>{"case", "controller", "d0_m", "rank", "cert_ms_mean", "cert_ms_max"}));
  std::set<std::string> ranks;
  for (std::size_t i = 1; i < timing.size(); ++i) {
    EXPECT_EQ(timing[i][0], cases[i][0]);
    EXPECT_EQ(timing[i][1], cases[i][3]);
    EXPECT_EQ(timing[i][2], cases[i][5]);
    ranks.insert(timing[i][3]);
    EXPECT_GE(std::stod(timing[i][5]), std::stod(timing[i][4]));
  }
  EXPECT_EQ(ranks, (std::set<std::string>{"0", "1"}));
  for (const auto& row : CsvCells(ReadText(single / "timing.csv")))
    if (row[3] != "rank") {
      EXPECT_EQ(row[3], "0");
    }

  // Trajectories: the same files, equal but for the wall-time column.
  std::set<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(single / "trajectories")) names_a.insert(e.path().filename());
  for (const auto& e : fs::directory_iterator(sharded / "trajectories")) names_b.insert(e.path().filename());
  EXPECT_FALSE(names_a.empty());
  EXPECT_EQ(names_a, names_b);
  for (const auto& n : names_a) {
    auto ta = CsvCells(ReadText(single / "trajectories" / n)), tb = CsvCells(ReadText(sharded / "trajectories" / n));
    ASSERT_EQ(ta.size(), tb.size()) << n;
    const auto col = std::find(ta[0].begin(), ta[0].end(), "solve_time_ms") - ta[0].begin();
    for (auto* t : {&ta, &tb})
      for (auto& row : *t) row.erase(row.begin() + col);
    EXPECT_EQ(ta, tb) << n;
  }
  fs::remove_all(single);
  fs::remove_all(sharded);
}

TEST(ShardedEvaluationTest, AnErrorOnAnyRankEndsTheJobWithExitCode2) {
  const fs::path out = Scratch("eval_error");
  // A policy that does not exist: every rank fails while building its controllers.
  const int code = RunEcodrive({"evaluate", std::string(ECODRIVE_SOURCE_DIR) + "/configs/quick_eval.yaml", "--data-dir",
                                ECODRIVE_SHARED_DATA, "--quiet", "--set", "eval.controllers=[rmpc, rmpc_rl]",
                                "--policy", "rmpc_rl=/nonexistent/policy.pt", "--out", out.string()},
                               2, out.string() + ".log");
  EXPECT_EQ(code, 2) << ReadText(out.string() + ".log");
  EXPECT_FALSE(fs::exists(out / "cases.csv"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace ecodrive
