#pragma once
// The scene state (paper Sec. IV): the spatial units on the table of one frame, and the
// table plane under them. Every point and polygon here is in the robot base frame B (z up).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

namespace singulate::perception {

/// Table plane n·p + d = 0 in the base frame, n of unit length pointing up.
struct TablePlane {
  Eigen::Vector3d normal_B = Eigen::Vector3d::UnitZ();
  double offset = -0.75;  ///< d, metres
  /// Signed height of p_B above the plane, metres.
  double height(const Eigen::Vector3d& p_B) const { return normal_B.dot(p_B) + offset; }
  /// z of the plane under (x, y) in the base frame: solves n·p + d = 0 (n must point up).
  double zAt(const Eigen::Vector2d& xy_B) const {
    return -(offset + normal_B.x() * xy_B.x() + normal_B.y() * xy_B.y()) / normal_B.z();
  }
};

/// One spatial unit: a cluster of 3-D points that may hold one item or several.
struct SpatialUnit {
  int id = 0;                                                 ///< 1-based, unique within its scene
  Eigen::Matrix<double, Eigen::Dynamic, 3> points_B;          ///< (n x 3) metres, base frame
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3> colors_rgb;  ///< (n x 3) R, G, B in 0..255, row i for point i
  std::vector<int> pixel_indices;                             ///< (n) v * width + u of point i, ascending
  Eigen::Vector3d centroid_B = Eigen::Vector3d::Zero();       ///< mean of points_B, metres
  std::vector<Eigen::Vector2d> footprint_B;  ///< convex hull of the points projected on the table, (x, y) m, CCW
  double footprint_area_m2 = 0.0;            ///< area of footprint_B
  double height_m = 0.0;                     ///< highest point above the table plane
  Eigen::Vector3d mean_rgb = Eigen::Vector3d::Zero();    ///< mean colour, R, G, B in 0..255
  Eigen::Vector3d stddev_rgb = Eigen::Vector3d::Zero();  ///< per-channel standard deviation
  bool cut_by_workspace = false;  ///< reaches a side of the workspace box (SegmentationConfig::workspace_edge_margin_m)

  int size() const { return static_cast<int>(points_B.rows()); }
};

/// The scene state: the units on the table of one frame.
struct SceneState {
  std::vector<SpatialUnit> units;  ///< ordered by their first pixel index; id = position + 1
  TablePlane table;
  int width = 0;  ///< image size the pixel indices refer to
  int height = 0;
  /// (x, y) extent of the workspace box the frame was cropped to: nothing beyond it is seen,
  /// so a unit reaching it may be part of a larger item and pushing across it moves the item
  /// out of view. Unbounded for hand-built scenes.
  Eigen::Vector2d workspace_min_B = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector2d workspace_max_B = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  /// Where the camera saw the scene from (the frame's X_BC origin), metres; NaN for
  /// hand-built scenes. What lies behind a unit's points from here is unseen.
  Eigen::Vector3d camera_B = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  /// The unit with this id, or nullptr.
  const SpatialUnit* find(int id) const;
};

/// The unit `target_id` of `scene`. Throws InputError naming the valid ids when there is none.
const SpatialUnit& requireUnit(const SceneState& scene, int target_id);

}  // namespace singulate::perception
