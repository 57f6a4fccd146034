#pragma once
// Subcommands of the `singulate` binary. Each cmd_*.cc file adds one (or a few)
// subcommands to the app; the callback it stores in *run executes the command
// and returns the process exit code. Bad input throws InputError, which main()
// prints and turns into exit code 2.

#include <CLI/CLI.hpp>
#include <functional>

namespace singulate::cli {

using Run = std::function<int()>;

/// Checks a seed option's text: a non-negative integer below 2^64 (CLI11 would wrap "-5"
/// to 2^64 - 5).
inline CLI::Validator seedCheck() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "must be a non-negative integer, got '" + text + "'";
        }
        if (text.size() > 20 || (text.size() == 20 && text > "18446744073709551615")) {
          return "must be below 2^64, got " + text;
        }
        return {};
      },
      "SEED");
}

/// Checks a path option's text: not empty ("--out ''" would write nowhere, silently).
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator([](std::string& text) -> std::string { return text.empty() ? "must not be empty" : ""; },
                        "PATH");
}

void addSceneCommands(CLI::App& app, Run* run);      // scene, scenario check    (cmd_scene.cc)
void addRenderCommand(CLI::App& app, Run* run);      // render                  (cmd_render.cc)
void addPrimitiveCommands(CLI::App& app, Run* run);  // push, grasp             (cmd_primitives.cc)
void addPerceptionCommands(CLI::App& app, Run* run); // segment, evaluate-push   (cmd_perception.cc)
void addRunCommand(CLI::App& app, Run* run);         // run                     (cmd_run.cc)
void addReplayCommand(CLI::App& app, Run* run);      // replay                  (cmd_replay.cc)
void addBatchCommand(CLI::App& app, Run* run);       // batch                   (cmd_batch.cc)
void addSweepCommand(CLI::App& app, Run* run);       // sweep                   (cmd_sweep.cc)
void addTrainingCommands(CLI::App& app, Run* run);   // train-sequences, fit-likelihood, roc (cmd_training.cc)
void addReportCommand(CLI::App& app, Run* run);      // report                  (cmd_report.cc)
void addSlurmCommands(CLI::App& app, Run* run);      // slurm submit            (cmd_slurm.cc)
void addConfigCommand(CLI::App& app, Run* run);      // config                  (cmd_config.cc)

}  // namespace singulate::cli
