#include "tools/singulate/python_figures.h"

#include <sys/wait.h>

#include <cstdlib>
#include <vector>

namespace singulate::cli {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int runShell(const std::string& command) {
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

std::optional<std::string> findPythonWithMatplotlib(const std::string& requested) {
  const std::vector<std::string> candidates =
      requested.empty() ? std::vector<std::string>{"python3", "/usr/bin/python3"} : std::vector<std::string>{requested};
  for (const std::string& python : candidates) {
    if (runShell(shellQuote(python) + " -c 'import matplotlib' >/dev/null 2>&1") == 0) return python;
  }
  return std::nullopt;
}

}  // namespace singulate::cli
