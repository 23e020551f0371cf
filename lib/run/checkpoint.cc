#include "lib/run/checkpoint.h"

#include <sstream>
#include <stdexcept>

#include "lib/core/binary_io.h"
#include "lib/core/checksum.h"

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
  namespace io = binary_io;
  std::ostringstream payload;
  for (const auto& [name, bytes] : checkpoint.sections) {
    io::WriteString(payload, name);
    io::WriteString(payload, bytes);
  }
  const std::string payload_bytes = payload.str();
  std::ostringstream file;
  file.write(kMagic.data(), static_cast<std::streamsize>(kMagic.size()));
  io::Write<std::uint32_t>(file, kCheckpointVersion);
  io::Write<std::uint32_t>(file, static_cast<std::uint32_t>(checkpoint.sections.size()));
  io::Write<std::uint64_t>(file, checkpoint.config_hash);
  io::Write<std::int64_t>(file, checkpoint.episode);
  io::Write<std::uint64_t>(file, payload_bytes.size());
  file.write(payload_bytes.data(), static_cast<std::streamsize>(payload_bytes.size()));
  std::string bytes = file.str();
  io::Write<std::uint64_t>(file, Fnv1a64(bytes));
  return file.str();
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
  namespace io = binary_io;
  std::istringstream header(std::string(bytes.substr(kMagic.size(), kHeaderSize - kMagic.size())));
  constexpr const char* kHeader = "checkpoint header";
  const auto version = io::Read<std::uint32_t>(header, kHeader);
  const auto count = io::Read<std::uint32_t>(header, kHeader);
  const auto hash = io::Read<std::uint64_t>(header, kHeader);
  const auto episode = io::Read<std::int64_t>(header, kHeader);
  const auto payload_size = io::Read<std::uint64_t>(header, kHeader);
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
  std::istringstream tail(std::string(bytes.substr(body, 8)));
  if (io::Read<std::uint64_t>(tail, "checkpoint checksum") != Fnv1a64(bytes.substr(0, body))) {
    result.status = CheckpointStatus::kChecksumMismatch;
    return result;
  }
  try {
    std::istringstream payload(std::string(bytes.substr(kHeaderSize, payload_size)));
    constexpr const char* kPayload = "checkpoint payload";
    for (std::uint32_t i = 0; i < count; ++i) {
      std::string name = io::ReadString(payload, kPayload, payload_size);
      result.checkpoint.sections[std::move(name)] = io::ReadString(payload, kPayload, payload_size);
    }
    if (!io::AtEnd(payload) || result.checkpoint.sections.size() != count) {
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
