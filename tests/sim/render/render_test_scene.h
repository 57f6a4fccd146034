#pragma once
// Small scenes for the renderer and noise tests: a table slab and boxes, seen by
// a camera looking down from 1 m or obliquely.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "frame/camera.h"
#include "sim/geometry/mesh.h"
#include "sim/render/kinect_renderer.h"

namespace singulate::sim::test {

constexpr double kTableTopZ = 0.75;  // metres, base frame
constexpr double kCameraHeight = 1.75;  // looking-down camera: 1 m above the table top

/// Camera optical frame C at `eye` looking at `target` (base frame), image "up"
/// towards `up_B`.
inline Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                const Eigen::Vector3d& up_B = Eigen::Vector3d::UnitZ()) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d y = -(up_B - up_B.dot(z) * z).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  X_BC.linear().col(0) = x;
  X_BC.linear().col(1) = y;
  X_BC.linear().col(2) = z;
  X_BC.translation() = eye;
  return X_BC;
}

/// Looking straight down at the table from 1 m: C's x along +x_B, y along -y_B.
inline Eigen::Isometry3d lookingDown() {
  return lookAt({0, 0, kCameraHeight}, {0, 0, kTableTopZ}, Eigen::Vector3d::UnitY());
}

/// An oblique view of the table, about 1.1 m from its centre, pitched about 45 deg.
inline Eigen::Isometry3d lookingOblique() { return lookAt({-0.7, 0.1, 1.55}, {0.05, 0.0, kTableTopZ}); }

inline Eigen::Isometry3d translation(double x, double y, double z, double yaw_rad = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// Adds a table slab (label 0) whose top is at kTableTopZ, `size_x` by `size_y`.
inline int addTable(KinectRenderer* r, double size_x = 3.0, double size_y = 3.0) {
  const double thickness = 0.05;
  TriMesh table = makeBoxMesh({size_x, size_y, thickness});
  table.colour = {0.6f, 0.5f, 0.4f};
  const int id = r->addInstance(r->addMesh(table), 0);
  r->setPose(id, translation(0, 0, kTableTopZ - thickness / 2));
  return id;
}

/// Adds a box item of `size` resting on the table at (x, y) with yaw.
inline int addBoxOnTable(KinectRenderer* r, const Eigen::Vector3d& size, double x, double y, double yaw_rad,
                         std::uint16_t label, const Eigen::Vector3f& colour = {0.2f, 0.6f, 0.3f}) {
  TriMesh box = makeBoxMesh(size);
  box.colour = colour;
  const int id = r->addInstance(r->addMesh(box), label);
  r->setPose(id, translation(x, y, kTableTopZ + size.z() / 2, yaw_rad));
  return id;
}

/// Depth (optical z) at which the ray of pixel (u, v) meets the plane z_B = plane_z; 0 if it does not.
inline double planeDepth(const CameraIntrinsics& k, const Eigen::Isometry3d& X_BC, double u, double v,
                         double plane_z) {
  const Eigen::Vector3d ray_B = X_BC.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  if (std::abs(ray_B.z()) < 1e-12) return 0.0;
  const double s = (plane_z - X_BC.translation().z()) / ray_B.z();
  return s > 0 ? s : 0.0;
}

/// Ideal images of a constant scene: depth everywhere (metres), grey colour, no labels.
inline KinectRenderer::Images constantImages(const CameraIntrinsics& k, float depth_m, std::uint8_t grey = 128) {
  KinectRenderer::Images im;
  im.rgb = cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar(grey, grey, grey));
  im.depth_m = cv::Mat(k.height, k.width, CV_32FC1, cv::Scalar(depth_m));
  im.labels = cv::Mat(k.height, k.width, CV_16UC1, cv::Scalar(0));
  return im;
}

}  // namespace singulate::sim::test
