#pragma once
// A scene: the World built from a scenario and a seed, with a settled pile.
//
// Pile generation spawns the scenario's items without interpenetration above
// the pile centre, drops them and steps until every item is at rest. A pile in
// which an item ends off the table, below its surface or outside the workspace,
// or (pile.require_reachable) where the right arm cannot grasp it top-down, is
// rejected and regenerated from the next sub-seed (logged). The same scenario
// and seed give bit-identical item poses.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/objects/item_type.h"
#include "sim/robot/arm_kinematics.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace singulate::sim {

struct PileReport {
  std::uint64_t seed = 0;           ///< the scene's seed
  int attempts = 0;                 ///< piles generated, including the accepted one
  std::uint64_t accepted_sub_seed = 0;
  double settle_time_s = 0.0;       ///< simulated seconds the accepted pile took to settle
  std::vector<std::string> rejections;  ///< why earlier attempts were rejected
};

class Scene {
 public:
  /// Builds and settles the scene. Throws InputError (naming the scenario and
  /// field) when the robot or items cannot be loaded or no pile can be placed
  /// in pile.max_attempts tries; SimulationError propagates from blow-ups that
  /// happen after the pile is accepted.
  static std::unique_ptr<Scene> build(const ScenarioSpec& spec, std::uint64_t seed, ItemLibrary& library);

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const ScenarioSpec& spec() const { return spec_; }
  const PileReport& pileReport() const { return report_; }
  const RobotModel& robotModel() const { return *robot_model_; }

  /// Loads everything `spec` names without simulating: the robot's URDF (its joint names
  /// and limits checked against robot.joints, head_pan, head_tilt and torso_lift) and every
  /// item type with its mesh. Throws InputError naming the scenario and field. build()
  /// runs it first; `singulate scenario check` runs it alone.
  static void checkResources(const ScenarioSpec& spec, ItemLibrary& library);

  /// Why a settled pile is unacceptable, or empty when it is fine.
  static std::string checkPile(const World& world, const ScenarioSpec& spec);
  /// Why an item of the settled pile is out of the right arm's top-down reach (the grasp
  /// and the pre-grasp pose 10 cm above it), or empty when every item is within it.
  static std::string checkReach(const World& world, const ArmKinematics& arm);

 private:
  Scene() = default;
  ScenarioSpec spec_;
  std::shared_ptr<const RobotModel> robot_model_;
  std::unique_ptr<World> world_;
  PileReport report_;
};

}  // namespace singulate::sim
