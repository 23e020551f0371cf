#pragma once
/// @file Little-endian binary serialisation helpers for the agent's checkpoints: sizes,
/// strings, float tensors and std::mt19937_64 states, each read back with validation.

#include <cstdint>
#include <iosfwd>
#include <random>
#include <stdexcept>
#include <string>

#include <torch/torch.h>

namespace ecodrive {

/// A checkpoint stream is truncated, corrupt or belongs to a differently shaped agent.
/// Thrown by every `Load`; the caller may fall back to an older checkpoint.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace binary_io {

void WriteU64(std::ostream& os, std::uint64_t value);
/// @throws CheckpointError if the stream ends; `what` names the field in the message.
std::uint64_t ReadU64(std::istream& is, const char* what);

void WriteF64(std::ostream& os, double value);
double ReadF64(std::istream& is, const char* what);

void WriteString(std::ostream& os, const std::string& s);
/// @param max_size guard against reading a corrupt length.
std::string ReadString(std::istream& is, const char* what, std::uint64_t max_size = 1u << 20);

/// A section marker; ExpectTag throws unless the exact tag follows (catches misaligned reads).
void WriteTag(std::ostream& os, const char* tag);
void ExpectTag(std::istream& is, const char* tag);

/// Raw floats, preceded by their count.
void WriteFloats(std::ostream& os, const float* data, std::uint64_t count);
/// Reads exactly `count` floats into `data` (the stored count must equal `count`).
void ReadFloats(std::istream& is, float* data, std::uint64_t count, const char* what);

/// A contiguous float32 tensor: rank, sizes and raw bytes.
void WriteTensor(std::ostream& os, const torch::Tensor& t);
/// Reads into the existing storage of `dst` (same sizes required), in place, so views of
/// `dst` (e.g. module parameters sharing a flat buffer) stay valid.
void ReadTensorInto(std::istream& is, torch::Tensor& dst, const char* what);

/// The full engine state (its textual `<<` form).
void WriteRng(std::ostream& os, const std::mt19937_64& rng);
void ReadRng(std::istream& is, std::mt19937_64& rng, const char* what);

}  // namespace binary_io
}  // namespace ecodrive
