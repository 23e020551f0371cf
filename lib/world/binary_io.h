#pragma once
/// @file Minimal binary (de)serialisation used by Save/Load of world state. Values are
/// written as raw bytes, so a round trip is bitwise exact on the same machine.

#include <cstdint>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace ecodrive::binary_io {

template <class T>
void Write(std::ostream& out, const T& value) {
  static_assert(std::is_trivially_copyable<T>::value, "raw bytes only");
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <class T>
T Read(std::istream& in) {
  static_assert(std::is_trivially_copyable<T>::value, "raw bytes only");
  T value{};
  in.read(reinterpret_cast<char*>(&value), sizeof(T));
  if (!in) throw std::runtime_error("world state: unexpected end of stream");
  return value;
}

template <class T>
void WriteVector(std::ostream& out, const std::vector<T>& v) {
  Write<std::uint64_t>(out, v.size());
  if (!v.empty()) out.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
}

template <class T>
void ReadVector(std::istream& in, std::vector<T>* v, std::uint64_t max_size = 1ULL << 32) {
  const auto n = Read<std::uint64_t>(in);
  if (n > max_size) throw std::runtime_error("world state: corrupt vector size");
  v->resize(n);
  if (n > 0) in.read(reinterpret_cast<char*>(v->data()), sizeof(T) * n);
  if (!in) throw std::runtime_error("world state: unexpected end of stream");
}

inline void WriteString(std::ostream& out, const std::string& s) {
  Write<std::uint64_t>(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

inline std::string ReadString(std::istream& in) {
  const auto n = Read<std::uint64_t>(in);
  if (n > (1ULL << 28)) throw std::runtime_error("world state: corrupt string size");
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (!in) throw std::runtime_error("world state: unexpected end of stream");
  return s;
}

/// A standard engine (e.g. std::mt19937_64) through its textual << / >> form.
template <class Engine>
void WriteEngine(std::ostream& out, const Engine& engine) {
  std::ostringstream s;
  s << engine;
  WriteString(out, s.str());
}

template <class Engine>
void ReadEngine(std::istream& in, Engine* engine) {
  std::istringstream s(ReadString(in));
  s >> *engine;
  if (!s) throw std::runtime_error("world state: corrupt RNG state");
}

}  // namespace ecodrive::binary_io
