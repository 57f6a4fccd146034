#pragma once
// Shared pieces of the libFuzzer harnesses: splitting one input into the files a loader
// reads, and a scratch folder per process to write them to. Every harness accepts
// InputError (bad input, refused as it must be) and lets anything else escape, so that
// libFuzzer and the sanitizers report it.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace singulate::fuzz {

/// Two files in one input: the bytes before the first "\n#---\n" and the bytes after it
/// (empty when the separator is absent).
inline std::pair<std::string, std::string> splitTwo(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  static const std::string kSeparator = "\n#---\n";
  const std::size_t at = all.find(kSeparator);
  if (at == std::string::npos) return {all, std::string()};
  return {all.substr(0, at), all.substr(at + kSeparator.size())};
}

/// A folder of this process under the system's temporary folder, emptied on each call.
inline std::filesystem::path scratchDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("singulate_fuzz_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void writeFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace singulate::fuzz
