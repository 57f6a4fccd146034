// Episode benchmark: the wall time of one adaptive episode on paper_b,
// split into physics (push/grasp/place motions), observe (arm retract + Kinect
// render), perception (segmentation, push evaluation), planning and the runner's
// bookkeeping; and simulated robot time per counted item against wall time per
// counted item; the same episode with its video. Plus one head-Kinect capture of the same pile, to tell the render
// part of "observe" from the retract motion.
//
//   episode_bench [--benchmark_filter=...]   # env SINGULATE_EPISODE_MAX_ACTIONS caps the episode
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/paths.h"
#include "common/random.h"
#include "decision/episode_config.h"
#include "sim/episode/episode_runner.h"
#include "sim/world/scene_camera.h"

namespace singulate::sim {
namespace {

void BM_AdaptiveEpisodePaperB(benchmark::State& state) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_b.yaml"));
  std::vector<std::string> overrides = {"strategy=adaptive"};
  if (const char* cap = std::getenv("SINGULATE_EPISODE_MAX_ACTIONS")) overrides.push_back(std::string("max_actions=") + cap);
  const decision::InteractionConfig config = decision::loadInteractionConfig("", overrides);
  EpisodeOptions options;
  options.progress = false;
  options.arrangement_picture = false;
  EpisodeRun run;
  for (auto _ : state) run = runEpisode(spec, spec.seed, config, options);
  const double counted = std::max(1, run.row.counted);
  state.counters["actions"] = static_cast<double>(run.result.actions.size());
  state.counters["counted"] = run.row.counted;
  state.counters["physics_s"] = run.wall.physics_s;
  state.counters["observe_s"] = run.wall.observe_s;
  state.counters["perception_s"] = run.wall.perception_s;
  state.counters["planning_s"] = run.wall.planning_s;
  state.counters["runner_s"] = run.wall.runner_s;
  state.counters["other_s"] = run.wall.other_s;
  state.counters["build_s"] = run.build_wall_s;
  state.counters["robot_min_per_item"] = run.row.minutes_per_counted;
  state.counters["wall_min_per_item"] = (run.wall.total() + run.build_wall_s) / 60.0 / counted;
  state.SetLabel(decision::toString(run.result.status) +
                 (run.simulation_error.empty() ? "" : " (simulation error)"));
}
BENCHMARK(BM_AdaptiveEpisodePaperB)->Unit(benchmark::kSecond)->Iterations(1);

// The same episode written as a video and contact sheet: what a video costs per
// observation (drawing, H.264 encoding, thumbnails), and its share of the episode's wall.
void BM_AdaptiveEpisodePaperBWithVideo(benchmark::State& state) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_b.yaml"));
  std::vector<std::string> overrides = {"strategy=adaptive"};
  if (const char* cap = std::getenv("SINGULATE_EPISODE_MAX_ACTIONS"))
    overrides.push_back(std::string("max_actions=") + cap);
  const decision::InteractionConfig config = decision::loadInteractionConfig("", overrides);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "singulate_video_bench";
  std::filesystem::create_directories(dir);
  EpisodeOptions options;
  options.progress = false;
  options.arrangement_picture = false;
  options.video.video = dir / "episode.mp4";
  options.video.contact_sheet = dir / "episode_steps.png";
  EpisodeRun run;
  for (auto _ : state) run = runEpisode(spec, spec.seed, config, options);
  const double observations = std::max(1, run.result.observations);
  state.counters["observations"] = observations;
  state.counters["video_ms_per_observation"] = 1000.0 * run.wall.video_s / observations;
  state.counters["video_share_of_wall"] = run.wall.video_s / std::max(1e-9, run.wall.total());
  state.counters["video_MB"] = static_cast<double>(std::filesystem::file_size(options.video.video)) / 1e6;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_AdaptiveEpisodePaperBWithVideo)->Unit(benchmark::kSecond)->Iterations(1);

void BM_HeadKinectCapturePaperB(benchmark::State& state) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_b.yaml"));
  auto scene = Scene::build(spec, spec.seed, ItemLibrary::shipped());
  SceneCamera camera(*scene);
  RandomGenerator rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(camera.capture(rng));
  state.SetLabel("render + Kinect noise, 640x480");
}
BENCHMARK(BM_HeadKinectCapturePaperB)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
}  // namespace singulate::sim

BENCHMARK_MAIN();
