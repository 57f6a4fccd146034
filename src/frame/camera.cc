#include "frame/camera.h"

#include <cmath>
#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate {

void CameraIntrinsics::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto f = [&](const char* name) { return path.empty() ? std::string(name) : path + "." + name; };
  // The image size bounds the render, noise and segmentation work per frame; 4096 covers
  // every depth camera in use, 16 is the least the noise model's windows need.
  p->check(width >= 16 && width <= 4096, file, f("width"), fmt::format("must be in [16, 4096] pixels, got {}", width));
  p->check(height >= 16 && height <= 4096, file, f("height"),
           fmt::format("must be in [16, 4096] pixels, got {}", height));
  p->check(fx > 0 && fx <= 1e5, file, f("fx"), fmt::format("must be in (0, 1e5] pixels, got {}", fx));
  p->check(fy > 0 && fy <= 1e5, file, f("fy"), fmt::format("must be in (0, 1e5] pixels, got {}", fy));
  p->check(cx >= -1e5 && cx <= 1e5, file, f("cx"), fmt::format("must be in [-1e5, 1e5] pixels, got {}", cx));
  p->check(cy >= -1e5 && cy <= 1e5, file, f("cy"), fmt::format("must be in [-1e5, 1e5] pixels, got {}", cy));
  p->check(min_range > 0 && min_range <= 10, file, f("min_range"),
           fmt::format("must be in (0, 10] m, got {}", min_range));
  p->check(max_range > min_range && max_range <= 20, file, f("max_range"),
           fmt::format("must be in (min_range = {}, 20] m, got {}", min_range, max_range));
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
