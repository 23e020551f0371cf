#pragma once
/// @file Tensor (de)serialisation for the agent's checkpoints (the flat parameter and Adam
/// buffers), on top of the project's one binary helper (lib/core/binary_io.h: values,
/// vectors, strings, engines, tags). Its own namespace, tensor_io, so that a reader never
/// guesses which binary_io is meant.

#include <torch/torch.h>

#include <iosfwd>

#include "lib/core/binary_io.h"

namespace ecodrive {

/// A checkpoint stream is truncated, corrupt or belongs to a differently shaped agent.
/// Thrown by every `Load`; the caller may fall back to an older checkpoint.
using CheckpointError = binary_io::SerializationError;

namespace tensor_io {

/// A contiguous float32 tensor: rank (u64), sizes (u64 each), then the values as
/// WriteArray<float> writes them.
void WriteTensor(std::ostream& os, const torch::Tensor& t);
/// Reads into the existing storage of `dst` (same sizes required), in place, so views of
/// `dst` (e.g. module parameters sharing a flat buffer) stay valid.
/// @throws CheckpointError on truncation or a rank / shape mismatch.
void ReadTensorInto(std::istream& is, torch::Tensor& dst, const char* what);

}  // namespace tensor_io
}  // namespace ecodrive
