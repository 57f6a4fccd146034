#pragma once
// Figures drawn by the matplotlib scripts in tools/: finding an interpreter that
// imports matplotlib, and running a script with it. One rule for every command that
// draws (report, sweep, roc), so a machine where one draws is one where all draw.
// Also the shell helpers other commands share (quoting, running, capturing).

#include <optional>
#include <string>

namespace singulate::cli {

/// A single-quoted shell word.
std::string shellQuote(const std::string& s);

/// Exit status of a shell command, or -1 when it did not exit normally.
int runShell(const std::string& command);

/// A shell command's exit status (-1 when it did not exit normally) and its stdout and
/// stderr together.
struct CapturedCommand {
  int exit_code = -1;
  std::string output;
};
CapturedCommand runShellCaptured(const std::string& command);

/// The first interpreter that imports matplotlib: `requested` alone when it is not empty,
/// else python3 on the PATH, then /usr/bin/python3 (Debian's, where python3-matplotlib
/// lives when the PATH's python3 is another one, e.g. a virtualenv's). nullopt when none does.
std::optional<std::string> findPythonWithMatplotlib(const std::string& requested = "");

}  // namespace singulate::cli
