#include "frame/camera.h"

#include <cmath>
#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate {

void CameraIntrinsics::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  // The image size bounds the render, noise and segmentation work per frame; 4096 covers
  // every depth camera in use, 16 is the least the noise model's windows need.
  s.check(width >= 16 && width <= 4096, "width", fmt::format("must be in [16, 4096] pixels, got {}", width));
  s.check(height >= 16 && height <= 4096, "height", fmt::format("must be in [16, 4096] pixels, got {}", height));
  s.check(fx > 0 && fx <= 1e5, "fx", fmt::format("must be in (0, 1e5] pixels, got {}", fx));
  s.check(fy > 0 && fy <= 1e5, "fy", fmt::format("must be in (0, 1e5] pixels, got {}", fy));
  s.check(cx >= -1e5 && cx <= 1e5, "cx", fmt::format("must be in [-1e5, 1e5] pixels, got {}", cx));
  s.check(cy >= -1e5 && cy <= 1e5, "cy", fmt::format("must be in [-1e5, 1e5] pixels, got {}", cy));
  s.check(min_range > 0 && min_range <= 10, "min_range", fmt::format("must be in (0, 10] m, got {}", min_range));
  s.check(max_range > min_range && max_range <= 20, "max_range",
          fmt::format("must be in (min_range = {}, 20] m, got {}", min_range, max_range));
}

}  // namespace singulate
