// `singulate render`: what the PR2's head Kinect sees of a seeded pile, written as
// a frame folder (rgb.png, depth.png, labels.png, camera.yaml) plus cloud.pcd and a
// colourised depth preview.
#include <fmt/format.h>
#include <pcl/io/pcd_io.h>

#include <chrono>

#include "common/random.h"
#include "frame/frame_io.h"
#include "frame/point_cloud.h"
#include "sim/render/depth_preview.h"
#include "sim/world/scene_camera.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/scenario_loading.h"

namespace singulate::cli {
namespace {

// Stream of the scene seed that feeds the sensor noise (the pile uses streams 0, 1, ...).
constexpr std::uint64_t kRenderNoiseStream = 1000;

struct RenderOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  bool no_noise = false;
  std::string out;
  bool force = false;
};

int runRender(const RenderOptions& o) {
  sim::ScenarioSpec spec = loadScenarioOrDefault(o.scenario);
  if (o.no_noise) spec.noise.enabled = false;
  prepareOutputDir(o.out, o.force);
  const std::uint64_t seed = o.seed.value_or(spec.seed);
  auto scene = sim::Scene::build(spec, seed, sim::ItemLibrary::shipped());
  sim::SceneCamera camera(*scene);

  const auto start = std::chrono::steady_clock::now();
  RandomGenerator rng(deriveSeed(seed, kRenderNoiseStream));
  const Frame frame = camera.capture(rng);
  const double render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  writeFrame(frame, o.out);
  const auto cloud = organizedCloud(frame);
  if (pcl::io::savePCDFileBinary((std::filesystem::path(o.out) / "cloud.pcd").string(), *cloud) != 0) {
    throw InputError(o.out, "--out", "cannot write cloud.pcd");
  }
  sim::writeDepthPreview(frame, std::filesystem::path(o.out) / "depth_preview.png");
  const auto visible = sim::visibleLabels(frame.labels);
  fmt::print("items placed {}, items visible {}, render time {:.1f} ms -> {}\n", scene->world().itemCount(),
             visible.size(), render_ms, o.out);
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, Run* run) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render the head Kinect's view of a seeded pile into a frame folder");
  cmd->add_option("--scenario", o->scenario, "scenario YAML file (default: the embedded default)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", o->seed, "pile seed (default: the scenario's seed)")->check(seedCheck());
  cmd->add_flag("--no-noise", o->no_noise, "ideal depth and colour (no Kinect noise)");
  cmd->add_option("--out", o->out, "output folder (must be new or empty)")->required()->check(nonEmptyPath());
  cmd->add_flag("--force", o->force, "write into an existing non-empty folder");
  cmd->callback([run, o] { *run = [o] { return runRender(*o); }; });
}

}  // namespace singulate::cli
