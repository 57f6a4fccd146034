// `singulate push` and `singulate grasp`: one primitive on a settled seeded pile.
// Observes, segments, plans on the chosen unit (default: the smallest), executes
// on the simulated PR2, observes again, and writes before/ and after/ frame
// folders plus result.json (plan, execution, ground truth).
#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/random.h"
#include "frame/frame_io.h"
#include "perception/segmentation.h"
#include "planning/grasp_planner.h"
#include "planning/push_planner.h"
#include "sim/pr2/simulated_pr2.h"
#include "sim/world/oracle.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/scenario_loading.h"

namespace singulate::cli {
namespace {

using nlohmann::ordered_json;

struct PrimitiveOptions {
  std::string scenario;
  std::optional<std::uint64_t> seed;
  std::optional<int> target;
  std::string out;
  bool force = false;
};

ordered_json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

int smallestUnit(const perception::SceneState& scene) {
  int best = 0;
  double area = 1e9;
  for (const auto& u : scene.units) {
    if (u.footprint_area_m2 < area) {
      area = u.footprint_area_m2;
      best = u.id;
    }
  }
  return best;
}

const char* statusName(ActionStatus s) { return s == ActionStatus::kDone ? "done" : "failed"; }

int runPrimitive(const PrimitiveOptions& o, bool is_push) {
  const sim::ScenarioSpec spec = loadScenarioOrDefault(o.scenario);
  prepareOutputDir(o.out, o.force);
  const std::uint64_t seed = o.seed.value_or(spec.seed);
  auto scene = sim::Scene::build(spec, seed, sim::ItemLibrary::shipped());
  sim::SimulatedPr2 robot(*scene, scene->spec().manipulation, deriveSeed(seed, 1000));
  RandomGenerator rng(deriveSeed(seed, 2000));

  const Frame before = robot.observe();
  const auto segmentation = perception::segmentScene(before, perception::SegmentationConfig{}, rng);
  if (segmentation.status != perception::SegmentationStatus::kOk || segmentation.scene.units.empty()) {
    throw InputError(spec.file, "", "no spatial unit to act on: " + segmentation.reason);
  }
  const int target = o.target.value_or(smallestUnit(segmentation.scene));
  const perception::SpatialUnit* unit = segmentation.scene.find(target);
  if (!unit) {
    throw InputError("<cli>", "--target",
                     fmt::format("no unit {} (the scene has units 1..{})", target, segmentation.scene.units.size()));
  }
  const std::vector<int> true_items = sim::itemsInPixels(before.labels, unit->pixel_indices);
  const auto states_before = scene->world().items();

  ordered_json out;
  out["scenario"] = spec.name;
  out["seed"] = seed;
  out["primitive"] = is_push ? "push" : "grasp";
  out["target"] = {{"unit", target}, {"points", unit->size()}, {"footprint_area_m2", unit->footprint_area_m2},
                   {"centroid_B", vec(unit->centroid_B)}};
  const double clock0 = robot.clockSeconds();
  std::vector<int> lifted;
  if (is_push) {
    const auto planned = planning::planPush(segmentation.scene, target, planning::PushPlannerConfig{}, {}, &robot);
    if (planned.status != planning::PlanStatus::kOk) throw InputError("<cli>", "--target", "no push: " + planned.reason);
    const PushPlan& p = planned.plan;
    out["plan"] = {{"start_B", vec(p.start_B)}, {"direction_B", vec(p.direction_B)}, {"approach_m", p.approach_m},
                   {"length_m", p.length_m}, {"forward_clearance_m", p.forward_clearance_m},
                   {"backward_clearance_m", p.backward_clearance_m}};
    const ActionReport r = robot.push(p);
    out["execution"] = {{"status", statusName(r.status)}, {"reason", r.reason}, {"duration_s", r.duration_s}};
  } else {
    const GraspPlan p = planning::planGrasp(segmentation.scene, target, planning::GraspPlannerConfig{},
                                            robot.maxGripperOpening());
    out["plan"] = {{"grasp_B", vec(p.grasp_B)}, {"closing_yaw_rad", p.closing_yaw_rad},
                   {"pregrasp_height_m", p.pregrasp_height_m}, {"unit_width_m", p.unit_width_m},
                   {"wider_than_gripper", p.wider_than_gripper}};
    const GraspReport r = robot.grasp(p);
    lifted = sim::itemsLifted(scene->world(), states_before);
    out["execution"] = {{"status", statusName(r.status)}, {"reason", r.reason},
                        {"fingertip_gap_m", r.fingertip_gap_m}, {"holding", r.holding}};
    if (r.holding) {
      const PlaceReport placed = robot.place();
      out["place"] = {{"status", statusName(placed.status)}, {"reason", placed.reason}, {"delivered", placed.delivered}};
    }
  }
  const Frame after = robot.observe();
  out["execution"]["robot_time_s"] = robot.clockSeconds() - clock0;

  // Ground truth: for inspection only; the plan above never saw it.
  std::vector<int> moved;
  for (const auto& b : states_before) {
    if ((scene->world().item(b.id).X_BM.translation() - b.X_BM.translation()).norm() > 0.005) moved.push_back(b.id);
  }
  out["ground_truth"] = {{"items_in_target", true_items},
                         {"items_moved", moved},
                         {"items_lifted", lifted},
                         {"items_in_arrangement_area", sim::itemsInArea(scene->world(), robot.arrangementSlots())},
                         {"items_lost", sim::lostItems(scene->world(), spec)}};
  writeFrame(before, std::filesystem::path(o.out) / "before");
  writeFrame(after, std::filesystem::path(o.out) / "after");
  const std::string text = out.dump(2);
  std::ofstream(std::filesystem::path(o.out) / "result.json") << text << "\n";
  std::printf("%s\n", text.c_str());
  return 0;
}

void addPrimitive(CLI::App& app, Run* run, const char* name, const char* help, bool is_push) {
  auto o = std::make_shared<PrimitiveOptions>();
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->add_option("--scenario", o->scenario, "scenario YAML file (default: the embedded default)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", o->seed, "pile seed (default: the scenario's seed)")->check(seedCheck());
  cmd->add_option("--target", o->target, "spatial unit id in the first observation (default: the smallest)");
  cmd->add_option("--out", o->out, "output folder (must be new or empty)")->required()->check(nonEmptyPath());
  cmd->add_flag("--force", o->force, "write into an existing non-empty folder");
  cmd->callback([run, o, is_push] { *run = [o, is_push] { return runPrimitive(*o, is_push); }; });
}

}  // namespace

void addPrimitiveCommands(CLI::App& app, Run* run) {
  addPrimitive(app, run, "push", "Plan and execute one push on a seeded pile; write before/after frames and JSON", true);
  addPrimitive(app, run, "grasp", "Plan and execute one grasp (and place) on a seeded pile; write frames and JSON", false);
}

}  // namespace singulate::cli
