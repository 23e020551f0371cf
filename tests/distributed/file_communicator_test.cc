// FileCommunicator with threads as ranks (each its own communicator on one directory):
// collectives in rank order, messages in the order sent, work handed out on demand over it,
// and an abandoned group ends a wait that would otherwise last forever.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "lib/distributed/file_communicator.h"
#include "lib/distributed/work_on_demand.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;
using distributed::FileCommunicator;

/// Runs body(rank, communicator) on `ranks` threads; rethrows the first failure.
template <class Body>
void OnRanks(const fs::path& dir, int ranks, Body body) {
  std::vector<std::thread> threads;
  std::vector<std::string> errors(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
    threads.emplace_back([&, r] {
      try {
        FileCommunicator comm(dir, r, ranks);
        body(r, comm);
      } catch (const std::exception& e) {
        errors[static_cast<std::size_t>(r)] = e.what();
      }
    });
  for (auto& t : threads) t.join();
  for (int r = 0; r < ranks; ++r) EXPECT_EQ(errors[static_cast<std::size_t>(r)], "") << "rank " << r;
}

TEST(FileCommunicatorTest, CollectivesAndMessagesArriveInOrder) {
  const fs::path dir = testing_support::ScratchPath("file_comm");
  std::vector<std::vector<std::string>> gathered(3);
  std::vector<std::string> broadcast(3);
  std::vector<std::string> received;
  OnRanks(dir, 3, [&](int r, FileCommunicator& comm) {
    EXPECT_EQ(comm.rank(), r);
    EXPECT_EQ(comm.size(), 3);
    comm.Barrier();
    gathered[static_cast<std::size_t>(r)] = comm.AllGather("from " + std::to_string(r));
    broadcast[static_cast<std::size_t>(r)] = comm.Broadcast(r == 0 ? "root's" : "ignored");
    if (r == 2)
      for (const char* m : {"first", "second", ""}) comm.Send(0, m);
    if (r == 0)
      for (int i = 0; i < 3; ++i) {
        int from = -1;
        received.push_back(comm.Receive(&from));
        EXPECT_EQ(from, 2);
      }
    comm.Barrier();
  });
  for (const auto& g : gathered) EXPECT_EQ(g, (std::vector<std::string>{"from 0", "from 1", "from 2"}));
  for (const auto& b : broadcast) EXPECT_EQ(b, "root's");
  EXPECT_EQ(received, (std::vector<std::string>{"first", "second", ""}));
  fs::remove_all(dir);
}

TEST(FileCommunicatorTest, WorkOnDemandRunsEveryItemOnceAndASlowRankRunsFewer) {
  const fs::path dir = testing_support::ScratchPath("file_comm_work");
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < 60; ++i) order.push_back(i);
  std::vector<std::atomic<int>> runs(order.size());
  std::vector<std::size_t> share_size(2);
  OnRanks(dir, 2, [&](int r, FileCommunicator& comm) {
    const auto share = distributed::RunOnDemand(comm, order, 1, [&](std::size_t item, int) -> std::int64_t {
      ++runs[item];
      std::this_thread::sleep_for(std::chrono::milliseconds(r == 0 ? 1 : 40));
      return 1;
    });
    share_size[static_cast<std::size_t>(r)] = share.items.size();
  });
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << "item " << i;
  EXPECT_EQ(share_size[0] + share_size[1], order.size());
  EXPECT_GE(share_size[1], 1u);
  EXPECT_LE(share_size[1], 15u);  // a static split would give it 30
  fs::remove_all(dir);
}

TEST(FileCommunicatorTest, AnAbandonedGroupEndsAWaitForADeadRank) {
  const fs::path dir = testing_support::ScratchPath("file_comm_abandon");
  FileCommunicator waiting(dir, 1, 2);  // rank 0 never comes
  std::thread supervisor([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    FileCommunicator::Abandon(dir);
  });
  EXPECT_THROW(waiting.Barrier(), std::runtime_error);
  supervisor.join();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ecodrive
