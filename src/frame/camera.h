#pragma once
// Pinhole intrinsics of a depth camera (the head Kinect), and the camera's range.
// Pixel (u, v) with u to the right and v down; optical frame C has z forward,
// x right, y down (ROS optical convention).

#include <string>

#include "common/error.h"

namespace singulate {

struct CameraIntrinsics {
  int width = 640;          ///< pixels
  int height = 480;         ///< pixels
  double fx = 525.0;        ///< focal length, pixels
  double fy = 525.0;        ///< focal length, pixels
  double cx = 319.5;        ///< principal point, pixels
  double cy = 239.5;        ///< principal point, pixels
  double min_range = 0.5;   ///< nearest valid depth, metres
  double max_range = 4.0;   ///< farthest valid depth, metres

  /// Appends a problem for each invalid field (named `path`.field).
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("width", width);
    f("height", height);
    f("fx", fx);
    f("fy", fy);
    f("cx", cx);
    f("cy", cy);
    f("min_range", min_range);
    f("max_range", max_range);
  }
};

}  // namespace singulate
