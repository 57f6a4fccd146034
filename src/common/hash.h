#pragma once
// Content hashes for provenance: which config, model or scenario produced a result.
// FNV-1a 64 is not cryptographic; it tells files and configs apart and is the same on
// every platform.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace singulate {

/// FNV-1a 64 of a byte string.
std::uint64_t fnv1a64(std::string_view bytes);
/// fnv1a64(bytes) as 16 lowercase hex digits.
std::string hashHex(std::string_view bytes);
/// hashHex of the file's bytes (readInputFile: an InputError naming the path when it cannot
/// be read; `what` names the kind of file).
std::string fileHashHex(const std::filesystem::path& path, const std::string& what = "file");

}  // namespace singulate
