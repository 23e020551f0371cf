// RunOnDemand under a real `mpirun --oversubscribe -n 2` (on_demand_probe.cc): every item runs
// exactly once, a slow rank gets fewer items than a fast one (a static split gives both the
// same number), rank 0's progress ends at every rank's totals, and a failure on one rank ends
// every rank instead of leaving rank 0 waiting.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

#include "tests/distributed/mpi_test_support.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
using testing_support::ReadText;
using testing_support::RunProgram;

const std::string kProbe = std::string(ECODRIVE_BINARY_DIR) + "/bin/on_demand_probe";

struct ProbeRun {
  int code = -1;
  std::string output;
  std::map<std::size_t, std::vector<int>> ranks_of_item;
  std::int64_t progress_items = -1, progress_units = -1;
};

ProbeRun Probe(const std::vector<std::string>& args, const std::string& name) {
  const auto log = testing_support::ScratchPath(name).string() + ".log";
  ProbeRun run;
  run.code = RunProgram(kProbe, args, 2, log);
  run.output = ReadText(log);
  std::istringstream in(run.output);
  for (std::string word; in >> word;) {
    if (word == "ran") {
      std::size_t item = 0;
      int rank = 0;
      in >> item >> rank;
      run.ranks_of_item[item].push_back(rank);
    } else if (word == "progress") {
      in >> run.progress_items >> run.progress_units;
    }
  }
  std::filesystem::remove(log);
  return run;
}

TEST(WorkOnDemandTest, ASlowRankGetsFewerItemsAndEveryItemRunsOnce) {
  // 40 items; rank 1 takes 25x longer per item. Handed out on demand, rank 0 runs about 25
  // items per item of rank 1 (so rank 1 gets ~2-3); a static split would give each 20.
  const std::size_t items = 40;
  for (const char* threads : {"1", "2"}) {
    const ProbeRun run = Probe({std::to_string(items), threads, "4", "100"}, std::string("probe_uneven_") + threads);
    ASSERT_EQ(run.code, 0) << run.output;
    ASSERT_EQ(run.ranks_of_item.size(), items) << run.output;
    std::map<int, int> per_rank;
    for (const auto& [item, ranks] : run.ranks_of_item) {
      EXPECT_LT(item, items);
      ASSERT_EQ(ranks.size(), 1u) << "item " << item << " ran more than once";
      ++per_rank[ranks[0]];
    }
    EXPECT_GE(per_rank[1], 1) << "threads " << threads << ": rank 1 asked for work and got none";
    EXPECT_LE(per_rank[1], 10) << "threads " << threads << ": the slow rank was not left fewer items";
    EXPECT_EQ(per_rank[0] + per_rank[1], static_cast<int>(items));
    EXPECT_EQ(run.progress_items, static_cast<std::int64_t>(items));
    EXPECT_EQ(run.progress_units, static_cast<std::int64_t>(items * (items + 1) / 2));  // sum of item+1
  }
}

TEST(WorkOnDemandTest, ARankThatJoinsAfterTheOthersFinishedStillRunsItsFirstItem) {
  // Rank 1 joins 1 s late, after rank 0 alone could have run all 20 items of 5 ms. Its first
  // item (order[0]: item 19 of the probe's reversed order) was kept for it, so it runs exactly
  // that one and every item still runs once: a sharded run always uses every rank.
  const ProbeRun run = Probe({"20", "1", "5", "5", "--late-rank", "1", "1000"}, "probe_late");
  ASSERT_EQ(run.code, 0) << run.output;
  ASSERT_EQ(run.ranks_of_item.size(), 20u) << run.output;
  for (const auto& [item, ranks] : run.ranks_of_item) {
    ASSERT_EQ(ranks.size(), 1u) << "item " << item << " ran more than once";
    EXPECT_EQ(ranks[0], item == 19 ? 1 : 0) << "item " << item << "\n" << run.output;
  }
  EXPECT_EQ(run.progress_items, 20);
}

TEST(WorkOnDemandTest, AFailureOnEitherRankEndsBothRanks) {
  // The failing rank's second item throws; both ranks must return (the probe gathers from
  // both afterwards) and rank 0 must report another rank's failure as its own error.
  for (int fail_rank : {0, 1}) {
    const std::string r = std::to_string(fail_rank);
    const ProbeRun run = Probe({"20", "1", "5", "5", "--fail-rank", r}, "probe_fail_" + r);
    EXPECT_EQ(run.code, 3) << run.output;
    EXPECT_NE(run.output.find("error: rank " + r + ": the second item failed"), std::string::npos) << run.output;
    if (fail_rank == 1) {
      EXPECT_NE(run.output.find("error: rank 0: work on demand: the work failed on rank 1"), std::string::npos)
          << run.output;
    } else {
      EXPECT_EQ(run.output.find("error: rank 1"), std::string::npos) << run.output;  // rank 1 just got no more items
    }
  }
}

}  // namespace
}  // namespace ecodrive
