#include "lib/experiment/checkpoint.h"

#include <stdexcept>

#include "lib/experiment/byte_io.h"
#include "lib/experiment/checksum.h"

namespace ecodrive {
namespace {

constexpr std::string_view kMagic = "ECDRCKPT";
// magic + version + count + hash + episode + payload size
constexpr std::size_t kHeaderSize = 8 + 4 + 4 + 8 + 8 + 8;

}  // namespace

const std::string& Checkpoint::Get(const std::string& name) const {
  const auto it = sections.find(name);
  if (it == sections.end()) throw std::runtime_error("checkpoint has no section '" + name + "'");
  return it->second;
}

std::string ToString(CheckpointStatus status) {
  switch (status) {
    case CheckpointStatus::kOk: return "ok";
    case CheckpointStatus::kTruncated: return "truncated";
    case CheckpointStatus::kBadMagic: return "not a checkpoint (bad magic)";
    case CheckpointStatus::kBadVersion: return "unsupported format version";
    case CheckpointStatus::kChecksumMismatch: return "corrupt (checksum mismatch)";
    case CheckpointStatus::kMalformed: return "malformed section table";
  }
  return "unknown";
}

std::string SerializeCheckpoint(const Checkpoint& checkpoint) {
  ByteWriter payload;
  for (const auto& [name, bytes] : checkpoint.sections) {
    payload.PutString(name);
    payload.PutString(bytes);
  }
  std::string head(kMagic);
  ByteWriter h;
  h.Put<std::uint32_t>(kCheckpointVersion);
  h.Put<std::uint32_t>(static_cast<std::uint32_t>(checkpoint.sections.size()));
  h.Put<std::uint64_t>(checkpoint.config_hash);
  h.Put<std::int64_t>(checkpoint.episode);
  h.Put<std::uint64_t>(payload.bytes().size());
  std::string file = head + h.bytes() + payload.bytes();
  ByteWriter sum;
  sum.Put<std::uint64_t>(Fnv1a64(file));
  file += sum.bytes();
  return file;
}

ParsedCheckpoint ParseCheckpoint(std::string_view bytes) {
  ParsedCheckpoint result;
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic) {
    result.status = bytes.size() < kMagic.size() && kMagic.substr(0, bytes.size()) == bytes
                        ? CheckpointStatus::kTruncated
                        : CheckpointStatus::kBadMagic;
    return result;
  }
  if (bytes.size() < kHeaderSize + 8) {
    result.status = CheckpointStatus::kTruncated;
    return result;
  }
  ByteReader header(bytes.substr(kMagic.size(), kHeaderSize - kMagic.size()), "checkpoint header");
  const auto version = header.Get<std::uint32_t>();
  const auto count = header.Get<std::uint32_t>();
  const auto hash = header.Get<std::uint64_t>();
  const auto episode = header.Get<std::int64_t>();
  const auto payload_size = header.Get<std::uint64_t>();
  if (version != kCheckpointVersion) {
    result.status = CheckpointStatus::kBadVersion;
    return result;
  }
  if (payload_size > bytes.size() - kHeaderSize - 8) {
    result.status = CheckpointStatus::kTruncated;
    return result;
  }
  const std::size_t body = kHeaderSize + payload_size;
  if (bytes.size() != body + 8) {
    // Longer than declared: the size field or the tail was damaged.
    result.status = CheckpointStatus::kChecksumMismatch;
    return result;
  }
  ByteReader tail(bytes.substr(body, 8), "checkpoint checksum");
  if (tail.Get<std::uint64_t>() != Fnv1a64(bytes.substr(0, body))) {
    result.status = CheckpointStatus::kChecksumMismatch;
    return result;
  }
  try {
    ByteReader payload(bytes.substr(kHeaderSize, payload_size), "checkpoint payload");
    for (std::uint32_t i = 0; i < count; ++i) {
      std::string name = payload.GetString();
      result.checkpoint.sections[std::move(name)] = payload.GetString();
    }
    if (!payload.AtEnd() || result.checkpoint.sections.size() != count) {
      result.status = CheckpointStatus::kMalformed;
      return result;
    }
  } catch (const std::runtime_error&) {
    result.status = CheckpointStatus::kMalformed;
    return result;
  }
  result.checkpoint.config_hash = hash;
  result.checkpoint.episode = episode;
  result.status = CheckpointStatus::kOk;
  return result;
}

}  // namespace ecodrive
