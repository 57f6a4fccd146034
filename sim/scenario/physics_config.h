#pragma once
// Physics settings of a scenario: integration, solver and the blow-up limits.

#include <string>

#include "common/error.h"

namespace singulate::sim {

struct PhysicsConfig {
  double time_step = 1.0 / 240.0;    ///< seconds per physics step
  int solver_iterations = 10;        ///< sequential-impulse iterations per step
  double gravity = 9.81;             ///< m/s^2, pointing down the base frame's -z
  double max_linear_speed = 5.0;     ///< m/s; faster bodies count as a blow-up
  double max_angular_speed = 200.0;  ///< rad/s; faster bodies count as a blow-up
  double workspace_radius = 5.0;     ///< metres from the robot base beyond which a body has blown up
  /// An item slower than both sleep speeds for 2 s falls asleep (is not simulated until touched).
  /// Bullet's 0.8 m/s lets an item still sliding at half a metre a second freeze. With friction
  /// anchors and islands by contact, resting piles also sleep at 0.02 m/s and 0.2 rad/s, but
  /// episodes then see more topology changes; without them the solver's jitter (~0.05 m/s) keeps
  /// resting piles awake below ~0.1 m/s and 1 rad/s.
  double sleep_linear_speed = 0.1;   ///< m/s
  double sleep_angular_speed = 1.0;  ///< rad/s
  /// Friction anchors on every item (Bullet's CF_HAS_FRICTION_ANCHOR): a contact within the
  /// friction cone keeps its point and pulls back to it, so static friction holds. Without
  /// them items leaning on others creep while awake, by up to centimetres over seconds, and the
  /// camera sees units the push never touched change.
  bool friction_anchors = true;
  /// Bodies share a simulation island (solved together, asleep only together) only while they
  /// touch. Bullet joins them while their broadphase boxes, padded 5 cm, overlap: the always-awake
  /// arm then keeps every item near it awake, and a push wakes the whole pile.
  bool islands_by_contact = true;
  /// true: item hulls that are axis-aligned boxes (box items, the bars of an L, T or cross) are
  /// simulated as boxes: a face resting on the table or on another box gets its whole contact
  /// patch in one step, at a fraction of the cost of GJK between hulls. Their broadphase boxes,
  /// inertias and contact thresholds stay the hulls'. Off by default until the episodes it
  /// changes have been regenerated and checked (README).
  bool box_shapes = false;
  double motor_kp = 1.0;  ///< position gain of the joint motors (Bullet's velocity-level units)
  double motor_kd = 1.0;  ///< velocity gain of the joint motors
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("time_step", time_step);
    f("solver_iterations", solver_iterations);
    f("gravity", gravity);
    f("max_linear_speed", max_linear_speed);
    f("max_angular_speed", max_angular_speed);
    f("workspace_radius", workspace_radius);
    f("sleep_linear_speed", sleep_linear_speed);
    f("sleep_angular_speed", sleep_angular_speed);
    f("friction_anchors", friction_anchors);
    f("islands_by_contact", islands_by_contact);
    f("box_shapes", box_shapes);
    f("motor_kp", motor_kp);
    f("motor_kd", motor_kd);
  }
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
};

}  // namespace singulate::sim
