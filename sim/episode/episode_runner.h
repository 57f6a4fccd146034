#pragma once
// One episode of the arrangement task: scenario + seed + strategy +
// config. Builds the pile, runs the core's pile-interaction loop on the simulated
// PR2, labels every grasp from ground truth (paper Table I) and computes the Table
// II row. Optionally writes an output folder:
//
//   episode.jsonl     one line per action: the core's ActionRecord plus "truth"
//                     (true item ids and types of the target, lifted ids, Table I outcome)
//   summary.json      Table II row, scenario, seed, strategy, config and its hash,
//                     likelihood model hash, software version, episode status
//   timing.json       wall times (never in the two files above, which are
//                     byte-identical for the same inputs and build)
//   arrangement.png   the final arrangement seen from straight above (Fig. 8 analogue)
//   frames/NNNN/      every observation as a frame folder (save_frames only)
//
// The video and contact sheet (EpisodeOptions::video) go where their paths say.
//
// Seeds: pile from `seed`; Kinect noise deriveSeed(seed, 1000); the core's
// decision generator deriveSeed(seed, 2000).

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "decision/episode_config.h"
#include "decision/pile_interaction.h"
#include "metrics/table2.h"
#include "sim/episode/episode_video.h"
#include "sim/episode/ground_truth_observer.h"
#include "sim/robot/manipulation_config.h"
#include "sim/scenario/scenario.h"

namespace singulate::sim {

/// Seed streams of an episode (the pile uses the seed itself).
inline constexpr std::uint64_t kEpisodeNoiseStream = 1000;
inline constexpr std::uint64_t kEpisodeDecisionStream = 2000;

struct EpisodeOptions {
  std::filesystem::path out_dir;  ///< empty: write nothing; else must be prepared by the caller
  bool save_frames = false;       ///< write every observation under out_dir/frames/
  bool arrangement_picture = true;  ///< write out_dir/arrangement.png
  bool progress = true;           ///< one spdlog info line per action
  /// The episode's video and contact sheet (episode_video.h); nothing when both paths are
  /// empty. Neither changes the episode: they only read what the loop reports.
  EpisodeVideoConfig video;
};

/// Everything an episode produced.
struct EpisodeRun {
  decision::EpisodeResult result;
  metrics::EpisodeGroundTruth truth;
  metrics::Table2Row row;
  std::vector<std::string> jsonl;  ///< episode.jsonl lines, without newlines
  nlohmann::ordered_json summary;  ///< summary.json
  std::vector<int> lost_item_ids;  ///< (vii)
  /// Items neither in the arrangement area nor lost: on the table in the workspace at the end
  /// (a "complete" episode has these when the camera did not make an item out).
  std::vector<int> left_on_table_item_ids;
  EpisodeWallTimes wall;           ///< wall time split
  double build_wall_s = 0.0;       ///< pile generation and settling, wall seconds
  /// Set when the physics blew up mid-episode (SimulationError): the episode ends there,
  /// result is rebuilt from the actions completed so far with status kFailed, and the
  /// summary and files are still written.
  std::string simulation_error;
  int video_frames = 0;  ///< pictures written into the video (0 without one)
};

/// Runs one episode. `seed` overrides spec.seed for the pile. Throws InputError for a
/// bad config or model file, SimulationError when the pile cannot be built; a blow-up
/// during the episode is reported in EpisodeRun::simulation_error instead.
EpisodeRun runEpisode(const ScenarioSpec& spec, std::uint64_t seed, const decision::InteractionConfig& config,
                      const EpisodeOptions& options = {});

/// The scenario's file as written into summaries: relative to the data directory when
/// it is inside it (so summaries do not depend on the checkout's location).
std::string portableScenarioFile(const ScenarioSpec& spec);

/// One progress line, e.g. "[12] push unit 3 (854 pts) ratio 1.40 acc 2.10 | clock 83.2 s".
std::string progressLine(const decision::ActionRecord& record, const ActionTruth& truth);

/// The software version compiled in (CMake PROJECT_VERSION).
std::string softwareVersion();

}  // namespace singulate::sim
