#pragma once
// One RGB-D observation, as the core sees it: colour, depth, intrinsics and the
// camera pose in the robot base frame. The same struct holds simulated and
// recorded real frames; the label image is simulator ground truth and is never
// read by a decision.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "frame/camera.h"

namespace singulate {

struct Frame {
  cv::Mat rgb;       ///< (height x width) CV_8UC3, OpenCV's BGR channel order
  cv::Mat depth;     ///< (height x width) CV_16UC1, depth along the optical axis in units of depth_scale; 0 = no reading
  cv::Mat labels;    ///< (height x width) CV_16UC1 item ids, 0 = background/robot; empty when absent (real frames)
  double depth_scale = 0.001;  ///< metres per depth unit (millimetres by default)
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();  ///< camera optical frame C in robot base frame B

  /// Depth of pixel (u, v) in metres; 0 when there is no reading.
  double depthAt(int u, int v) const { return depth.at<std::uint16_t>(v, u) * depth_scale; }
  bool hasLabels() const { return !labels.empty(); }
};

/// Back-projects pixel (u, v) at depth z (metres) to a point in the camera frame C.
inline Eigen::Vector3d backProject(const CameraIntrinsics& k, double u, double v, double z) {
  return {(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z};
}

/// Projects a point of the camera frame C (z > 0) to its pixel coordinates (u, v): backProject's inverse.
inline Eigen::Vector2d project(const CameraIntrinsics& k, const Eigen::Vector3d& p_C) {
  return {k.fx * p_C.x() / p_C.z() + k.cx, k.fy * p_C.y() / p_C.z() + k.cy};
}

}  // namespace singulate
