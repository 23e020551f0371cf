#pragma once
/// @file FNV-1a 64-bit hash: the checksum of checkpoint files, the config hash and
/// the weights of exported policies.

#include <cstdint>
#include <string_view>

namespace ecodrive {

/// FNV-1a, 64 bit: h₀ = 14695981039346656037, h ← (h ⊕ byte) · 1099511628211 (mod 2⁶⁴).
/// Each step is a bijection of h for a fixed byte, so changing any single byte (in
/// particular any single bit flip) always changes the result; multi-byte damage goes
/// undetected with probability ≈ 2⁻⁶⁴.
/// Chaining (seed = the previous result) hashes a sequence of pieces as their concatenation.
inline std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t seed = 14695981039346656037ULL) {
  std::uint64_t h = seed;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace ecodrive
