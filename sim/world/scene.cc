#include "sim/world/scene.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>
#include <mutex>

#include "common/paths.h"
#include "common/random.h"
#include "robot/robot_interface.h"

namespace singulate::sim {
namespace {

// A resting-like random orientation: one of the six faces down (axis-aligned
// tumble), a uniform yaw, and a small tilt, so items land flat instead of
// tumbling off the pile as fully random orientations do.
Eigen::Matrix3d randomRestingRotation(RandomGenerator& rng) {
  static const Eigen::Vector3d kFaceAxes[] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI * rng.uniform01(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto face = rng.uniformInt(0, 5);
  if (face > 0) {
    const double angle = face <= 4 ? M_PI_2 * static_cast<double>(face) : M_PI;
    R = R * Eigen::AngleAxisd(angle, kFaceAxes[face % 2]).toRotationMatrix();
  }
  const double tilt = 0.15 * rng.normal();
  return Eigen::AngleAxisd(tilt, Eigen::Vector3d(rng.normal(), rng.normal(), 0).normalized()).toRotationMatrix() * R;
}

std::shared_ptr<const RobotModel> loadRobotModel(const std::filesystem::path& urdf) {
  // Parsed once per file per process: scenes are built many times in a batch.
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const RobotModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[urdf.string()];
  if (!slot) slot = std::make_shared<const RobotModel>(RobotModel::fromFile(urdf));
  return slot;
}

// Highest point of the items already in the world within `radius` of `xy` (their
// bounding spheres), or the table top where there are none.
double surfaceHeightAt(const World& world, const Eigen::Vector2d& xy, double radius) {
  double top = world.tableTop();
  for (const ItemState& s : world.items()) {
    const double r = world.itemType(s.id).bounding_radius;
    const Eigen::Vector3d p = s.X_BM.translation();
    if ((p.head<2>() - xy).norm() < r + radius) top = std::max(top, p.z() + r);
  }
  return top;
}

// Drops the items one at a time onto the growing pile, each from just above what
// is already there, so spawned bodies never interpenetrate and nothing falls far.
void dropItems(World* world, const std::vector<const ItemType*>& order, const ScenarioSpec& spec, RandomGenerator& rng) {
  const int drop_steps = static_cast<int>(std::ceil(spec.pile.drop_interval / spec.physics.time_step));
  for (const ItemType* type : order) {
    const double radius = spec.pile.spread * std::sqrt(rng.uniform01());
    const double angle = 2 * M_PI * rng.uniform01();
    const Eigen::Vector2d xy = spec.pile.centre + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
    X_BM.linear() = randomRestingRotation(rng);
    const double r = type->bounding_radius;
    X_BM.translation() << xy, surfaceHeightAt(*world, xy, r) + r + spec.pile.drop_height;
    world->addItem(*type, X_BM);
    world->step(drop_steps);
  }
}

}  // namespace

std::string Scene::checkPile(const World& world, const ScenarioSpec& spec) {
  for (const ItemState& s : world.items()) {
    const Eigen::Vector3d p = s.X_BM.translation();
    const Eigen::Vector2d d = (p.head<2>() - spec.table.centre).cwiseAbs();
    if ((d.array() > 0.5 * spec.table.size.array()).any()) {
      return fmt::format("item {} ({}) fell off the table at ({:.3f}, {:.3f}, {:.3f})", s.id, s.type, p.x(), p.y(), p.z());
    }
    if (p.z() < spec.table.height) {
      return fmt::format("item {} ({}) is below the table top at z={:.3f}", s.id, s.type, p.z());
    }
    if (!spec.workspace.contains(p)) {
      return fmt::format("item {} ({}) is outside the workspace at ({:.3f}, {:.3f}, {:.3f})", s.id, s.type, p.x(), p.y(),
                         p.z());
    }
  }
  return {};
}

std::string Scene::checkReach(const World& world, const ArmKinematics& arm) {
  // A grasp 2 cm above the table and its pre-grasp pose at the default height above it, as
  // the grasp planner plans them (the yaw hardly matters: the wrist roll is continuous).
  constexpr double kGraspHeight = 0.02;
  const Eigen::Isometry3d X_TB = world.robot()->linkPose(kPr2ArmBaseLink).inverse();
  for (const ItemState& s : world.items()) {
    const Eigen::Vector3d p = s.X_BM.translation();
    const Eigen::Vector3d grasp_B(p.x(), p.y(), world.tableTop() + kGraspHeight);
    const std::string why = whyTopDownPosesUnreachable(
        arm, X_TB, {{"pre-grasp pose", grasp_B + Eigen::Vector3d(0, 0, kDefaultPregraspHeightM)}, {"grasp", grasp_B}}, 0.0,
        Eigen::VectorXd::Zero(arm.dof()));
    if (!why.empty()) {
      return fmt::format("item {} ({}) settled beyond the arm's top-down reach at ({:.3f}, {:.3f}, {:.3f}): {}", s.id,
                         s.type, p.x(), p.y(), p.z(), why);
    }
  }
  return {};
}

void Scene::checkResources(const ScenarioSpec& spec, ItemLibrary& library) {
  std::shared_ptr<const RobotModel> robot;
  try {
    robot = loadRobotModel(dataPath(spec.robot.urdf));
  } catch (const InputError& e) {
    throw InputError(spec.file, "robot.urdf", fmt::format("cannot load the robot: {}", e.what()));
  }
  Problems problems;
  for (const auto& [name, value] : spec.robotJoints()) {
    const std::string field = name == "torso_lift_joint"  ? "robot.torso_lift"
                              : name == "head_pan_joint"  ? "robot.head_pan"
                              : name == "head_tilt_joint" ? "robot.head_tilt"
                                                          : "robot.joints." + name;
    if (!robot->hasJoint(name) || !robot->joints()[static_cast<std::size_t>(robot->jointIndex(name))].movable()) {
      problems.add(spec.file, field,
                   fmt::format("the robot ({}) has no movable joint '{}'", spec.robot.urdf.string(), name));
      continue;
    }
    const JointSpec& joint = robot->joints()[static_cast<std::size_t>(robot->jointIndex(name))];
    problems.check(!joint.hasLimits() || (value >= joint.lower && value <= joint.upper), spec.file, field,
                   fmt::format("must be within the joint limits [{}, {}], got {}", joint.lower, joint.upper, value));
    problems.check(joint.hasLimits() || std::abs(value) <= 100, spec.file, field,
                   fmt::format("must be in [-100, 100] rad, got {}", value));
  }
  for (std::size_t i = 0; i < spec.items.size(); ++i) {
    try {
      library.get(spec.items[i].type);
    } catch (const InputError& e) {
      problems.add(spec.file, fmt::format("items[{}].type", i),
                   "cannot load item type '" + spec.items[i].type + "': " + e.what());
    }
  }
  problems.throwIfAny();
}

std::unique_ptr<Scene> Scene::build(const ScenarioSpec& spec, std::uint64_t seed, ItemLibrary& library) {
  std::unique_ptr<Scene> scene(new Scene());
  scene->spec_ = spec;
  scene->report_.seed = seed;
  checkResources(spec, library);
  scene->robot_model_ = loadRobotModel(dataPath(spec.robot.urdf));
  std::vector<const ItemType*> items;
  for (const ItemCount& item : spec.items) {
    for (int c = 0; c < item.count; ++c) items.push_back(&library.get(item.type));
  }

  std::unique_ptr<ArmKinematics> arm;
  if (spec.pile.require_reachable) arm = std::make_unique<ArmKinematics>(*scene->robot_model_, kPr2ArmBaseLink, kPr2ToolLink);
  const int steps_max = static_cast<int>(std::ceil(spec.pile.settle_time_max / spec.physics.time_step));
  const int rest_steps = static_cast<int>(std::ceil(spec.pile.rest_duration / spec.physics.time_step));
  for (int attempt = 0; attempt < spec.pile.max_attempts; ++attempt) {
    const std::uint64_t sub_seed = deriveSeed(seed, static_cast<std::uint64_t>(attempt));
    RandomGenerator rng(sub_seed);
    // Spawn order is shuffled so that the scenario's list order does not decide who lands on top.
    std::vector<const ItemType*> order = items;
    for (std::size_t i = order.size(); i > 1; --i) {
      std::swap(order[i - 1], order[static_cast<std::size_t>(rng.uniformInt(0, static_cast<std::int64_t>(i) - 1))]);
    }
    auto world = std::make_unique<World>(spec.physics, spec.table);
    world->addRobot(*scene->robot_model_, dataPath(spec.robot.urdf).string(), spec.robotJoints(),
                    spec.lockedRobotJoints());
    // Drop the items, then step until every item has been at rest for rest_duration.
    int at_rest_for = 0, steps = 0;
    std::string rejection;
    try {
      dropItems(world.get(), order, spec, rng);
      while (steps < steps_max && at_rest_for < rest_steps) {
        world->step();
        ++steps;
        bool all_rest = true;
        for (const ItemState& s : world->items()) {
          if (!s.sleeping && (s.v_B.norm() > spec.pile.rest_linear_speed || s.w_B.norm() > spec.pile.rest_angular_speed)) {
            all_rest = false;
            break;
          }
        }
        at_rest_for = all_rest ? at_rest_for + 1 : 0;
      }
      if (at_rest_for < rest_steps) rejection = fmt::format("did not settle within {} s", spec.pile.settle_time_max);
    } catch (const SimulationError& e) {
      rejection = std::string("blew up while settling: ") + e.what();
    }
    if (rejection.empty()) rejection = checkPile(*world, spec);
    if (rejection.empty() && arm) rejection = checkReach(*world, *arm);
    scene->report_.attempts = attempt + 1;
    if (rejection.empty()) {
      scene->report_.accepted_sub_seed = sub_seed;
      scene->report_.settle_time_s = world->time();
      scene->world_ = std::move(world);
      return scene;
    }
    spdlog::info("{}: seed {} pile attempt {} rejected ({}); regenerating from the next sub-seed", spec.file, seed,
                 attempt + 1, rejection);
    scene->report_.rejections.push_back(rejection);
  }
  throw InputError(spec.file, "pile",
                   fmt::format("no acceptable pile in {} attempts for seed {}; last: {}", spec.pile.max_attempts, seed,
                               scene->report_.rejections.back()));
}

}  // namespace singulate::sim
