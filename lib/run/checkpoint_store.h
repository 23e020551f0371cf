#pragma once
/// @file The checkpoints of a run directory: `checkpoints/ckpt-<episode>.bin`, written
/// atomically, the newest `keep` retained, the newest valid one loaded.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lib/run/checkpoint.h"

namespace ecodrive {

class CheckpointStore {
 public:
  /// @param dir  directory of the checkpoint files (created if missing)
  /// @param keep number of newest checkpoint files kept after each Write (≥ 1)
  CheckpointStore(std::filesystem::path dir, int keep);

  /// Writes `checkpoint` as ckpt-<episode, 8 digits>.bin (atomic: a kill leaves the
  /// previous files intact), then deletes all but the newest `keep`. Returns the path.
  std::filesystem::path Write(const Checkpoint& checkpoint) const;

  /// Checkpoint files, oldest first (ordered by the episode in their name).
  std::vector<std::filesystem::path> List() const;

  struct LoadResult {
    std::optional<Checkpoint> checkpoint;  ///< empty when no valid checkpoint exists
    std::filesystem::path path;            ///< the file it came from
    /// One line per file skipped, e.g. "checkpoint ckpt-00000200.bin is corrupt
    /// (checksum mismatch); using ckpt-00000100.bin".
    std::vector<std::string> messages;
  };

  /// Tries the files newest first and returns the first valid one. Files found
  /// damaged are renamed to `<name>.corrupt` (kept for inspection, never loaded again, and
  /// no longer counted among the newest; only the newest `keep` of them stay, so repeated
  /// crashes do not fill the disk); temporaries of unfinished writes are deleted. Throws std::runtime_error if a valid checkpoint
  /// was written for a different config (hash mismatch): resuming it would silently mix runs.
  LoadResult LoadNewestValid(std::uint64_t expected_config_hash) const;

  /// Deletes the checkpoint files of episodes after `episode` (used after falling back,
  /// so that checkpoints of the resumed run are never outranked by stale ones).
  void RemoveNewerThan(std::int64_t episode) const;

  /// Deletes all but the newest `keep` `ckpt-<episode>.bin.corrupt` files.
  void PruneCorrupt() const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  int keep_;
};

/// Episode number in a checkpoint file name, or nullopt if it is not "ckpt-<n>.bin".
std::optional<std::int64_t> CheckpointEpisodeFromName(const std::string& filename);

}  // namespace ecodrive
