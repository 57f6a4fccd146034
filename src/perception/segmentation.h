#pragma once
// Spatial units (paper Sec. IV): crop a frame's cloud to a workspace box above the
// table, remove the table plane, and cluster what remains. The scene state is the
// set of units. Every point and polygon here is in the robot base frame B (z up).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/random.h"
#include "frame/frame.h"

namespace singulate::perception {

/// How the foreground points are grouped into units.
enum class ClusteringMethod {
  kOrganized,  ///< pcl::OrganizedConnectedComponentSegmentation on the pixel grid (default: faster, same units)
  kEuclidean,  ///< pcl::EuclideanClusterExtraction with a k-d tree
};
/// The YAML and JSON names of the clustering methods (common/config_fields.h).
constexpr std::array<std::pair<ClusteringMethod, const char*>, 2> enumNames(ClusteringMethod) {
  return {{{ClusteringMethod::kOrganized, "organized"}, {ClusteringMethod::kEuclidean, "euclidean"}}};
}

/// Parameters of segmentScene(). Lengths in metres, base frame.
struct SegmentationConfig {
  Eigen::Vector3d workspace_min_B{0.35, -0.38, 0.65};  ///< crop box corner (must include the table top); x from the table edge keeps the tucked arm out, y above -0.38 the arrangement area
  Eigen::Vector3d workspace_max_B{1.15, 0.5, 1.25};   ///< crop box corner (the default scenarios' table)
  double plane_distance_threshold = 0.008;  ///< RANSAC inlier distance to the table plane, m
  int plane_iterations = 100;               ///< RANSAC hypotheses for the table plane
  int plane_sample_points = 1000;           ///< points a hypothesis is scored on (a seeded subsample)
  double plane_max_tilt_deg = 10.0;         ///< the table normal must be within this angle of +z
  double plane_min_inlier_fraction = 0.15;  ///< of the cropped points; fewer means "no table plane"
  double min_height_above_plane = 0.01;     ///< points lower than this over the plane belong to the table, m
  double cluster_tolerance = 0.01;          ///< neighbouring points closer than this join one unit, m
  /// Smaller clusters are noise, whatever their range: a floor under min_cluster_area_m2.
  int min_cluster_points = 30;
  /// A cluster's seen area (each point covers range^2 / (fx fy) square metres facing the
  /// camera) below this is noise or a fragment. The point count this takes falls with the
  /// square of the range, so a small item far away is kept where a point count would drop it.
  double min_cluster_area_m2 = 2.5e-4;
  /// A cluster whose points spread less than this across their narrowest direction on the
  /// table (4 standard deviations) is a sliver (a grazing side face, a seam of noise), m.
  double min_cluster_width_m = 0.008;
  int max_cluster_points = 1000000;         ///< larger clusters are dropped
  /// A unit with a point this close to a side (x or y) of the workspace box is cut by it:
  /// part of it may be out of view (an arranged item reaching in from the arrangement area,
  /// a pile item across the edge), so the decision layer leaves it alone.
  double workspace_edge_margin_m = 0.005;
  ClusteringMethod clustering = ClusteringMethod::kOrganized;

  /// Appends a problem for each invalid field, named `path`.field.
  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("workspace_min_B", workspace_min_B);
    f("workspace_max_B", workspace_max_B);
    f("plane_distance_threshold", plane_distance_threshold);
    f("plane_iterations", plane_iterations);
    f("plane_sample_points", plane_sample_points);
    f("plane_max_tilt_deg", plane_max_tilt_deg);
    f("plane_min_inlier_fraction", plane_min_inlier_fraction);
    f("min_height_above_plane", min_height_above_plane);
    f("cluster_tolerance", cluster_tolerance);
    f("min_cluster_points", min_cluster_points);
    f("max_cluster_points", max_cluster_points);
    f("min_cluster_area_m2", min_cluster_area_m2);
    f("min_cluster_width_m", min_cluster_width_m);
    f("workspace_edge_margin_m", workspace_edge_margin_m);
    f("clustering", clustering);
  }
};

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
  int width = 0;   ///< image size the pixel indices refer to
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

enum class SegmentationStatus {
  kOk,
  kNoTablePlane,  ///< no near-horizontal plane with enough inliers in the workspace box
};

struct SegmentationResult {
  SegmentationStatus status = SegmentationStatus::kOk;
  std::string reason;  ///< why, when status != kOk
  SceneState scene;    ///< empty units unless kOk
  int cropped_points = 0;     ///< valid points inside the workspace box
  int plane_inliers = 0;      ///< points within plane_distance_threshold of the table plane
  int foreground_points = 0;  ///< points left for clustering
};

/// Segments one frame into spatial units. Throws InputError for an invalid config, a
/// frame whose images are missing or mismatched, or a frame with no valid point in the
/// workspace box; "no table plane" is an expected outcome returned in the status.
/// The table-plane RANSAC draws from `rng` only.
SegmentationResult segmentScene(const Frame& frame, const SegmentationConfig& config, RandomGenerator& rng);

/// Checks that a frame's images exist and agree with its intrinsics; throws InputError naming `source`.
void checkFrame(const Frame& frame, const std::string& source);

std::string toString(SegmentationStatus status);

}  // namespace singulate::perception
