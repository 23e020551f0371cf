#pragma once
/// @file Little helpers to pack plain values into a byte string and read them back
/// (the content of checkpoint sections). Native byte order: a checkpoint is read back on
/// the machine that wrote it (resuming is a same-machine guarantee).

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace ecodrive {

/// Appends trivially copyable values, strings and vectors to a byte string.
class ByteWriter {
 public:
  template <class T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "Put needs a trivially copyable type");
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  /// Length (u64) followed by the bytes.
  void PutString(std::string_view s) {
    Put<std::uint64_t>(s.size());
    bytes_.append(s.data(), s.size());
  }
  template <class T>
  void PutVector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "PutVector needs a trivially copyable type");
    Put<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads what a ByteWriter wrote, in the same order; throws std::runtime_error (naming
/// `what`) when the data ends early, so a damaged section can never be read past its end.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}

  template <class T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>, "Get needs a trivially copyable type");
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string GetString() {
    const auto n = Get<std::uint64_t>();
    Need(n);
    std::string s(bytes_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  template <class T>
  std::vector<T> GetVector() {
    const auto n = Get<std::uint64_t>();
    if (n > (bytes_.size() - pos_) / sizeof(T)) Truncated();
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  bool AtEnd() const { return pos_ == bytes_.size(); }
  std::size_t position() const { return pos_; }

 private:
  void Need(std::uint64_t n) const {
    if (n > bytes_.size() - pos_) Truncated();
  }
  [[noreturn]] void Truncated() const {
    throw std::runtime_error(what_ + ": data ends early at byte " + std::to_string(pos_));
  }

  std::string_view bytes_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace ecodrive
