#include "tools/singulate/python_figures.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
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

CapturedCommand runShellCaptured(const std::string& command) {
  CapturedCommand r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) r.output += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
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
