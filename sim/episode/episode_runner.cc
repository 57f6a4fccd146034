#include "sim/episode/episode_runner.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/file_io.h"
#include "common/hash.h"
#include "common/paths.h"
#include "common/random.h"
#include "decision/strategy.h"
#include "frame/frame_io.h"
#include "perception/likelihood_model.h"
#include "sim/episode/arrangement_picture.h"
#include "sim/pr2/simulated_pr2.h"
#include "sim/world/oracle.h"
#include "sim/world/scene.h"

#ifndef SINGULATE_VERSION
#define SINGULATE_VERSION "unknown"
#endif

namespace singulate::sim {
namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path.string(), "--out", "cannot write the file");
}

// The EpisodeResult of an episode cut short, counted like PileInteraction::run().
decision::EpisodeResult partialResult(const std::vector<decision::ActionRecord>& records, int observations,
                                      double clock_s, double perception_time_per_observation_s,
                                      const std::string& error) {
  decision::EpisodeResult r;
  r.status = decision::EpisodeStatus::kFailed;
  r.reason = "simulation error: " + error;
  r.actions = records;
  for (const decision::ActionRecord& a : records) {
    const bool done = a.robot_report.status == ActionStatus::kDone;
    if (!done) ++r.failed_actions;
    if (a.kind == decision::ActionKind::kPush && done) ++r.pushes;
    if (a.kind == decision::ActionKind::kGrasp && done) ++r.grasp_attempts;
    if (a.counted) ++r.items_counted;
  }
  r.observations = observations;
  r.units_remaining = -1;  // unknown: the last action's observation never came
  r.robot_clock_s = clock_s;
  r.perception_time_s = observations * perception_time_per_observation_s;
  r.robot_time_s = r.robot_clock_s + r.perception_time_s;
  return r;
}

}  // namespace

std::string softwareVersion() { return SINGULATE_VERSION; }

std::string portableScenarioFile(const ScenarioSpec& spec) {
  const std::filesystem::path file(spec.file);
  if (!file.is_absolute()) return spec.file;
  std::error_code ec;
  const auto data = std::filesystem::weakly_canonical(dataDir(), ec);
  const auto canonical = std::filesystem::weakly_canonical(file, ec);
  const auto rel = canonical.lexically_relative(data);
  if (!ec && !rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return spec.file;
}

std::string progressLine(const decision::ActionRecord& r, const ActionTruth& truth) {
  std::string line = fmt::format("[{}] {} unit {} ({} pts, {} true item{})", r.step, decision::toString(r.kind),
                                 r.target_unit_id, r.target_points, truth.target_item_ids.size(),
                                 truth.target_item_ids.size() == 1 ? "" : "s");
  if (r.robot_report.status != ActionStatus::kDone) line += " FAILED: " + r.robot_report.reason;
  if (r.push_evaluation) {
    const perception::PushEvaluation& e = *r.push_evaluation;
    line += fmt::format(" moved {:.1f} cm {:.0f} deg score {:.2f}", 100.0 * e.translation_m, e.rotation_deg,
                        e.best_score);
  }
  if (r.push_ratio) line += fmt::format(" ratio {:.2f}", *r.push_ratio);
  if (r.kind == decision::ActionKind::kPush) line += fmt::format(" acc {:.2f}", r.target_after.ratio);
  if (truth.outcome) line += fmt::format(" -> {}", metrics::toString(*truth.outcome));
  line += fmt::format(" (truly moved {} item{})", truth.moved_item_ids.size(), truth.moved_item_ids.size() == 1 ? "" : "s");
  line += fmt::format(" [{}] | clock {:.1f} s", decision::toString(r.target_fate), r.robot_clock_s);
  return line;
}

EpisodeRun runEpisode(const ScenarioSpec& spec, std::uint64_t seed, const decision::InteractionConfig& config,
                      const EpisodeOptions& options) {
  EpisodeRun run;
  const std::unique_ptr<decision::Strategy> strategy = decision::makeStrategy(config);
  const perception::LikelihoodModel model = decision::loadLikelihoodModel(config);

  // The pile, the robot and the three seed streams.
  const auto build_start = std::chrono::steady_clock::now();
  auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
  run.build_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  SimulatedPr2 pr2(*scene, spec.manipulation, deriveSeed(seed, kEpisodeNoiseStream));
  RandomGenerator rng(deriveSeed(seed, kEpisodeDecisionStream));

  // Ground truth around the loop: the decorated robot and the observer.
  WallTimer timer;
  GroundTruthRobot robot(pr2, scene->world(), timer);
  const std::filesystem::path& out = options.out_dir;
  std::optional<EpisodeVideo> video;
  if (!options.video.video.empty() || !options.video.contact_sheet.empty()) video.emplace(options.video, config);
  auto on_action = [&](const decision::ActionRecord& record, const ActionTruth& truth) {
    nlohmann::ordered_json line = decision::toJson(record);
    line["truth"] = toJson(truth);
    run.jsonl.push_back(line.dump());
    if (options.progress) spdlog::info("{}", progressLine(record, truth));
    if (video) {
      timer.mark(&EpisodeWallTimes::runner_s);
      video->onAction(record, truth);
      timer.mark(&EpisodeWallTimes::video_s);
    }
  };
  auto on_observation = [&](int index, const Frame& frame, const perception::SceneState& scene) {
    if (options.save_frames && !out.empty()) writeFrame(frame, out / "frames" / fmt::format("{:04d}", index));
    if (video) {
      timer.mark(&EpisodeWallTimes::runner_s);
      video->onObservation(index, frame, scene);
      timer.mark(&EpisodeWallTimes::video_s);
    }
  };
  GroundTruthObserver observer(scene->world(), robot, timer, config.perception.push_evaluation.matching, on_action,
                               on_observation);

  // The episode.
  decision::PileInteraction loop(config, *strategy, model, robot, rng, &observer);
  const double clock_start_s = pr2.clockSeconds();
  try {
    run.result = loop.run();
  } catch (const SimulationError& e) {
    // A blow-up ends the episode; what was done so far is still an episode to report.
    run.simulation_error = e.what();
    run.result = partialResult(observer.records(), observer.observations(), pr2.clockSeconds() - clock_start_s,
                               config.perception_time_per_observation_s, run.simulation_error);
    spdlog::warn("simulation error after {} actions: {}", run.result.actions.size(), run.simulation_error);
  }
  timer.mark(&EpisodeWallTimes::other_s);

  // Lost items (vii): off the table or out of the workspace, and not delivered.
  const std::vector<int> placed = itemsInArea(scene->world(), pr2.arrangementSlots());
  for (int id : lostItems(scene->world(), spec)) {
    if (std::find(placed.begin(), placed.end(), id) == placed.end()) run.lost_item_ids.push_back(id);
  }

  // Items neither arranged nor lost: still in the workspace when the loop stopped, e.g. units
  // the camera never made out (too few points) or left alone at the workspace's edge.
  for (const ItemState& item : scene->world().items()) {
    const bool accounted = std::find(placed.begin(), placed.end(), item.id) != placed.end() ||
                           std::find(run.lost_item_ids.begin(), run.lost_item_ids.end(), item.id) !=
                               run.lost_item_ids.end();
    if (!accounted) run.left_on_table_item_ids.push_back(item.id);
  }

  // Table II.
  run.truth.actual_items = scene->world().itemCount();
  run.truth.items_lost = static_cast<int>(run.lost_item_ids.size());
  run.truth.grasps = observer.grasps();
  run.truth.counted = run.result.items_counted;
  run.truth.pushes = run.result.pushes;
  run.truth.robot_clock_s = run.result.robot_clock_s;
  run.truth.observations = run.result.observations;
  run.row = metrics::computeTable2Row(run.truth, config.perception_time_per_observation_s);

  // summary.json: deterministic, no wall-clock times.
  nlohmann::ordered_json& s = run.summary;
  s["software_version"] = softwareVersion();
  s["scenario"] = {{"name", spec.name}, {"file", portableScenarioFile(spec)}};
  s["seed"] = seed;
  s["strategy"] = config.strategy;
  s["config_hash"] = decision::configHash(config);
  s["likelihood_model_hash"] = fileHashHex(decision::likelihoodModelPath(config));
  s["status"] = decision::toString(run.result.status);
  s["status_reason"] = run.result.reason;
  s["simulation_error"] = !run.simulation_error.empty();
  s["table2"] = metrics::toJson(run.row);
  s["in_arrangement_area"] = placed;
  s["lost_item_ids"] = run.lost_item_ids;
  s["left_on_table_item_ids"] = run.left_on_table_item_ids;
  // What was left and where, so a user can tell an item never seen from one out of reach.
  nlohmann::ordered_json left = nlohmann::ordered_json::array();
  for (const ItemState& item : scene->world().items()) {
    if (std::find(run.left_on_table_item_ids.begin(), run.left_on_table_item_ids.end(), item.id) ==
        run.left_on_table_item_ids.end()) {
      continue;
    }
    const Eigen::Vector3d p_B = item.X_BM.translation();
    left.push_back({{"id", item.id},
                    {"type", item.type},
                    {"position_B", {std::round(p_B.x() * 1e4) / 1e4, std::round(p_B.y() * 1e4) / 1e4,
                                    std::round(p_B.z() * 1e4) / 1e4}}});
  }
  s["left_on_table"] = left;
  s["episode"] = decision::toJson(run.result);
  s["pile"] = {{"attempts", scene->pileReport().attempts}, {"accepted_sub_seed", scene->pileReport().accepted_sub_seed}};
  s["config"] = decision::toJson(config);
  timer.mark(&EpisodeWallTimes::runner_s);

  // The output folder.
  if (!out.empty()) {
    std::string jsonl;
    for (const std::string& line : run.jsonl) jsonl += line + "\n";
    writeText(out / "episode.jsonl", jsonl);
    writeText(out / "summary.json", run.summary.dump(2) + "\n");
    if (options.arrangement_picture) {
      writeArrangementPicture(*scene, pr2.arrangementSlots(), spec.manipulation.arrangement_spacing_m, placed,
                              out / "arrangement.png");
    }
    timer.mark(&EpisodeWallTimes::runner_s);
  }
  // The video's end after the episode's own files: a sheet that cannot be written loses nothing else.
  if (video) {
    video->finish(decision::toString(run.result.status) + ": " + run.result.reason);
    run.video_frames = video->framesWritten();
    timer.mark(&EpisodeWallTimes::video_s);
  }
  if (!out.empty()) {
    nlohmann::ordered_json timing = toJson(timer.times());
    timing["build_s"] = run.build_wall_s;
    // Robot-time steps the arm spent simulated and kinematic (ManipulationConfig::kinematic_free_moves).
    timing["physics_steps"] = pr2.simulatedSteps();
    timing["kinematic_steps"] = pr2.kinematicSteps();
    timing["physics_steps_by_phase"] = pr2.simulatedStepsByPhase();
    writeText(out / "timing.json", timing.dump(2) + "\n");
  }
  run.wall = timer.times();
  return run;
}

}  // namespace singulate::sim
