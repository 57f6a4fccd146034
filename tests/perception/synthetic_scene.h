#pragma once
// Synthetic RGB-D frames for perception tests and benchmarks: axis-aligned-in-their-own-
// frame boxes standing on a table, ray cast through a pinhole camera. Ground truth
// (box poses) is known exactly, so motions and footprints can be checked.

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "frame/frame.h"
#include "perception/segmentation.h"

namespace singulate::testing {

struct SyntheticBox {
  Eigen::Vector3d size{0.08, 0.06, 0.05};                 ///< extents along the box axes, m
  Eigen::Isometry3d X_BO = Eigen::Isometry3d::Identity();  ///< box centre and axes in the base frame
  cv::Vec3b color_bgr{40, 120, 200};                       ///< base colour
  bool textured = true;        ///< random-coloured 8 mm checker cells stuck to the box faces
  std::uint32_t texture_seed = 1;
  /// A regular two-colour checker of this cell size instead (m; 0: none): every corner looks
  /// like its neighbours one period away, which is what aliases a tracker.
  double checker_cell_m = 0.0;
  cv::Vec3b checker_bgr{240, 240, 240};  ///< the checker's second colour (the first is color_bgr)
};

struct SyntheticScene {
  std::vector<SyntheticBox> boxes;
  bool has_table = true;
  double table_z = 0.75;                        ///< table top height, m
  Eigen::Vector2d table_min{0.3, -0.7};         ///< table extent (x, y), m
  Eigen::Vector2d table_max{1.3, 0.7};
  cv::Vec3b table_bgr{150, 150, 150};
};

/// Default test camera: 640x480, fx = fy = 525, eye at (0.1, 0, 1.45) m looking at (0.75, 0, 0.75).
CameraIntrinsics testIntrinsics();
Eigen::Isometry3d testCameraPose();

/// Renders the scene into a frame (BGR colour, depth in mm, labels = box index + 1).
Frame renderScene(const SyntheticScene& scene, const CameraIntrinsics& k = testIntrinsics(),
                  const Eigen::Isometry3d& X_BC = testCameraPose());

/// A box of `size` standing on the table at (x, y) with yaw (rad).
SyntheticBox boxOnTable(double x, double y, double yaw, const Eigen::Vector3d& size, std::uint32_t seed,
                        double table_z = 0.75);

/// Moves a box by a planar motion: yaw about its own vertical axis, then translation (dx, dy).
SyntheticBox movedBox(const SyntheticBox& box, double dx, double dy, double dyaw);

/// A pile of `n` separated or touching boxes in a grid on the table (deterministic).
SyntheticScene pileScene(int n, double gap_m, std::uint32_t seed);

/// Id of the unit whose centroid is nearest (x, y) in the base frame; 0 when the scene is empty.
int unitIdNear(const perception::SceneState& scene, double x, double y);

/// Segments a frame with the default config and a fixed seed.
perception::SceneState segmentOrDie(const Frame& frame);

/// The one unit of a scene holding only `box`, rendered and segmented with the default
/// config (plane RANSAC seed 1); throws when the frame does not segment into exactly one unit.
perception::SpatialUnit onlyUnit(const SyntheticBox& box);

}  // namespace singulate::testing
