// `singulate replay EPISODE_DIR`: runs a recorded episode again, from the inputs its
// run.json names, to draw its video (and contact sheet, and optionally its frames). An
// episode is byte-deterministic for the same inputs and build, so the replay is the
// episode; it refuses when the build, scenario, config or likelihood model differs
// from the record, and checks afterwards that it reproduced episode.jsonl and
// summary.json byte for byte (exit 1 when not). Nothing in EPISODE_DIR is changed
// except the video and sheet, which go there by default.
#include <fmt/format.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>

#include "common/error.h"
#include "common/file_io.h"
#include "decision/episode_config.h"
#include "sim/episode/episode_runner.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/run_provenance.h"
#include "tools/singulate/scenario_loading.h"
#include "tools/singulate/video_options.h"

namespace singulate::cli {
namespace {
namespace fs = std::filesystem;

struct ReplayOptions {
  std::string episode_dir;
  VideoFlags video;
  std::string frames_out;
  bool force = false;
  bool quiet = false;
};

// A folder under the system's temporary folder, removed with its contents at scope exit.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "singulate-replay-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw InputError(pattern, "", "cannot create a temporary folder");
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

nlohmann::json readSummary(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  try {
    nlohmann::json j = nlohmann::json::parse(readInputFile(file, "episode summary"));
    for (const char* field : {"config_hash", "likelihood_model_hash"}) {
      if (!j.contains(field) || !j[field].is_string())
        throw InputError(file.string(), field, "missing or not a string");
    }
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

// Moves a file, across file systems too (the scratch folder may be on another).
void moveFile(const fs::path& from, const fs::path& to, const std::string& flag) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (!ec) return;
  ec.clear();
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError(to.string(), flag, "cannot write: " + ec.message());
}

// The first line where two texts differ (1-based), 0 when they are equal.
int firstDifferentLine(const std::string& a, const std::string& b) {
  if (a == b) return 0;
  int line = 1;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()) && a[i] == b[i]; ++i) line += a[i] == '\n';
  return line;
}

int replayCommand(const ReplayOptions& o) {
  const fs::path dir = o.episode_dir;
  const RunProvenance recorded = readRunProvenance(dir);
  const nlohmann::json summary = readSummary(dir);
  const fs::path run_json = dir / "run.json";

  // The same build, scenario, config and model, or no replay.
  if (recorded.executable_hash != executableHash()) {
    throw InputError(run_json.string(), "executable_hash",
                     fmt::format("the episode was run by another build ({}; this binary is {}): replay it with the "
                                 "binary that ran it",
                                 recorded.executable_hash, executableHash()));
  }
  if (recorded.data_dir != canonicalDataDir()) {
    throw InputError(run_json.string(), "data_dir",
                     fmt::format("the episode read its robot, items and models from {}; this binary reads {} "
                                 "(set SINGULATE_DATA_DIR={} to replay it)",
                                 recorded.data_dir, canonicalDataDir(), recorded.data_dir));
  }
  if (!summary.contains("seed") || summary["seed"] != recorded.seed) {
    throw InputError(run_json.string(), "seed",
                     fmt::format("{} does not match summary.json's seed {}", recorded.seed,
                                 summary.contains("seed") ? summary["seed"].dump() : "(missing)"));
  }
  if (!recorded.scenario_file.empty() && !fs::exists(recorded.scenario_file)) {
    throw InputError(run_json.string(), "scenario_file", "'" + recorded.scenario_file + "' no longer exists");
  }
  const std::string scenario_hash = scenarioHash(recorded.scenario_file);
  if (scenario_hash != recorded.scenario_hash) {
    throw InputError(run_json.string(), "scenario_hash",
                     fmt::format("the scenario {} changed since the episode ran (hash {} recorded, {} now)",
                                 recorded.scenario_file.empty() ? "<embedded default>" : recorded.scenario_file,
                                 recorded.scenario_hash, scenario_hash));
  }
  const decision::InteractionConfig config = decision::loadInteractionConfig(recorded.config_file, recorded.overrides);
  const std::string config_hash = decision::configHash(config);
  if (config_hash != summary["config_hash"].get<std::string>()) {
    throw InputError((dir / "summary.json").string(), "config_hash",
                     fmt::format("the config differs from the one the episode ran with (hash {} recorded, {} from "
                                 "{} and the recorded overrides now): has the config file changed?",
                                 summary["config_hash"].get<std::string>(), config_hash,
                                 recorded.config_file.empty() ? "the defaults" : recorded.config_file));
  }
  const std::string model_hash = hashHex(readInputFile(decision::likelihoodModelPath(config), "likelihood model"));
  if (model_hash != summary["likelihood_model_hash"].get<std::string>()) {
    throw InputError((dir / "summary.json").string(), "likelihood_model_hash",
                     fmt::format("the likelihood model {} changed since the episode ran (hash {} recorded, {} now)",
                                 decision::likelihoodModelPath(config).string(),
                                 summary["likelihood_model_hash"].get<std::string>(), model_hash));
  }

  // Outputs: the video beside the episode by default; frames into a new or empty folder.
  VideoFlags flags = o.video;
  if (flags.video.empty()) flags.video = (dir / "episode.mp4").string();
  const sim::EpisodeVideoConfig video = videoConfig(flags, "--out", o.force);
  std::error_code ec;
  if (!o.frames_out.empty() && fs::exists(o.frames_out, ec) &&
      (!fs::is_directory(o.frames_out, ec) || !fs::is_empty(o.frames_out, ec))) {
    throw InputError(o.frames_out, "--save-frames", "exists and is not an empty folder");
  }

  sim::ScenarioSpec spec = loadScenarioOrDefault(recorded.scenario_file);
  if (!recorded.scenario_file.empty()) spec.file = recorded.scenario_as_given;  // as summary.json names it
  // Everything is written in a scratch folder first and moved into place once the replay
  // is known to be the episode.
  TemporaryFolder scratch;
  sim::EpisodeOptions options;
  options.out_dir = scratch.path() / "episode";
  fs::create_directories(options.out_dir);
  options.save_frames = !o.frames_out.empty();
  options.progress = !o.quiet;
  options.video = video;
  options.video.video = scratch.path() / "episode.mp4";
  options.video.contact_sheet = scratch.path() / "episode_steps.png";
  const sim::EpisodeRun run = sim::runEpisode(spec, recorded.seed, config, options);

  // The replay must be the episode: the same log and summary, byte for byte.
  for (const char* name : {"episode.jsonl", "summary.json"}) {
    const std::string original = readInputFile(dir / name, "episode output");
    const std::string again = readInputFile(options.out_dir / name, "replayed output");
    if (const int line = firstDifferentLine(original, again)) {
      std::fprintf(stderr, "replay diverged from the recorded episode: %s differs from line %d on; no video written\n",
                   (dir / name).c_str(), line);
      return 1;
    }
  }
  moveFile(options.video.video, video.video, "--out");
  moveFile(options.video.contact_sheet, video.contact_sheet, "--contact-sheet");
  if (!o.frames_out.empty()) {
    fs::create_directories(o.frames_out, ec);
    fs::copy(options.out_dir / "frames", o.frames_out, fs::copy_options::recursive, ec);
    if (ec) throw InputError(o.frames_out, "--save-frames", "cannot write the frames: " + ec.message());
  }
  fmt::print("-> {} ({} frames), {}\n", video.video.string(), run.video_frames, video.contact_sheet.string());
  return 0;
}

}  // namespace

void addReplayCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Run a recorded episode again (same build and inputs) and write its video and contact sheet");
  cmd->add_option("EPISODE_DIR", o->episode_dir,
                  "an episode folder: `singulate run --out` or a batch's episodes/SCENARIO/STRATEGY/NNNN")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->video.video, "the video, .mp4 (default: EPISODE_DIR/episode.mp4)")->check(nonEmptyPath());
  addVideoFlags(cmd, &o->video);
  cmd->add_option("--save-frames", o->frames_out, "also write every observation as a frame folder under this folder")
      ->check(nonEmptyPath());
  cmd->add_flag("--force", o->force, "replace an existing video or contact sheet");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress line per action");
  cmd->callback([run, o] { *run = [o] { return replayCommand(*o); }; });
}

}  // namespace singulate::cli
