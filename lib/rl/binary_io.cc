#include "lib/rl/binary_io.h"

#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>
#include <vector>

namespace ecodrive {
namespace binary_io {
namespace {

void ReadBytes(std::istream& is, void* dst, std::size_t n, const char* what) {
  is.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
  if (!is || static_cast<std::size_t>(is.gcount()) != n) {
    throw CheckpointError(std::string("checkpoint truncated while reading ") + what);
  }
}

void WriteBytes(std::ostream& os, const void* src, std::size_t n) {
  os.write(static_cast<const char*>(src), static_cast<std::streamsize>(n));
  if (!os) throw CheckpointError("checkpoint write failed");
}

}  // namespace

// The project targets x86-64 Linux (little-endian); values are written in native order.
void WriteU64(std::ostream& os, std::uint64_t value) { WriteBytes(os, &value, sizeof value); }

std::uint64_t ReadU64(std::istream& is, const char* what) {
  std::uint64_t v = 0;
  ReadBytes(is, &v, sizeof v, what);
  return v;
}

void WriteF64(std::ostream& os, double value) { WriteBytes(os, &value, sizeof value); }

double ReadF64(std::istream& is, const char* what) {
  double v = 0;
  ReadBytes(is, &v, sizeof v, what);
  return v;
}

void WriteString(std::ostream& os, const std::string& s) {
  WriteU64(os, s.size());
  WriteBytes(os, s.data(), s.size());
}

std::string ReadString(std::istream& is, const char* what, std::uint64_t max_size) {
  const std::uint64_t n = ReadU64(is, what);
  if (n > max_size) throw CheckpointError(std::string("checkpoint corrupt: implausible length of ") + what);
  std::string s(n, '\0');
  if (n > 0) ReadBytes(is, &s[0], n, what);
  return s;
}

void WriteTag(std::ostream& os, const char* tag) { WriteString(os, tag); }

void ExpectTag(std::istream& is, const char* tag) {
  const std::string got = ReadString(is, tag, 256);
  if (got != tag) {
    throw CheckpointError(std::string("checkpoint corrupt: expected section '") + tag + "', found '" +
                          got + "'");
  }
}

void WriteFloats(std::ostream& os, const float* data, std::uint64_t count) {
  WriteU64(os, count);
  WriteBytes(os, data, count * sizeof(float));
}

void ReadFloats(std::istream& is, float* data, std::uint64_t count, const char* what) {
  const std::uint64_t n = ReadU64(is, what);
  if (n != count) {
    throw CheckpointError(std::string("checkpoint mismatch: ") + what + " has " + std::to_string(n) +
                          " values, expected " + std::to_string(count));
  }
  ReadBytes(is, data, count * sizeof(float), what);
}

void WriteTensor(std::ostream& os, const torch::Tensor& t) {
  TORCH_CHECK(t.scalar_type() == torch::kFloat32, "WriteTensor: float32 only");
  const torch::Tensor c = t.contiguous();
  WriteU64(os, static_cast<std::uint64_t>(c.dim()));
  for (int64_t d = 0; d < c.dim(); ++d) WriteU64(os, static_cast<std::uint64_t>(c.size(d)));
  WriteFloats(os, c.data_ptr<float>(), static_cast<std::uint64_t>(c.numel()));
}

void ReadTensorInto(std::istream& is, torch::Tensor& dst, const char* what) {
  const std::uint64_t rank = ReadU64(is, what);
  if (rank != static_cast<std::uint64_t>(dst.dim())) {
    throw CheckpointError(std::string("checkpoint mismatch: rank of ") + what);
  }
  for (int64_t d = 0; d < dst.dim(); ++d) {
    if (ReadU64(is, what) != static_cast<std::uint64_t>(dst.size(d))) {
      throw CheckpointError(std::string("checkpoint mismatch: shape of ") + what);
    }
  }
  if (dst.is_contiguous()) {
    ReadFloats(is, dst.data_ptr<float>(), static_cast<std::uint64_t>(dst.numel()), what);
  } else {
    torch::Tensor tmp = torch::empty_like(dst, torch::MemoryFormat::Contiguous);
    ReadFloats(is, tmp.data_ptr<float>(), static_cast<std::uint64_t>(tmp.numel()), what);
    torch::NoGradGuard no_grad;
    dst.copy_(tmp);
  }
}

void WriteRng(std::ostream& os, const std::mt19937_64& rng) {
  std::ostringstream s;
  s << rng;
  WriteString(os, s.str());
}

void ReadRng(std::istream& is, std::mt19937_64& rng, const char* what) {
  std::istringstream s(ReadString(is, what));
  std::mt19937_64 tmp;
  s >> tmp;
  if (s.fail()) throw CheckpointError(std::string("checkpoint corrupt: RNG state ") + what);
  rng = tmp;
}

}  // namespace binary_io
}  // namespace ecodrive
