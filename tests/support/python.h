#pragma once
// Test support: a python3 that imports matplotlib, for tests of the plotting scripts.

#include <sys/wait.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace singulate::testing {

/// "python3" or Debian's "/usr/bin/python3" (where python3-matplotlib installs),
/// whichever first imports matplotlib; nullopt when neither does.
inline std::optional<std::string> pythonWithMatplotlib() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string command = std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1";
    const int status = std::system(command.c_str());
    if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0) return std::string(py);
  }
  return std::nullopt;
}

}  // namespace singulate::testing
