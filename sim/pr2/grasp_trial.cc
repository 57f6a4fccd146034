#include "sim/pr2/grasp_trial.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "common/random.h"
#include "sim/pr2/simulated_pr2.h"
#include "sim/world/item_placement.h"
#include "sim/world/oracle.h"
#include "sim/world/scene.h"

namespace singulate::sim {
namespace {

constexpr const char* kSpecFile = "<grasp trial>";

// Gap of the touching neighbour of kTouchingPair: apart, so nothing is in contact at the
// start, and closer than segmentation's cluster tolerance.
constexpr double kTouchingGapM = 0.001;

// Seed streams of a trial (see the header).
constexpr std::uint64_t kSceneStream = 1;
constexpr std::uint64_t kNoiseStream = 2;
constexpr std::uint64_t kSegmentationStream = 3;

std::string neighbourTypeOf(const GraspTrialSpec& spec) {
  return spec.neighbour_type.empty() ? defaultNeighbourType(spec.item_type) : spec.neighbour_type;
}

// Bearings of the neighbours from the item, from its narrowest horizontal axis n.
std::vector<Eigen::Vector3d> neighbourBearings(const GraspTrialSpec& spec, const Eigen::Vector3d& n_B) {
  const double sign = spec.flip_side ? -1.0 : 1.0;
  const Eigen::Vector3d long_B = Eigen::Vector3d::UnitZ().cross(n_B);
  switch (spec.layout) {
    case GraspTrialLayout::kAlone:
      return {};
    case GraspTrialLayout::kAcrossNarrow:
      return {sign * n_B};
    case GraspTrialLayout::kAlongLong:
      return {sign * long_B};
    case GraspTrialLayout::kBothNarrow:
      return {n_B, -n_B};
    case GraspTrialLayout::kTouchingPair:
      return {sign * n_B, long_B};
  }
  return {};
}

// Plans a grasp of trial->target_unit_id on `scene`, executes it and records what the
// grasp lifted and where its descents stopped.
void planAndGrasp(World& world, SimulatedPr2& robot, const perception::SceneState& scene,
                  const planning::GraspPlannerConfig& planner, GraspTrial* trial_out) {
  GraspTrial& trial = *trial_out;
  trial.plan = planning::planGrasp(scene, trial.target_unit_id, planner, robot.maxGripperOpening());
  const perception::SpatialUnit& unit = *scene.find(trial.target_unit_id);
  trial.plan_centre_off_material = true;
  for (Eigen::Index i = 0; i < unit.points_B.rows(); ++i) {
    if ((unit.points_B.row(i).head<2>().transpose() - trial.plan.grasp_B.head<2>()).norm() < 0.005) {
      trial.plan_centre_off_material = false;
    }
  }
  const auto before = world.items();
  trial.report = robot.grasp(trial.plan);
  trial.lifted_item_ids = itemsLifted(world, before);
  trial.landings = robot.lastGraspLandings();
  for (const std::string& landing : trial.landings) {
    for (int id : trial.neighbour_ids) {
      if (landing.find(fmt::format("touches item {} (", id)) != std::string::npos) trial.landed_on_neighbour = true;
    }
  }
  if (trial.spec.place && trial.counted()) {
    const Eigen::Vector2d slot_B = robot.arrangementSlots().at(static_cast<std::size_t>(robot.nextSlot()));
    std::optional<Eigen::Vector2d> set_down_B;
    robot.setReleaseObserver([&] { set_down_B = world.item(trial.item_id).X_BM.translation().head<2>(); });
    trial.place_report = robot.place();
    robot.setReleaseObserver(nullptr);
    trial.placed = set_down_B.has_value();
    if (set_down_B) trial.place_drift_m = (world.item(trial.item_id).X_BM.translation().head<2>() - *set_down_B).norm();
    Eigen::Vector3d centre_M = Eigen::Vector3d::Zero();
    const std::vector<Eigen::Vector3d> vertices_M = meshVertices(world.itemType(trial.item_id));
    for (const Eigen::Vector3d& v : vertices_M) centre_M += v / static_cast<double>(vertices_M.size());
    trial.place_offset_m = ((world.item(trial.item_id).X_BM * centre_M).head<2>() - slot_B).norm();
  }
  std::string landed;
  for (const std::string& l : trial.landings) landed += "; descent stopped: " + l;
  trial.reason = fmt::format("{}; fingertip gap {:.1f} mm, {} item(s) lifted{}",
                             trial.report.status == ActionStatus::kDone ? "done" : trial.report.reason,
                             1000.0 * trial.report.fingertip_gap_m, trial.lifted_item_ids.size(), landed);
  if (trial.placed)
    trial.reason +=
        fmt::format("; placed, came to rest {:.1f} mm from where it was set down, centre {:.1f} mm from the slot's",
                    1000.0 * trial.place_drift_m, 1000.0 * trial.place_offset_m);
}

}  // namespace

void GraspTrialSpec::validate(Problems* p) const {
  p->check(!item_type.empty(), kSpecFile, "item_type", "is empty");
  p->check(neighbour_gap_m >= 0.005 && neighbour_gap_m <= 0.1, kSpecFile, "neighbour_gap_m",
           fmt::format("must be in [0.005, 0.1] m, got {}", neighbour_gap_m));
}

GraspTrialSpec graspTrialSpecForSeed(const std::string& item_type, GraspTrialLayout layout, int seed) {
  GraspTrialSpec spec;
  spec.item_type = item_type;
  spec.layout = layout;
  spec.neighbour_gap_m = 0.010 + 0.0005 * (seed % 21);
  spec.flip_side = seed % 2 == 1;
  spec.seed = static_cast<std::uint64_t>(seed);
  return spec;
}

GraspTrial runGraspTrial(const ScenarioSpec& base, const GraspTrialSpec& spec,
                         const perception::SegmentationConfig& segmentation,
                         const planning::GraspPlannerConfig& planner, ItemLibrary& library) {
  Problems problems;
  spec.validate(&problems);
  if (!spec.item_type.empty()) {
    problems.check(library.has(spec.item_type), kSpecFile, "item_type",
                   fmt::format("unknown item type '{}'", spec.item_type));
  }
  if (spec.layout != GraspTrialLayout::kAlone) {
    problems.check(library.has(neighbourTypeOf(spec)), kSpecFile, "neighbour_type",
                   fmt::format("unknown item type '{}'", neighbourTypeOf(spec)));
  }
  problems.throwIfAny();

  GraspTrial trial;
  trial.spec = spec;
  ScenarioSpec scenario = base;
  scenario.name = "grasp_trial";
  scenario.items = {{spec.item_type, 1}};
  scenario.noise.enabled = spec.noise;
  std::unique_ptr<Scene> scene = Scene::build(scenario, deriveSeed(spec.seed, kSceneStream), library);
  World& world = scene->world();
  trial.item_id = 1;
  if (spec.on_side) {
    const ItemType& type = world.itemType(trial.item_id);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X.translation() = world.item(trial.item_id).X_BM.translation();
    // The lowest rotated vertex 1 mm above the table top.
    X.translation().z() = world.tableTop() +
                          maxAlong(meshVertices(type), Eigen::Isometry3d(X.linear()), -Eigen::Vector3d::UnitZ()) +
                          0.001;
    world.setItemPose(trial.item_id, X);
    world.step(static_cast<int>(std::ceil(1.0 / world.physics().time_step)));
  }

  // The neighbours, then half a second for them to settle.
  const Eigen::Isometry3d X_BM = world.item(trial.item_id).X_BM;
  const std::vector<Eigen::Vector3d> item_M = meshVertices(world.itemType(trial.item_id));
  const Eigen::Vector3d n_B = narrowestHorizontalAxis(item_M, X_BM);
  for (const Eigen::Vector3d& d_B : neighbourBearings(spec, n_B)) {
    const ItemType& type = library.get(neighbourTypeOf(spec));
    const bool touching = spec.layout == GraspTrialLayout::kTouchingPair && trial.neighbour_ids.empty();
    trial.neighbour_ids.push_back(
        world.addItem(type, besidePose(type, maxAlong(item_M, X_BM, d_B), X_BM.translation(), d_B,
                                       touching ? kTouchingGapM : spec.neighbour_gap_m, world.tableTop())));
  }
  if (!trial.neighbour_ids.empty()) world.step(static_cast<int>(std::ceil(0.5 / world.physics().time_step)));

  trial.item_axis_elevation_deg =
      std::asin(std::min(1.0, std::abs(world.item(trial.item_id).X_BM.linear().col(2).z()))) * 180.0 / M_PI;

  // The robot is made once every item is in the world: its camera uploads their meshes.
  SimulatedPr2 robot(*scene, ManipulationConfig{}, deriveSeed(spec.seed, kNoiseStream));
  const Frame frame = robot.observe();
  RandomGenerator rng(deriveSeed(spec.seed, kSegmentationStream));
  const perception::SegmentationResult seg = perception::segmentScene(frame, segmentation, rng);
  if (seg.status != perception::SegmentationStatus::kOk) {
    trial.status = GraspTrialStatus::kSegmentationFailed;
    trial.reason = "the frame did not segment: " + seg.reason;
    return trial;
  }
  const OracleConfig oracle;
  const auto [unit_id, pixels] = unitHoldingMostOf(frame, seg.scene, trial.item_id);
  if (pixels < oracle.min_pixels_per_item) {
    trial.status = GraspTrialStatus::kItemNotSeen;
    trial.reason =
        fmt::format("the item covers {} pixels of a unit (fewer than {})", pixels, oracle.min_pixels_per_item);
    return trial;
  }
  trial.target_unit_id = unit_id;
  trial.target_unit_items = itemsInPixels(frame.labels, seg.scene.find(unit_id)->pixel_indices, oracle);
  // A neighbour in the target unit is part of what is grasped, not a neighbour to avoid.
  std::erase_if(trial.neighbour_ids, [&](int id) {
    return std::find(trial.target_unit_items.begin(), trial.target_unit_items.end(), id) !=
           trial.target_unit_items.end();
  });

  planAndGrasp(world, robot, seg.scene, planner, &trial);
  return trial;
}

GraspTrial runPileGraspTrial(const ScenarioSpec& pile, std::uint64_t seed, int pick, PileTarget target,
                             const perception::SegmentationConfig& segmentation,
                             const planning::GraspPlannerConfig& planner, ItemLibrary& library) {
  GraspTrial trial;
  trial.spec.seed = seed;
  trial.spec.noise = pile.noise.enabled;
  std::unique_ptr<Scene> scene = Scene::build(pile, seed, library);
  World& world = scene->world();
  SimulatedPr2 robot(*scene, ManipulationConfig{}, deriveSeed(seed, kNoiseStream));
  const Frame frame = robot.observe();
  RandomGenerator rng(deriveSeed(seed, kSegmentationStream));
  const perception::SegmentationResult seg = perception::segmentScene(frame, segmentation, rng);
  if (seg.status != perception::SegmentationStatus::kOk) {
    trial.status = GraspTrialStatus::kSegmentationFailed;
    trial.reason = "the frame did not segment: " + seg.reason;
    return trial;
  }
  const OracleConfig oracle;
  std::vector<std::pair<int, std::vector<int>>> candidates;  // (unit, its items)
  for (const perception::SpatialUnit& u : seg.scene.units) {
    std::vector<int> items = itemsInPixels(frame.labels, u.pixel_indices, oracle);
    const bool single = items.size() == 1;
    if (single == (target == PileTarget::kSingleItemUnit) && !items.empty()) candidates.emplace_back(u.id, items);
  }
  if (pick >= static_cast<int>(candidates.size())) {
    trial.status = GraspTrialStatus::kItemNotSeen;
    trial.reason = fmt::format("only {} of the {} units show {}", candidates.size(), seg.scene.units.size(),
                               target == PileTarget::kSingleItemUnit ? "exactly one item" : "several items");
    return trial;
  }
  const auto& [unit_id, items] = candidates[static_cast<std::size_t>(pick)];
  trial.target_unit_id = unit_id;
  trial.target_unit_items = items;
  trial.item_id = items.size() == 1 ? items[0] : 0;
  trial.spec.item_type = trial.item_id ? world.item(trial.item_id).type : "several";
  for (const ItemState& it : world.items())
    if (std::find(items.begin(), items.end(), it.id) == items.end()) trial.neighbour_ids.push_back(it.id);
  planAndGrasp(world, robot, seg.scene, planner, &trial);
  return trial;
}

std::string toString(GraspTrialLayout layout) {
  switch (layout) {
    case GraspTrialLayout::kAlone:
      return "alone";
    case GraspTrialLayout::kAcrossNarrow:
      return "across_narrow";
    case GraspTrialLayout::kAlongLong:
      return "along_long";
    case GraspTrialLayout::kBothNarrow:
      return "both_narrow";
    case GraspTrialLayout::kTouchingPair:
      return "touching_pair";
  }
  return "unknown";
}

std::string toString(GraspTrialStatus status) {
  switch (status) {
    case GraspTrialStatus::kOk:
      return "ok";
    case GraspTrialStatus::kSegmentationFailed:
      return "segmentation_failed";
    case GraspTrialStatus::kItemNotSeen:
      return "item_not_seen";
  }
  return "unknown";
}

}  // namespace singulate::sim
