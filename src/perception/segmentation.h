#pragma once
// Spatial units (paper Sec. IV): crop a frame's cloud to a workspace box above the
// table, remove the table plane, and cluster what remains into the scene state's units
// (perception/scene_state.h). Every point and polygon here is in the robot base frame B (z up).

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
#include "perception/scene_state.h"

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
