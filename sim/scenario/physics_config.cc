#include "sim/scenario/physics_config.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate::sim {

void PhysicsConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto f = [&](const char* name) { return path + "." + name; };
  // time_step bounds the steps per simulated second (at most 1000); the speeds and radius
  // are blow-up limits, the gains those of the joint motors.
  p->checkRange(time_step, 0.001, 0.02, file, f("time_step"), "s");
  p->checkRange(solver_iterations, 1, 1000, file, f("solver_iterations"));
  p->checkRange(gravity, 0, 20, file, f("gravity"), "m/s^2");
  p->checkRange(max_linear_speed, 0.01, 100, file, f("max_linear_speed"), "m/s");
  p->checkRange(max_angular_speed, 0.01, 1000, file, f("max_angular_speed"), "rad/s");
  p->checkRange(workspace_radius, 0.5, 50, file, f("workspace_radius"), "m");
  p->checkRange(sleep_linear_speed, 0, 1, file, f("sleep_linear_speed"), "m/s");
  p->checkRange(sleep_angular_speed, 0, 10, file, f("sleep_angular_speed"), "rad/s");
  p->checkRange(motor_kp, 1e-6, 100, file, f("motor_kp"));
  p->checkRange(motor_kd, 0, 100, file, f("motor_kd"));
}

}  // namespace singulate::sim
