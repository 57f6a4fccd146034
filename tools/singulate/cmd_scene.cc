// `singulate scene` builds and settles a scene and prints its items;
// `singulate scenario check` validates a scenario file and lists every problem.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "tools/singulate/commands.h"
#include "tools/singulate/scenario_loading.h"
#include "sim/world/scene.h"

namespace singulate::cli {
namespace {

struct SceneOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  bool json = false;
};

nlohmann::ordered_json poseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {{"xyz", {p.x(), p.y(), p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

int runScene(const SceneOptions& o) {
  const sim::ScenarioSpec spec = loadScenarioOrDefault(o.scenario);
  const std::uint64_t seed = o.seed.value_or(spec.seed);
  const auto start = std::chrono::steady_clock::now();
  auto scene = sim::Scene::build(spec, seed, sim::ItemLibrary::shipped());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& report = scene->pileReport();
  const auto items = scene->world().items();

  if (o.json) {
    nlohmann::ordered_json out;
    out["scenario"] = spec.name;
    out["file"] = spec.file;
    out["seed"] = seed;
    out["pile_attempts"] = report.attempts;
    out["settle_time_s"] = report.settle_time_s;
    out["robot"] = {{"urdf", spec.robot.urdf.string()}, {"torso_lift", spec.robot.torso_lift},
                    {"head_pan", spec.robot.head_pan}, {"head_tilt", spec.robot.head_tilt}};
    out["items"] = nlohmann::ordered_json::array();
    for (const auto& s : items) out["items"].push_back({{"id", s.id}, {"type", s.type}, {"pose", poseJson(s.X_BM)}});
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  fmt::print("scenario {} ({}), seed {}\n", spec.name, spec.file, seed);
  fmt::print("robot {}: torso lift {:.3f} m, head pan {:.3f} rad, tilt {:.3f} rad\n", scene->robotModel().name(),
             spec.robot.torso_lift, spec.robot.head_pan, spec.robot.head_tilt);
  fmt::print("table top at {:.3f} m, centre ({:.3f}, {:.3f}), size {:.2f} x {:.2f} m\n", spec.table.height,
             spec.table.centre.x(), spec.table.centre.y(), spec.table.size.x(), spec.table.size.y());
  fmt::print("pile: {} items settled in {:.2f} s simulated ({} attempt{}), {:.2f} s wall\n", items.size(),
             report.settle_time_s, report.attempts, report.attempts == 1 ? "" : "s", wall_s);
  fmt::print("{:>3}  {:<16} {:>8} {:>8} {:>8}   {}\n", "id", "type", "x [m]", "y [m]", "z [m]", "quaternion wxyz");
  for (const auto& s : items) {
    const Eigen::Vector3d p = s.X_BM.translation();
    const Eigen::Quaterniond q(s.X_BM.linear());
    fmt::print("{:>3}  {:<16} {:>8.4f} {:>8.4f} {:>8.4f}   [{:.4f}, {:.4f}, {:.4f}, {:.4f}]\n", s.id, s.type, p.x(),
               p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
  }
  return 0;
}

int runCheck(const std::string& file) {
  auto problems = sim::checkScenarioFile(file);
  if (problems.empty()) {
    // What `scene` loads beyond the file itself: the URDF, its joints, the item meshes.
    try {
      sim::Scene::checkResources(sim::loadScenario(file), sim::ItemLibrary::shipped());
    } catch (const InputError& e) {
      problems = e.problems();
    }
  }
  if (problems.empty()) {
    fmt::print("{}: ok\n", file);
    return 0;
  }
  for (const auto& p : problems) std::fprintf(stderr, "error: %s\n", p.str().c_str());
  std::fprintf(stderr, "%zu problem%s in %s\n", problems.size(), problems.size() == 1 ? "" : "s", file.c_str());
  return 2;
}

}  // namespace

void addSceneCommands(CLI::App& app, Run* run) {
  auto options = std::make_shared<SceneOptions>();
  CLI::App* scene = app.add_subcommand("scene", "Build and settle a scene; print its items and their poses");
  scene->add_option("--scenario", options->scenario, "scenario YAML file (default: the embedded default)")
      ->check(CLI::ExistingFile);
  scene->add_option("--seed", options->seed, "pile seed (default: the scenario's seed)")->check(seedCheck());
  scene->add_flag("--json", options->json, "print JSON instead of a table");
  scene->callback([run, options] { *run = [options] { return runScene(*options); }; });

  CLI::App* scenario = app.add_subcommand("scenario", "Scenario files");
  scenario->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  CLI::App* check = scenario->add_subcommand("check", "Validate a scenario file and list every problem");
  check->add_option("file", *file, "scenario YAML file")->required();
  check->callback([run, file] { *run = [file] { return runCheck(*file); }; });
}

}  // namespace singulate::cli
