#pragma once
/// @file The checkpoint container: named byte sections under a header and a checksum.
///
/// Layout (native byte order):
///   "ECDRCKPT" (8 bytes) | u32 version | u32 section count | u64 config hash |
///   i64 episode | u64 payload size | payload | u64 FNV-1a 64 of everything before it.
/// payload = for each section: u64 name length, name, u64 size, bytes. Sections are
/// kept sorted by name, so equal content gives byte-identical files.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace ecodrive {

/// What a training run needs to continue: the owner of each part puts its own bytes
/// under a name ("agent", "replay", "world", "certifier", "trainer", "metrics"...).
struct Checkpoint {
  std::uint64_t config_hash = 0;  ///< Fnv1a64 of the resolved config (see RunConfigHash)
  std::int64_t episode = 0;       ///< episodes completed when it was taken
  std::map<std::string, std::string> sections;

  void Put(const std::string& name, std::string bytes) { sections[name] = std::move(bytes); }
  bool Has(const std::string& name) const { return sections.count(name) > 0; }
  /// Throws std::runtime_error naming the missing section.
  const std::string& Get(const std::string& name) const;
};

/// Outcome of reading a checkpoint file (an expected outcome, not an exception).
enum class CheckpointStatus {
  kOk,
  kTruncated,         ///< shorter than its header says (killed while writing, disk full)
  kBadMagic,          ///< not a checkpoint file
  kBadVersion,        ///< written by an incompatible format version
  kChecksumMismatch,  ///< bytes changed after writing (bit rot, partial overwrite)
  kMalformed,         ///< checksum fine but the section table is inconsistent
};
std::string ToString(CheckpointStatus status);

struct ParsedCheckpoint {
  CheckpointStatus status = CheckpointStatus::kMalformed;
  Checkpoint checkpoint;  ///< valid only when status == kOk
};

inline constexpr std::uint32_t kCheckpointVersion = 1;

/// The file bytes of a checkpoint.
std::string SerializeCheckpoint(const Checkpoint& checkpoint);

/// Parses and verifies file bytes (never throws for damaged data).
ParsedCheckpoint ParseCheckpoint(std::string_view bytes);

}  // namespace ecodrive
