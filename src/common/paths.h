#pragma once
// Where the shipped data (assets/, scenarios/, tools/*.py) lives: $SINGULATE_DATA_DIR if
// set; else, for an installed binary (`cmake --install`), the data installed with it
// (<prefix>/share/singulate beside <prefix>/bin, found from the executable's own path, so
// a moved prefix works too); else the source tree the binary was built from.

#include <filesystem>
#include <string>

namespace singulate {

std::filesystem::path dataDir();
/// dataDir()/relative, or `relative` itself when it is absolute.
std::filesystem::path dataPath(const std::filesystem::path& relative);

}  // namespace singulate
