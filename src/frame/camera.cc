#include "frame/camera.h"

#include <cmath>
#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate {

void CameraIntrinsics::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto f = [&](const char* name) { return path.empty() ? std::string(name) : path + "." + name; };
  p->check(width > 0, file, f("width"), fmt::format("must be positive, got {}", width));
  p->check(height > 0, file, f("height"), fmt::format("must be positive, got {}", height));
  p->check(fx > 0 && std::isfinite(fx), file, f("fx"), fmt::format("must be positive, got {}", fx));
  p->check(fy > 0 && std::isfinite(fy), file, f("fy"), fmt::format("must be positive, got {}", fy));
  p->check(std::isfinite(cx), file, f("cx"), fmt::format("must be finite, got {}", cx));
  p->check(std::isfinite(cy), file, f("cy"), fmt::format("must be finite, got {}", cy));
  p->check(min_range > 0, file, f("min_range"), fmt::format("must be positive, got {}", min_range));
  p->check(min_range < max_range, file, f("max_range"),
           fmt::format("must exceed min_range ({}), got {}", min_range, max_range));
}

void CameraIntrinsics::load(YamlFields& y) {
  y.read("width", &width);
  y.read("height", &height);
  y.read("fx", &fx);
  y.read("fy", &fy);
  y.read("cx", &cx);
  y.read("cy", &cy);
  y.read("min_range", &min_range);
  y.read("max_range", &max_range);
}

}  // namespace singulate
