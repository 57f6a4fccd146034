#include "sim/training/registration_trial.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/random.h"
#include "sim/world/item_placement.h"
#include "sim/world/oracle.h"
#include "sim/world/scene.h"
#include "sim/world/scene_camera.h"

namespace singulate::sim {
namespace {

constexpr const char* kSpecFile = "<registration trial>";

// Seed streams of a trial (see the header).
constexpr std::uint64_t kSceneStream = 1;
constexpr std::uint64_t kNoiseStream = 2;
constexpr std::uint64_t kSegmentationStream = 3;

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}


// Pixels of a frame labelled `item` that have a depth reading.
int pixelsWithDepth(const Frame& frame, int item) {
  int n = 0;
  for (int v = 0; v < frame.labels.rows; ++v)
    for (int u = 0; u < frame.labels.cols; ++u)
      n += frame.labels.at<std::uint16_t>(v, u) == item && frame.depthAt(u, v) > 0;
  return n;
}

// Height of an item's highest vertex, metres, base frame.
double itemTop(const World& world, int item) {
  return maxAlong(meshVertices(world.itemType(item)), world.item(item).X_BM, Eigen::Vector3d::UnitZ());
}

}  // namespace

void RegistrationTrialSpec::validate(Problems* p) const {
  p->check(!item_type.empty(), kSpecFile, "item_type", "is empty");
  p->check(neighbour_gap_m > 0 && std::isfinite(neighbour_gap_m), kSpecFile, "neighbour_gap_m",
           fmt::format("must be positive, got {}", neighbour_gap_m));
  p->check(
      std::abs(neighbour_offset_rad) <= M_PI_2, kSpecFile, "neighbour_offset_rad",
      fmt::format("must be within [-pi/2, pi/2] (the side the item moves away from), got {}", neighbour_offset_rad));
  p->check(std::isfinite(dx_m) && std::isfinite(dy_m), kSpecFile, "dx_m",
           fmt::format("the translation must be finite, got ({}, {})", dx_m, dy_m));
  p->check(std::abs(dyaw_rad) < M_PI, kSpecFile, "dyaw_rad", fmt::format("must be within (-pi, pi), got {}", dyaw_rad));
}

std::string neighbourType(const RegistrationTrialSpec& spec) {
  return spec.neighbour_type.empty() ? defaultNeighbourType(spec.item_type) : spec.neighbour_type;
}

Eigen::Isometry3d plannedMotion(const RegistrationTrialSpec& spec, const Eigen::Isometry3d& X_BM) {
  const Eigen::Vector3d p_B = X_BM.translation();
  return Eigen::Translation3d(Eigen::Vector3d(spec.dx_m, spec.dy_m, 0.0) + p_B) *
         Eigen::AngleAxisd(spec.dyaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-p_B);
}

RegistrationTrial makeRegistrationTrial(const ScenarioSpec& base, const RegistrationTrialSpec& spec,
                                        const perception::SegmentationConfig& segmentation, ItemLibrary& library) {
  Problems problems;
  spec.validate(&problems);
  if (!spec.item_type.empty()) {
    problems.check(library.has(spec.item_type), kSpecFile, "item_type",
                   fmt::format("unknown item type '{}'", spec.item_type));
  }
  if (spec.with_neighbour) {
    problems.check(library.has(neighbourType(spec)), kSpecFile, "neighbour_type",
                   fmt::format("unknown item type '{}'", neighbourType(spec)));
  }
  problems.throwIfAny();

  RegistrationTrial trial;
  trial.spec = spec;

  // The item alone, settled. Reach does not matter here: no arm moves.
  ScenarioSpec scenario = base;
  scenario.name = "registration_trial";
  scenario.items = {{spec.item_type, 1}};
  scenario.pile.require_reachable = false;
  scenario.noise.enabled = spec.noise;
  auto start = std::chrono::steady_clock::now();
  std::unique_ptr<Scene> scene = Scene::build(scenario, deriveSeed(spec.seed, kSceneStream), library);
  World& world = scene->world();
  trial.item_id = 1;
  trial.X_BM_before = world.item(trial.item_id).X_BM;
  const Eigen::Isometry3d X_BM_planned = plannedMotion(spec, trial.X_BM_before) * trial.X_BM_before;

  // The neighbour, beside the item on the side it moves away from.
  if (spec.with_neighbour) {
    const Eigen::Vector2d t(spec.dx_m, spec.dy_m);
    const Eigen::Vector2d away = t.norm() > 0 ? Eigen::Vector2d(-t / t.norm()) : Eigen::Vector2d(-1.0, 0.0);
    const Eigen::Vector2d d = Eigen::Rotation2Dd(spec.neighbour_offset_rad) * away;
    const ItemType& type = library.get(neighbourType(spec));
    // Beyond the item's farthest point on that side in either of its poses.
    const Eigen::Vector3d d_B(d.x(), d.y(), 0.0);
    const std::vector<Eigen::Vector3d> item_M = meshVertices(world.itemType(trial.item_id));
    const double reach = std::max(maxAlong(item_M, trial.X_BM_before, d_B), maxAlong(item_M, X_BM_planned, d_B));
    const Eigen::Isometry3d X_BN =
        besidePose(type, reach, trial.X_BM_before.translation(), d_B, spec.neighbour_gap_m, world.tableTop());
    trial.neighbour_id = world.addItem(type, X_BN);
    trial.X_BN_before = world.item(trial.neighbour_id).X_BM;
  }
  trial.build_s = secondsSince(start);

  // Before frame, teleport, after frame. The camera is made once every item is in the world.
  start = std::chrono::steady_clock::now();
  SceneCamera camera(*scene);
  RandomGenerator noise(deriveSeed(spec.seed, kNoiseStream));
  trial.before = camera.capture(noise);
  world.setItemPose(trial.item_id, X_BM_planned);
  trial.X_BM_after = world.item(trial.item_id).X_BM;
  if (trial.neighbour_id) trial.X_BN_after = world.item(trial.neighbour_id).X_BM;
  trial.after = camera.capture(noise);
  trial.render_s = secondsSince(start);
  trial.true_motion_B = trial.X_BM_after * trial.X_BM_before.inverse();

  const std::string outside = Scene::checkPile(world, scenario);
  if (!outside.empty()) {
    trial.status = RegistrationTrialStatus::kOutOfWorkspace;
    trial.reason = "after the motion " + outside;
    return trial;
  }

  // Both frames segmented; the target is the before unit that holds most of the item.
  start = std::chrono::steady_clock::now();
  RandomGenerator rng(deriveSeed(spec.seed, kSegmentationStream));
  const perception::SegmentationResult seg_before = perception::segmentScene(trial.before, segmentation, rng);
  const perception::SegmentationResult seg_after = perception::segmentScene(trial.after, segmentation, rng);
  trial.segment_s = secondsSince(start);
  for (const auto* seg : {&seg_before, &seg_after}) {
    if (seg->status != perception::SegmentationStatus::kOk) {
      trial.status = RegistrationTrialStatus::kSegmentationFailed;
      trial.reason =
          fmt::format("the {} frame did not segment: {}", seg == &seg_before ? "before" : "after", seg->reason);
      return trial;
    }
  }
  trial.before_scene = seg_before.scene;
  trial.after_scene = seg_after.scene;
  const OracleConfig oracle;
  const auto [unit_before, pixels_before] = unitHoldingMostOf(trial.before, trial.before_scene, trial.item_id);
  const auto [unit_after, pixels_after] = unitHoldingMostOf(trial.after, trial.after_scene, trial.item_id);
  if (pixels_before < oracle.min_pixels_per_item || pixels_after < oracle.min_pixels_per_item) {
    trial.status = RegistrationTrialStatus::kItemNotSeen;
    trial.reason = fmt::format(
        "the item covers {} pixels of a before unit and {} of an after unit (fewer than {}); it shows {} and {} pixels "
        "with depth in the frames, {:.1f} mm above the table at most",
        pixels_before, pixels_after, oracle.min_pixels_per_item, pixelsWithDepth(trial.before, trial.item_id),
        pixelsWithDepth(trial.after, trial.item_id), 1000.0 * (itemTop(world, trial.item_id) - world.tableTop()));
    return trial;
  }
  trial.target_unit_id = unit_before;
  const perception::SpatialUnit& unit = *trial.before_scene.find(unit_before);
  trial.target_unit_items = itemsInPixels(trial.before.labels, unit.pixel_indices, oracle);
  for (const perception::SpatialUnit& u : trial.before_scene.units) {
    const std::vector<int> held = itemsInPixels(trial.before.labels, u.pixel_indices, oracle);
    trial.item_units_before += std::count(held.begin(), held.end(), trial.item_id) > 0;
  }

  // Where the item's seen points are: the centroid of the unit's points labelled with it.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < unit.size(); ++k) {
    const int i = unit.pixel_indices[static_cast<std::size_t>(k)];
    if (trial.before.labels.at<std::uint16_t>(i / trial.before.labels.cols, i % trial.before.labels.cols) !=
        trial.item_id)
      continue;
    sum += unit.points_B.row(k).transpose();
    ++n;
  }
  trial.item_centroid_B = sum / n;
  trial.reason =
      fmt::format("the item is unit {} of {} before the motion", trial.target_unit_id, trial.before_scene.units.size());
  return trial;
}

RegistrationError registrationError(const RegistrationTrial& trial, const Eigen::Isometry3d& motion_B) {
  RegistrationError e;
  const Eigen::Vector3d& c = trial.item_centroid_B;
  e.translation_m = (motion_B * c - trial.true_motion_B * c).norm();
  const Eigen::AngleAxisd residual(motion_B.linear().transpose() * trial.true_motion_B.linear());
  e.rotation_deg = std::abs(residual.angle()) * 180.0 / M_PI;
  return e;
}

std::string toString(RegistrationTrialStatus status) {
  switch (status) {
    case RegistrationTrialStatus::kOk:
      return "ok";
    case RegistrationTrialStatus::kSegmentationFailed:
      return "segmentation_failed";
    case RegistrationTrialStatus::kItemNotSeen:
      return "item_not_seen";
    case RegistrationTrialStatus::kOutOfWorkspace:
      return "out_of_workspace";
  }
  return "unknown";
}

}  // namespace singulate::sim
