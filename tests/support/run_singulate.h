#pragma once
// Test support: runs the real `singulate` binary (SINGULATE_BINARY, set by
// tests/CMakeLists.txt) and captures its exit code and output.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace singulate::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command, capturing its stdout and stderr together.
inline CommandResult runShell(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) r.output += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs `singulate args` through the shell. With `prefix` (e.g. "timeout 60" or a setpriv
/// call) the binary runs under it.
inline CommandResult runSingulate(const std::string& args, const std::string& prefix = "") {
  return runShell((prefix.empty() ? "" : prefix + " ") + std::string(SINGULATE_BINARY) + " " + args);
}

}  // namespace singulate::testing
