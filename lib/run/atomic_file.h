#pragma once
/// @file Crash-safe file replacement: readers see either the old or the new content.

#include <filesystem>
#include <string>
#include <string_view>

namespace ecodrive {

/// Writes `bytes` to `path` atomically: to `path.tmp.<pid>` in the same directory, fsync,
/// rename over `path`, fsync the directory. A process killed at any moment (even SIGKILL)
/// leaves `path` either untouched or complete. Throws std::runtime_error naming the path
/// and errno text on any I/O failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

/// The whole content of `path`; throws std::runtime_error if it cannot be read.
std::string ReadFileBytes(const std::filesystem::path& path);

}  // namespace ecodrive
