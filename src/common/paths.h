#pragma once
// Where the shipped data (assets/, scenarios/) lives: $SINGULATE_DATA_DIR if set,
// else the source tree the binary was built from.

#include <filesystem>
#include <string>

namespace singulate {

std::filesystem::path dataDir();
/// dataDir()/relative, or `relative` itself when it is absolute.
std::filesystem::path dataPath(const std::filesystem::path& relative);

}  // namespace singulate
