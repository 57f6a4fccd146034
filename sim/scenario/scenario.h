#pragma once
// A scenario: everything needed to build one simulated workcell — table, items,
// pile placement, robot pose, camera, physics. Parsed and validated once into
// a read-only spec; the World holds what changes.
//
// All positions are in the robot base frame B (base_footprint: x forward, z up), metres.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"
#include "frame/camera.h"
#include "sim/render/kinect_noise.h"
#include "sim/robot/manipulation_config.h"
#include "sim/scenario/physics_config.h"

namespace singulate::sim {

struct TableSpec {
  Eigen::Vector2d centre{0.75, -0.1};  ///< table-top centre (x, y), metres
  Eigen::Vector2d size{0.8, 1.2};      ///< extent along x and y, metres
  double height = 0.75;                ///< table-top height above the floor, metres
  double thickness = 0.04;             ///< metres
  double friction = 0.9;
};

/// Most items a pile may hold: building and settling a pile grows faster than its item
/// count, and a table-top pile beyond this does not fit the reach of one arm.
inline constexpr int kMaxPileItems = 40;
/// Most physics steps one pile build may take when every attempt fails (a few minutes of
/// CPU at 40 items); the shipped scenarios need at most a tenth of it.
inline constexpr double kMaxPileBuildSteps = 500000;

struct ItemCount {
  std::string type;  ///< name of an item type in the object library
  int count = 1;
};

struct PileSpec {
  Eigen::Vector2d centre{0.6, -0.15};  ///< (x, y) on the table, metres
  double spread = 0.05;                ///< radius of the spawn disc, metres
  double drop_height = 0.01;           ///< gap between the pile below and a spawned item's bounding sphere, metres
  double drop_interval = 0.3;          ///< simulated seconds between dropping one item and the next
  double settle_time_max = 6.0;        ///< simulated seconds to wait for the pile to come to rest
  double rest_linear_speed = 0.005;    ///< m/s below which an item counts as at rest
  double rest_angular_speed = 0.05;    ///< rad/s below which an item counts as at rest
  double rest_duration = 0.25;         ///< seconds every item must stay at rest
  int max_attempts = 20;               ///< regenerations from successive sub-seeds before giving up
  /// Reject a pile in which an item settled where the right arm cannot grasp it top-down:
  /// items that rolled off the pile (up to 27 cm from its centre, to x = 0.85 m) were beyond
  /// the reach from the start, and the episode could never finish.
  bool require_reachable = true;
};

/// Axis-aligned box in the base frame where items may be: outside it an item is lost.
struct WorkspaceBox {
  Eigen::Vector3d min{0.35, -0.65, 0.70};
  Eigen::Vector3d max{1.15, 0.45, 1.30};
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

struct RobotPoseSpec {
  std::filesystem::path urdf = "assets/pr2/pr2.urdf";  ///< relative to the data folder, or absolute
  double torso_lift = 0.2;  ///< metres
  double head_pan = 0.0;    ///< rad
  double head_tilt = 1.0;   ///< rad, positive looks down
  /// Build every joint but the right arm's and its fingers rigid at its scenario position:
  /// the torso, head and left arm never move in an episode, and their 10 motor-held joints
  /// would be about 40 % of the cost of a physics step. Without islands_by_contact, the rigid
  /// base's large box keeps the whole pile in the arm's island, awake.
  bool lock_unused_joints = true;
  /// Further joint positions by name; a scenario's `joints` override these. The
  /// defaults are the PR2's usual tuck, which keeps both arms out of the camera's view.
  std::map<std::string, double> joints = {
      {"r_shoulder_pan_joint", -0.023593}, {"r_shoulder_lift_joint", 1.10728}, {"r_upper_arm_roll_joint", -1.556688},
      {"r_elbow_flex_joint", -2.124408},   {"r_forearm_roll_joint", -1.4175},  {"r_wrist_flex_joint", -1.8417},
      {"r_wrist_roll_joint", 0.21436},     {"l_shoulder_pan_joint", 0.06024},  {"l_shoulder_lift_joint", 1.248526},
      {"l_upper_arm_roll_joint", 1.78907}, {"l_elbow_flex_joint", -1.683386},  {"l_forearm_roll_joint", -1.734342},
      {"l_wrist_flex_joint", -0.096214},   {"l_wrist_roll_joint", -0.086441}};
};

struct ScenarioSpec {
  std::string file;      ///< where it was read from ("<embedded default>" for the default)
  std::string name = "default";
  std::uint64_t seed = 1;
  TableSpec table;
  std::vector<ItemCount> items;
  PileSpec pile;
  WorkspaceBox workspace;
  RobotPoseSpec robot;
  CameraIntrinsics camera;
  KinectNoiseConfig noise;  ///< synthetic Kinect noise (sim/render/kinect_noise.h)
  PhysicsConfig physics;
  ManipulationConfig manipulation;  ///< how the simulated PR2 moves (speeds, heights, kinematic free moves)

  int itemCount() const;
  /// Every robot joint position the scenario sets (torso, head and `joints`).
  std::map<std::string, double> robotJoints() const;
  /// The joints built rigid (see RobotPoseSpec::lock_unused_joints) with their positions.
  std::map<std::string, double> lockedRobotJoints() const;
};

/// Parses and validates a scenario. `problems` collects everything wrong (field,
/// value); the returned spec is only meaningful when problems stay empty.
ScenarioSpec parseScenario(const YAML::Node& root, const std::string& file, Problems* problems);

/// Loads a scenario file and throws InputError listing every problem.
ScenarioSpec loadScenario(const std::filesystem::path& path);
/// The default scenario compiled into the binary (scenarios/default.yaml at build time).
ScenarioSpec defaultScenario();
const std::string& defaultScenarioText();

/// Checks a scenario file without building anything; returns every problem,
/// including unknown item types and a robot URDF that cannot be found.
std::vector<Problem> checkScenarioFile(const std::filesystem::path& path);

}  // namespace singulate::sim
