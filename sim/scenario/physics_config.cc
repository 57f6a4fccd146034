#include "sim/scenario/physics_config.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate::sim {

void PhysicsConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  // time_step bounds the steps per simulated second (at most 1000); the speeds and radius
  // are blow-up limits, the gains those of the joint motors.
  s.checkRange(time_step, 0.001, 0.02, "time_step", "s");
  s.checkRange(solver_iterations, 1, 1000, "solver_iterations");
  s.checkRange(gravity, 0, 20, "gravity", "m/s^2");
  s.checkRange(max_linear_speed, 0.01, 100, "max_linear_speed", "m/s");
  s.checkRange(max_angular_speed, 0.01, 1000, "max_angular_speed", "rad/s");
  s.checkRange(workspace_radius, 0.5, 50, "workspace_radius", "m");
  s.checkRange(sleep_linear_speed, 0, 1, "sleep_linear_speed", "m/s");
  s.checkRange(sleep_angular_speed, 0, 10, "sleep_angular_speed", "rad/s");
  s.checkRange(motor_kp, 1e-6, 100, "motor_kp");
  s.checkRange(motor_kd, 0, 100, "motor_kd");
}

}  // namespace singulate::sim
