#pragma once
/// @file FNV-1a 64-bit hash: the checksum of checkpoint files and the config hash.

#include <cstdint>
#include <string_view>

namespace ecodrive {

/// FNV-1a, 64 bit: h₀ = 14695981039346656037, h ← (h ⊕ byte) · 1099511628211 (mod 2⁶⁴).
/// Each step is a bijection of h for a fixed byte, so changing any single byte (in
/// particular any single bit flip) always changes the result; multi-byte damage goes
/// undetected with probability ≈ 2⁻⁶⁴.
std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t seed = 14695981039346656037ULL);

}  // namespace ecodrive
