#include "common/paths.h"

#include <cstdlib>

namespace singulate {

namespace {

/// <folder of this executable>/SINGULATE_DATA_FROM_BINDIR when it holds assets/, else empty.
std::filesystem::path installedDataDir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path dir = (exe.parent_path() / SINGULATE_DATA_FROM_BINDIR).lexically_normal();
  return std::filesystem::is_directory(dir / "assets", ec) ? dir : std::filesystem::path();
}

}  // namespace

std::filesystem::path dataDir() {
  if (const char* env = std::getenv("SINGULATE_DATA_DIR"); env && *env) return env;
  static const std::filesystem::path installed = installedDataDir();
  return installed.empty() ? std::filesystem::path(SINGULATE_SOURCE_DATA_DIR) : installed;
}

std::filesystem::path dataPath(const std::filesystem::path& relative) {
  if (relative.is_absolute()) return relative;
  return dataDir() / relative;
}

}  // namespace singulate
