#pragma once
// Subcommands of the `singulate` binary. Each cmd_*.cc file adds one (or a few)
// subcommands to the app; the callback it stores in *run executes the command
// and returns the process exit code. Bad input throws InputError, which main()
// prints and turns into exit code 2.

#include <CLI/CLI.hpp>
#include <functional>

namespace singulate::cli {

using Run = std::function<int()>;

void addSceneCommands(CLI::App& app, Run* run);      // scene, scenario check    (cmd_scene.cc)

}  // namespace singulate::cli
