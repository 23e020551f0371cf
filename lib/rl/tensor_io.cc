#include "lib/rl/tensor_io.h"

#include <istream>
#include <ostream>
#include <string>

namespace ecodrive {
namespace tensor_io {

using binary_io::Read;
using binary_io::ReadArray;
using binary_io::Write;
using binary_io::WriteArray;

void WriteTensor(std::ostream& os, const torch::Tensor& t) {
  TORCH_CHECK(t.scalar_type() == torch::kFloat32, "WriteTensor: float32 only");
  const torch::Tensor c = t.contiguous();
  Write<std::uint64_t>(os, static_cast<std::uint64_t>(c.dim()));
  for (int64_t d = 0; d < c.dim(); ++d) Write<std::uint64_t>(os, static_cast<std::uint64_t>(c.size(d)));
  WriteArray(os, c.data_ptr<float>(), static_cast<std::uint64_t>(c.numel()));
}

void ReadTensorInto(std::istream& is, torch::Tensor& dst, const char* what) {
  const auto rank = Read<std::uint64_t>(is, what);
  if (rank != static_cast<std::uint64_t>(dst.dim())) {
    throw CheckpointError(std::string("checkpoint mismatch: rank of ") + what);
  }
  for (int64_t d = 0; d < dst.dim(); ++d) {
    if (Read<std::uint64_t>(is, what) != static_cast<std::uint64_t>(dst.size(d))) {
      throw CheckpointError(std::string("checkpoint mismatch: shape of ") + what);
    }
  }
  if (dst.is_contiguous()) {
    ReadArray(is, dst.data_ptr<float>(), static_cast<std::uint64_t>(dst.numel()), what);
  } else {
    torch::Tensor tmp = torch::empty_like(dst, torch::MemoryFormat::Contiguous);
    ReadArray(is, tmp.data_ptr<float>(), static_cast<std::uint64_t>(tmp.numel()), what);
    torch::NoGradGuard no_grad;
    dst.copy_(tmp);
  }
}

}  // namespace tensor_io
}  // namespace ecodrive
