#include "common/paths.h"

#include <cstdlib>

namespace singulate {

std::filesystem::path dataDir() {
  if (const char* env = std::getenv("SINGULATE_DATA_DIR"); env && *env) return env;
  return SINGULATE_SOURCE_DATA_DIR;
}

std::filesystem::path dataPath(const std::filesystem::path& relative) {
  if (relative.is_absolute()) return relative;
  return dataDir() / relative;
}

}  // namespace singulate
