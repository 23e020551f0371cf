#pragma once
/// @file Work items handed out on demand over every rank x thread of a job, so a rank whose
/// items turn out slower simply gets fewer of them (a static split leaves the fast ranks idle
/// at the end). Used by the sharded evaluation (evaluation.cc).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "lib/distributed/communicator.h"

namespace ecodrive::distributed {

/// Runs one item on worker thread `worker` (0 .. threads-1: index of per-thread state) and
/// returns how many units of work it was (for progress, e.g. simulated steps).
using RunItem = std::function<std::int64_t(std::size_t item, int worker)>;
/// Items and units finished so far on all ranks (called on rank 0 only, one call at a time).
using OnProgress = std::function<void(std::int64_t items_done, std::int64_t units_done)>;

struct OnDemandShare {
  std::vector<std::size_t> items;  ///< the items this rank ran, in the order they started
  double busy_s = 0.0;             ///< wall time inside `run`, summed over this rank's threads
};

/// Runs run(item, worker) exactly once for every item of `order` over all ranks of `comm`,
/// with `threads` workers per rank. Items start in the order given (put the longest first,
/// so the last ones to finish are short): a worker that becomes free takes the next one.
/// - One rank: the calling thread is one of the workers.
/// - Several ranks: rank 0's calling thread hands out the items (taking them from the same
///   counter as rank 0's own workers, except that rank r's first item is order[r − 1], kept
///   for it, so that every rank runs at least one however late it starts); every other rank
///   keeps a few items from rank 0 in hand, so a worker does not wait for a round trip (with
///   one worker, the calling thread is the worker and asks for more between items; with
///   more, it only fetches items).
///   Waiting threads sleep (Communicator::kPollInterval) instead of spinning.
/// The first exception of `run` on a rank stops that rank's workers and is rethrown there once
/// they have joined; rank 0 then hands out no more items, and throws std::runtime_error when
/// another rank reported a failure, so no rank waits forever.
OnDemandShare RunOnDemand(Communicator& comm, const std::vector<std::size_t>& order, int threads, const RunItem& run,
                          const OnProgress& progress = {});

}  // namespace ecodrive::distributed
