// A small MPI program for work_on_demand_test.cc: RunOnDemand over every rank of mpirun, with
// work that costs each rank a different time, reporting on rank 0 which rank ran each item.
//
//   on_demand_probe ITEMS THREADS MS_RANK0 MS_RANK1 ... [--fail-rank R] [--late-rank R MS]
//
// Rank r sleeps MS_RANKr ms per item (the item itself does not matter: with a static split
// every rank would get the same number of items whatever its speed); with --fail-rank R,
// rank R's second item throws; with --late-rank R MS, rank R sleeps MS ms before it joins
// (a rank slow to launch or to set up). Every rank then gathers what it ran and its error, so a rank
// left waiting would hang the probe. Rank 0 prints "ran ITEM RANK" per item run, "progress
// ITEMS UNITS" (the last progress call; item i is i+1 units) and "error: rank R: WHAT" per
// failed rank; the exit code is 3 if any rank failed, else 0.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "lib/distributed/mpi_session.h"
#include "lib/distributed/work_on_demand.h"

int main(int argc, char** argv) {
  using namespace ecodrive::distributed;
  MpiSession session(&argc, &argv);
  Communicator& comm = ProcessCommunicator();
  std::size_t items = 0;
  int threads = 1, fail_rank = -1, late_rank = -1, late_ms = 0;
  std::vector<int> ms;
  try {
    if (argc < 4) {
      throw std::invalid_argument(
          "usage: on_demand_probe ITEMS THREADS MS_RANK0 MS_RANK1 ... [--fail-rank R] [--late-rank R MS]");
    }
    items = std::stoul(argv[1]);
    threads = std::stoi(argv[2]);
    for (int a = 3; a < argc; ++a) {
      if (std::string(argv[a]) == "--fail-rank" && a + 1 < argc) {
        fail_rank = std::stoi(argv[++a]);
      } else if (std::string(argv[a]) == "--late-rank" && a + 2 < argc) {
        late_rank = std::stoi(argv[++a]);
        late_ms = std::stoi(argv[++a]);
      } else {
        ms.push_back(std::stoi(argv[a]));
      }
    }
    if (static_cast<int>(ms.size()) != comm.size()) throw std::invalid_argument("one MS per rank");
  } catch (const std::exception& e) {
    std::cerr << "on_demand_probe: " << e.what() << "\n";
    return 2;
  }
  const int my_ms = ms[static_cast<std::size_t>(comm.rank())];
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < items; ++i) order.push_back(items - 1 - i);  // any order: reversed
  std::int64_t last_items = -1, last_units = -1;
  std::atomic<int> started{0};
  OnDemandShare share;
  std::string error;
  if (comm.rank() == late_rank) std::this_thread::sleep_for(std::chrono::milliseconds(late_ms));
  try {
    share = RunOnDemand(
        comm, order, threads,
        [&](std::size_t item, int worker) -> std::int64_t {
          if (worker < 0 || worker >= threads) throw std::logic_error("worker index out of range");
          if (++started == 2 && comm.rank() == fail_rank) throw std::runtime_error("the second item failed");
          std::this_thread::sleep_for(std::chrono::milliseconds(my_ms));
          return static_cast<std::int64_t>(item) + 1;
        },
        [&](std::int64_t i, std::int64_t u) {
          last_items = i;
          last_units = u;
        });
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::ostringstream mine;
  for (std::size_t i : share.items) mine << i << " ";
  const std::vector<std::string> ran = comm.AllGather(mine.str());
  const std::vector<std::string> errors = comm.AllGather(error);
  bool any_error = false;
  for (std::size_t r = 0; r < errors.size(); ++r) {
    if (errors[r].empty()) continue;
    any_error = true;
    if (comm.is_root()) std::cout << "error: rank " << r << ": " << errors[r] << "\n";
  }
  if (comm.is_root() && !any_error) {
    for (std::size_t r = 0; r < ran.size(); ++r) {
      std::istringstream in(ran[r]);
      for (std::size_t i; in >> i;) std::cout << "ran " << i << " " << r << "\n";
    }
    std::cout << "progress " << last_items << " " << last_units << "\n";
  }
  return any_error ? 3 : 0;
}
