#pragma once
/// @file The one binary (de)serialisation helper of the project: the state that Save/Load
/// write for an exact checkpoint resume (world, certifier, agent, trainer, checkpoints).
///
/// Values are written as their raw bytes in native byte order, so a round trip is bitwise
/// exact (NaN payloads included); a state is resumed on the machine that wrote it. Every
/// read is checked: a truncated, corrupt or mismatched state throws SerializationError with
/// a message that names what was being read, never reads past the data and never allocates
/// much beyond the bytes the stream really holds.
///
/// Layouts: a value is `sizeof(T)` bytes; a vector, array or string is a u64 count followed
/// by the raw elements; an engine is its textual `<<` form as a string; a tag is a string.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <locale>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace ecodrive::binary_io {

/// A saved state is truncated, corrupt or belongs to a differently shaped object; also a
/// failed write. The caller may fall back to an older checkpoint.
class SerializationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Default guard on a stored element count or string length (a corrupt count is caught
/// here or, below the guard, by the data ending early).
inline constexpr std::uint64_t kDefaultMaxCount = std::uint64_t{1} << 32;

namespace detail {

/// Elements are read in chunks of at most this many bytes, so memory grows only with the
/// data actually present.
inline constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

inline void WriteBytes(std::ostream& os, const void* src, std::size_t n) {
  if (n > 0) os.write(static_cast<const char*>(src), static_cast<std::streamsize>(n));
  if (!os) throw SerializationError("binary write failed (stream not writable)");
}

inline void ReadBytes(std::istream& is, void* dst, std::size_t n, const char* what) {
  if (n == 0) return;
  is.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
  if (!is) {
    throw SerializationError(std::string(what) + ": data ends early (needed " + std::to_string(n) +
                             " bytes, " + std::to_string(is.gcount()) + " left)");
  }
}

inline void CheckCount(std::uint64_t n, std::uint64_t max_count, std::size_t element_size, const char* kind,
                       const char* what) {
  if (n > max_count || n > SIZE_MAX / element_size) {
    throw SerializationError(std::string(what) + ": corrupt (implausible " + kind + " " + std::to_string(n) +
                             ", at most " + std::to_string(max_count) + ")");
  }
}

/// Appends `n` elements to `*out` chunk by chunk (a std::vector or std::string).
template <class Container>
void ReadElements(std::istream& is, Container* out, std::uint64_t n, const char* what) {
  using T = typename Container::value_type;
  constexpr std::size_t kChunk = std::max<std::size_t>(1, kChunkBytes / sizeof(T));
  while (out->size() < n) {
    const std::size_t old = out->size();
    const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n - old, kChunk));
    out->resize(old + k);
    ReadBytes(is, out->data() + old, k * sizeof(T), what);
  }
}

}  // namespace detail

/// Writes the raw bytes of `value`. @throws SerializationError if the stream fails.
template <class T>
void Write(std::ostream& os, const T& value) {
  static_assert(std::is_trivially_copyable_v<T>, "binary_io::Write needs a trivially copyable type");
  detail::WriteBytes(os, &value, sizeof(T));
}

/// Reads what Write<T> wrote. @throws SerializationError ("<what>: data ends early ...").
template <class T>
T Read(std::istream& is, const char* what) {
  static_assert(std::is_trivially_copyable_v<T>, "binary_io::Read needs a trivially copyable type");
  T value{};
  detail::ReadBytes(is, &value, sizeof(T), what);
  return value;
}

/// `count` (u64) followed by `count` raw elements.
template <class T>
void WriteArray(std::ostream& os, const T* data, std::uint64_t count) {
  static_assert(std::is_trivially_copyable_v<T>, "binary_io::WriteArray needs a trivially copyable type");
  Write<std::uint64_t>(os, count);
  detail::WriteBytes(os, data, static_cast<std::size_t>(count) * sizeof(T));
}

/// Reads what WriteArray wrote into `count` existing elements at `data`.
/// @throws SerializationError if the stored count differs from `count` or the data ends.
template <class T>
void ReadArray(std::istream& is, T* data, std::uint64_t count, const char* what) {
  static_assert(std::is_trivially_copyable_v<T>, "binary_io::ReadArray needs a trivially copyable type");
  const auto n = Read<std::uint64_t>(is, what);
  if (n != count) {
    throw SerializationError(std::string(what) + ": mismatch (" + std::to_string(n) + " values saved, " +
                             std::to_string(count) + " expected)");
  }
  detail::ReadBytes(is, data, static_cast<std::size_t>(count) * sizeof(T), what);
}

/// u64 count followed by the raw elements.
template <class T>
void WriteVector(std::ostream& os, const std::vector<T>& v) {
  WriteArray(os, v.data(), v.size());
}

/// Reads what WriteVector wrote. @throws SerializationError if the count exceeds
/// `max_count` or the data ends before the elements do.
template <class T>
std::vector<T> ReadVector(std::istream& is, const char* what, std::uint64_t max_count = kDefaultMaxCount) {
  static_assert(std::is_trivially_copyable_v<T>, "binary_io::ReadVector needs a trivially copyable type");
  const auto n = Read<std::uint64_t>(is, what);
  detail::CheckCount(n, max_count, sizeof(T), "count", what);
  std::vector<T> v;
  detail::ReadElements(is, &v, n, what);
  return v;
}

/// ReadVector into an existing vector (the element type is deduced).
template <class T>
void ReadVector(std::istream& is, std::vector<T>* out, const char* what, std::uint64_t max_count = kDefaultMaxCount) {
  *out = ReadVector<T>(is, what, max_count);
}

/// u64 length followed by the characters.
inline void WriteString(std::ostream& os, const std::string& s) { WriteArray(os, s.data(), s.size()); }

/// Reads what WriteString wrote. @throws SerializationError if the length exceeds
/// `max_size` or the data ends early.
inline std::string ReadString(std::istream& is, const char* what, std::uint64_t max_size = kDefaultMaxCount) {
  const auto n = Read<std::uint64_t>(is, what);
  detail::CheckCount(n, max_size, 1, "length", what);
  std::string s;
  detail::ReadElements(is, &s, n, what);
  return s;
}

/// A standard random engine (e.g. std::mt19937_64) through its textual `<<` form, which
/// holds its full state: the read-back engine continues the same sequence.
template <class Engine>
void WriteEngine(std::ostream& os, const Engine& engine) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << engine;
  WriteString(os, s.str());
}

/// Reads what WriteEngine wrote; `*engine` is unchanged if it throws.
template <class Engine>
void ReadEngine(std::istream& is, Engine* engine, const char* what) {
  std::istringstream s(ReadString(is, what, 1u << 20));
  s.imbue(std::locale::classic());
  Engine tmp;
  s >> tmp;
  if (s.fail()) throw SerializationError(std::string(what) + ": corrupt RNG state");
  *engine = tmp;
}

/// A section marker (written as a string); ExpectTag catches misaligned or foreign data.
inline void WriteTag(std::ostream& os, const char* tag) { WriteString(os, tag); }

/// @throws SerializationError unless exactly `tag` follows, naming expected and found.
inline void ExpectTag(std::istream& is, const char* tag) {
  const std::string found = ReadString(is, tag, 256);
  if (found != tag) {
    throw SerializationError(std::string("corrupt or mismatched state: expected section '") + tag + "', found '" +
                             found + "'");
  }
}

/// True if nothing is left to read (e.g. a section must be consumed exactly).
inline bool AtEnd(std::istream& is) { return is.peek() == std::char_traits<char>::eof(); }

}  // namespace ecodrive::binary_io
