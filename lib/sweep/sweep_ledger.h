#pragma once
/// @file The state of a sweep on disk (OUT/.sweep/), shared by every rank through the file
/// system: which jobs are finished (a marker holding the job's description), which are
/// claimed in this attempt (a claim is an O_EXCL file, so exactly one rank wins it), and the
/// lock that keeps two sweeps off one directory. A rerun is a new attempt: claims of earlier
/// attempts (a rank that died) are void, so an interrupted job is claimed and resumed again.

#include <filesystem>
#include <string>

#include "lib/sweep/sweep_spec.h"

namespace ecodrive {

class SweepLedger {
 public:
  /// `attempt`: the same text on every rank of this run (rank 0's, broadcast).
  SweepLedger(std::filesystem::path out_dir, std::string attempt);

  /// A new attempt id: time and process id of the caller.
  static std::string NewAttemptId();

  /// Rank 0, before the others use the ledger: creates OUT/.sweep, takes the lock for the
  /// life of this object (throws std::runtime_error when another sweep holds it) and removes
  /// the claims of earlier attempts.
  void OpenAsCoordinator();
  ~SweepLedger();
  SweepLedger(const SweepLedger&) = delete;
  SweepLedger& operator=(const SweepLedger&) = delete;

  /// Whether `job` finished in an earlier run or attempt. Throws ConfigError when it finished
  /// under a different job description (the sweep file changed), or, for a training run, was
  /// started under one (resuming it would mix two configs).
  bool IsDone(const SweepJob& job) const;
  /// Claims `job` for this rank in this attempt; false when another rank has it. Records the
  /// job's description on its first start (checked by IsDone later).
  bool Claim(const SweepJob& job, int rank);
  void MarkDone(const SweepJob& job) const;

  /// OUT/.sweep/claims/ATTEMPT/KEY: "rank pid" of the claimant (tests kill a rank by it).
  std::filesystem::path ClaimPath(const SweepJob& job) const;
  /// OUT/logs/KEY.log: the job's own log.
  std::filesystem::path LogPath(const SweepJob& job) const;

 private:
  static std::string Key(const SweepJob& job);
  std::filesystem::path state_;  // OUT/.sweep
  std::filesystem::path out_;
  std::string attempt_;
  int lock_fd_ = -1;
};

}  // namespace ecodrive
