#include "common/hash.h"

#include <fmt/format.h>

#include "common/file_io.h"

namespace singulate {

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hashHex(std::string_view bytes) { return fmt::format("{:016x}", fnv1a64(bytes)); }

std::string fileHashHex(const std::filesystem::path& path, const std::string& what) {
  return hashHex(readInputFile(path, what));
}

}  // namespace singulate
