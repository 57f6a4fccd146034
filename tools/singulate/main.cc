// The `singulate` command line: one binary, one subcommand per job.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/paths.h"
#include "tools/singulate/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"singulate: interactive singulation of objects from a pile, on a simulated PR2"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "log debug messages");

  singulate::cli::Run run;
  singulate::cli::addSceneCommands(app, &run);
  singulate::cli::addRenderCommand(app, &run);
  singulate::cli::addPrimitiveCommands(app, &run);
  singulate::cli::addPerceptionCommands(app, &run);
  singulate::cli::addRunCommand(app, &run);
  singulate::cli::addReplayCommand(app, &run);
  singulate::cli::addBatchCommand(app, &run);
  singulate::cli::addSweepCommand(app, &run);
  singulate::cli::addTrainingCommands(app, &run);
  singulate::cli::addReportCommand(app, &run);
  singulate::cli::addSlurmCommands(app, &run);
  singulate::cli::addConfigCommand(app, &run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is 0; a bad command line is bad input, like a bad file
  }
  // Logs go to stderr so that stdout stays machine-readable (--json, tables).
  spdlog::set_default_logger(spdlog::stderr_color_mt("singulate"));
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  spdlog::set_pattern("[%l] %v");
  spdlog::debug("data folder: {}", singulate::dataDir().string());
  try {
    return run ? run() : 0;
  } catch (const singulate::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // Paths come from the user (scenario fields, flags, frame folders): a path the system
    // refuses (too long, a symlink loop, no permission) is bad input, not a bug.
    const std::string path = !e.path1().empty() ? e.path1().string() : "<path>";
    std::fprintf(stderr, "error: %s: %s\n", path.substr(0, 200).c_str(), e.code().message().c_str());
    return 2;
  } catch (const singulate::SimulationError& e) {
    std::fprintf(stderr, "simulation error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
}
