#pragma once
// Physics settings of a scenario: integration, solver and the blow-up limits.

#include <string>

#include "common/error.h"

namespace singulate {
class YamlFields;
}

namespace singulate::sim {

struct PhysicsConfig {
  double time_step = 1.0 / 240.0;   ///< seconds per physics step
  int solver_iterations = 10;       ///< sequential-impulse iterations per step
  double gravity = 9.81;            ///< m/s^2, pointing down the base frame's -z
  double max_linear_speed = 5.0;    ///< m/s; faster bodies count as a blow-up
  double max_angular_speed = 200.0; ///< rad/s; faster bodies count as a blow-up
  double workspace_radius = 5.0;    ///< metres from the robot base beyond which a body has blown up
  /// An item slower than both sleep speeds for 2 s falls asleep (is not simulated until touched).
  /// Bullet's 0.8 m/s lets an item still sliding at half a metre a second freeze; below ~0.1 m/s
  /// and 1 rad/s resting piles never sleep, as the solver's jitter at rest reaches ~0.05 m/s.
  double sleep_linear_speed = 0.1;   ///< m/s
  double sleep_angular_speed = 1.0;  ///< rad/s
  /// Friction anchors on every item (Bullet's CF_HAS_FRICTION_ANCHOR): a contact within the
  /// friction cone keeps its point and pulls back to it, so static friction holds. Without
  /// them a settled pile creeps each time it is woken (a push anywhere wakes all of it): on
  /// paper_b piles, items leaning on others slid 4-33 mm over six wake-ups, and the camera saw
  /// units the push never touched change (BENCHMARKS.md, "Friction anchors").
  bool friction_anchors = true;
  double motor_kp = 1.0;            ///< position gain of the joint motors (Bullet's velocity-level units)
  double motor_kd = 1.0;            ///< velocity gain of the joint motors

  void load(YamlFields& fields);
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

}  // namespace singulate::sim
