// `singulate run`: one episode of the arrangement task on a seeded pile:
// the pile-interaction loop with a strategy, every grasp labelled from ground truth,
// and the paper's Table II row printed at the end (and written with --out).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "common/file_io.h"
#include "decision/episode_config.h"
#include "frame/frame_io.h"
#include "metrics/table2.h"
#include "sim/episode/episode_runner.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/run_provenance.h"
#include "tools/singulate/scenario_loading.h"
#include "tools/singulate/video_options.h"

namespace singulate::cli {
namespace {

struct RunOptions {
  std::string scenario;
  std::string config;
  std::optional<std::string> strategy;
  std::optional<int> pushes_before_grasp;
  std::optional<double> threshold;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::string out;
  bool force = false;
  bool save_frames = false;
  bool quiet = false;
  VideoFlags video;
};

int runEpisodeCommand(const RunOptions& o) {
  const sim::ScenarioSpec spec = loadScenarioOrDefault(o.scenario);
  // The named flags are overrides on top of --config and before --set.
  std::vector<std::string> overrides;
  if (o.strategy) overrides.push_back("strategy=" + *o.strategy);
  if (o.pushes_before_grasp) overrides.push_back(fmt::format("pushes_before_grasp={}", *o.pushes_before_grasp));
  if (o.threshold) overrides.push_back(fmt::format("ratio_threshold={}", *o.threshold));
  overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
  const decision::InteractionConfig config = decision::loadInteractionConfig(o.config, overrides);
  if (o.save_frames && o.out.empty()) throw InputError("<cli>", "--save-frames", "needs --out");
  const sim::EpisodeVideoConfig video = videoConfig(o.video, "--video", o.force);
  const std::uint64_t seed = o.seed.value_or(spec.seed);
  if (!o.out.empty()) {
    prepareOutputDir(o.out, o.force);
    // --force replaces an earlier run's output: its frames/ (written only with --save-frames)
    // and the video `singulate replay` wrote beside it would otherwise stay beside the new
    // episode, mixed with its frames or showing another episode. Other files in the folder
    // are not this command's and stay.
    std::error_code ec;
    const std::filesystem::path frames = std::filesystem::path(o.out) / "frames";
    if (std::filesystem::is_directory(frames, ec)) {
      std::filesystem::remove_all(frames, ec);
      if (ec) throw InputError(frames.string(), "--force", "cannot remove the earlier run's frames: " + ec.message());
    }
    for (const char* replayed : {"episode.mp4", "episode_steps.png"}) {
      const std::filesystem::path file = std::filesystem::path(o.out) / replayed;
      if (std::filesystem::exists(file, ec) && !std::filesystem::remove(file, ec)) {
        throw InputError(file.string(), "--force", "cannot remove the earlier run's video: " + ec.message());
      }
    }
    // Everything `singulate replay` needs to run this episode again, checked against the build.
    RunProvenance provenance;
    provenance.scenario_file = o.scenario.empty() ? "" : std::filesystem::absolute(o.scenario).string();
    provenance.scenario_as_given = o.scenario;
    provenance.scenario_hash = scenarioHash(provenance.scenario_file);
    provenance.seed = seed;
    provenance.config_file = o.config.empty() ? "" : std::filesystem::absolute(o.config).string();
    provenance.overrides = overrides;
    provenance.executable_hash = executableHash();
    provenance.data_dir = canonicalDataDir();
    provenance.software_version = sim::softwareVersion();
    writeOutputFile(std::filesystem::path(o.out) / "run.json", toJson(provenance).dump(2) + "\n");
  }

  sim::EpisodeOptions options;
  options.out_dir = o.out;
  options.save_frames = o.save_frames;
  options.progress = !o.quiet;
  options.video = video;
  const sim::EpisodeRun run = sim::runEpisode(spec, seed, config, options);

  // The Table II row, as in assets/reference/paper_table2.csv.
  fmt::print("scenario {} seed {} strategy {}: {} ({})\n", spec.name, seed, config.strategy,
             decision::toString(run.result.status), run.result.reason);
  fmt::print("strategy,pile,{}\n", metrics::table2CsvHeader());
  fmt::print("{},{},{}\n", config.strategy, spec.name, metrics::toCsvLine(run.row));
  if (!o.out.empty()) fmt::print("-> {}\n", o.out);
  if (!video.video.empty())
    fmt::print("-> {} ({} frames), {}\n", video.video.string(), run.video_frames, video.contact_sheet.string());
  if (!run.simulation_error.empty()) {
    // Same exit code as an uncaught blow-up; the partial episode is written all the same.
    std::fprintf(stderr, "simulation error: %s\n", run.simulation_error.c_str());
    return 3;
  }
  return 0;
}

}  // namespace

void addRunCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run one singulation episode and print its Table II row");
  cmd->add_option("--scenario", o->scenario, "scenario YAML file (default: the embedded default)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", o->config, "interaction config YAML (default: all defaults)")->check(CLI::ExistingFile);
  cmd->add_option("--strategy", o->strategy, "grasp-only | fixed | adaptive (default: adaptive)");
  cmd->add_option("--pushes-before-grasp", o->pushes_before_grasp, "fixed strategy: pushes before a grasp (K)");
  cmd->add_option("--threshold", o->threshold, "adaptive strategy: likelihood ratio threshold (r)");
  cmd->add_option("--set", o->overrides, "config override dotted.key=value (repeatable), e.g. max_actions=30");
  cmd->add_option("--seed", o->seed, "pile seed (default: the scenario's seed)")->check(seedCheck());
  cmd->add_option("--out", o->out, "output folder: episode.jsonl, summary.json, timing.json, run.json, arrangement.png")
      ->check(nonEmptyPath());
  cmd->add_flag("--force", o->force, "write into an existing non-empty folder");
  cmd->add_flag("--save-frames", o->save_frames, "also write every observation under OUT/frames/");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress line per action");
  cmd->add_option("--video", o->video.video,
                  "also write the episode as an MP4 video, one frame per observation (and a contact sheet)")
      ->check(nonEmptyPath());
  addVideoFlags(cmd, &o->video);
  cmd->callback([run, o] { *run = [o] { return runEpisodeCommand(*o); }; });
}

}  // namespace singulate::cli
