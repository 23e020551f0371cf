#pragma once
/// @file The advisory lock that makes one trainer the only writer of a run directory.

#include <filesystem>
#include <string>

namespace ecodrive {

/// An exclusive flock(2) on RUN_DIR/train.lock, held from construction to destruction.
/// Two trainers on one run directory (a `--resume` while the first still runs) would
/// interleave metrics.csv, validation.csv and the checkpoints; the second one refuses
/// instead. The lock dies with its process (even on SIGKILL), so a crashed run never
/// leaves a stale lock; the file itself stays (deleting it would race with a new locker)
/// and holds the pid of the last holder, for the message.
class RunLock {
 public:
  /// Takes the lock or throws std::runtime_error naming the directory and the holder's pid.
  explicit RunLock(const std::filesystem::path& run_dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  static constexpr const char* kFileName = "train.lock";

 private:
  int fd_ = -1;
};

}  // namespace ecodrive
