#include "sim/world/physics_config.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate::sim {

void PhysicsConfig::load(YamlFields& y) {
  y.read("time_step", &time_step);
  y.read("solver_iterations", &solver_iterations);
  y.read("gravity", &gravity);
  y.read("max_linear_speed", &max_linear_speed);
  y.read("max_angular_speed", &max_angular_speed);
  y.read("workspace_radius", &workspace_radius);
  y.read("sleep_linear_speed", &sleep_linear_speed);
  y.read("sleep_angular_speed", &sleep_angular_speed);
  y.read("friction_anchors", &friction_anchors);
  y.read("islands_by_contact", &islands_by_contact);
  y.read("motor_kp", &motor_kp);
  y.read("motor_kd", &motor_kd);
}

void PhysicsConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto f = [&](const char* name) { return path + "." + name; };
  p->check(time_step > 0 && time_step <= 0.05, file, f("time_step"),
           fmt::format("must be in (0, 0.05] seconds, got {}", time_step));
  p->check(solver_iterations >= 1 && solver_iterations <= 1000, file, f("solver_iterations"),
           fmt::format("must be in [1, 1000], got {}", solver_iterations));
  p->check(gravity >= 0, file, f("gravity"), fmt::format("must be non-negative, got {}", gravity));
  p->check(max_linear_speed > 0, file, f("max_linear_speed"), fmt::format("must be positive, got {}", max_linear_speed));
  p->check(max_angular_speed > 0, file, f("max_angular_speed"),
           fmt::format("must be positive, got {}", max_angular_speed));
  p->check(workspace_radius > 0, file, f("workspace_radius"), fmt::format("must be positive, got {}", workspace_radius));
  p->check(sleep_linear_speed >= 0, file, f("sleep_linear_speed"),
           fmt::format("must be non-negative, got {}", sleep_linear_speed));
  p->check(sleep_angular_speed >= 0, file, f("sleep_angular_speed"),
           fmt::format("must be non-negative, got {}", sleep_angular_speed));
  p->check(motor_kp > 0, file, f("motor_kp"), fmt::format("must be positive, got {}", motor_kp));
  p->check(motor_kd >= 0, file, f("motor_kd"), fmt::format("must be non-negative, got {}", motor_kd));
}

}  // namespace singulate::sim
