#pragma once
// The motion model of a pushed item and the refinement of candidate motions on the
// unit's dense points. A pushed item slides and turns on the table: its motion is a turn
// about the table normal (base z) and a translation, tilted by at most a few degrees.
// Candidates from corners or shape are first brought into that model, then refined by
// PCL's ICP in two stages: planar (pcl::registration::TransformationEstimation2D: x, y,
// z and the turn about z), then a full rigid step kept only while its tilt stays within
// the model. Correspondences are nearest points in position alone: colour in the distance
// pulls each point toward a same-coloured texture cell rather than onto the surface, and
// stopped ICP millimetres and degrees short of a textured box's motion. Base frame B
// throughout.

#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "common/error.h"
#include "perception/segmentation.h"

namespace singulate::perception {

struct MotionRefinementConfig {
  /// Largest tilt of a candidate (angle between the moved and the original table normal),
  /// degrees. A candidate tilted further is replaced by its planar part (its turn about z,
  /// pivoting about the unit's centroid), and the rigid ICP stage runs only when this is
  /// positive. 0: planar motions only, which register pushed items (they slide and turn on
  /// the table) more often than a few degrees of tilt allowed, and cost less.
  double max_tilt_deg = 0.0;
  int icp_iterations = 20;             ///< ICP iterations per stage (0: no refinement)
  double max_correspondence_m = 0.01;  ///< farthest point pair ICP uses, m
  /// The before points are thinned on this grid for ICP (0: all points). ICP's cost grows
  /// with them; at 6 mm it registers pushed items as well as at 4 mm.
  double voxel_m = 0.006;
  int refine_top = 3;      ///< best-fitting candidates refined (each costs two ICP runs)
  /// The best motion's turn about the vertical is scanned over +-yaw_scan_deg (0: no scan) in
  /// steps of yaw_scan_step_deg, scored by the colour-aware dense check (push_evaluation.cc).
  double yaw_scan_deg = 10.0;
  double yaw_scan_step_deg = 1.0;
  double yaw_scan_min_gain = 0.01;  ///< a turn is kept when its tight-radius score is this much better

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("max_tilt_deg", max_tilt_deg);
    f("icp_iterations", icp_iterations);
    f("max_correspondence_m", max_correspondence_m);
    f("voxel_m", voxel_m);
    f("refine_top", refine_top);
    f("yaw_scan_deg", yaw_scan_deg);
    f("yaw_scan_step_deg", yaw_scan_step_deg);
    f("yaw_scan_min_gain", yaw_scan_min_gain);
  }
};

/// Angle between motion.linear() * z and z, degrees.
double tiltDeg(const Eigen::Isometry3d& motion);
/// The turn about z of a rotation (its twist about z in the swing-twist split), radians in (-pi, pi].
double yawOf(const Eigen::Matrix3d& rotation);
/// The planar part of a motion: its turn about z, with the translation that moves
/// `pivot_B` where the motion moves it.
Eigen::Isometry3d planarPart(const Eigen::Isometry3d& motion, const Eigen::Vector3d& pivot_B);
/// The motion itself when its tilt is within max_tilt_deg, else planarPart(motion, pivot_B).
Eigen::Isometry3d withinTilt(const Eigen::Isometry3d& motion, const Eigen::Vector3d& pivot_B, double max_tilt_deg);

/// Refines candidate motions of one before unit onto one after unit.
class MotionRefiner {
 public:
  /// Copies what it needs of the units. Throws InputError for a bad config.
  MotionRefiner(const SpatialUnit& before, const SpatialUnit& after, const MotionRefinementConfig& config);
  ~MotionRefiner();
  MotionRefiner(const MotionRefiner&) = delete;
  MotionRefiner& operator=(const MotionRefiner&) = delete;

  /// ICP from `motion_B` (brought within the tilt limit first): the planar stage, then the
  /// full rigid stage when max_tilt_deg > 0 and its result stays within the limit. Returns
  /// the constrained start when either unit has too few points or ICP does not converge.
  Eigen::Isometry3d refine(const Eigen::Isometry3d& motion_B) const;

  /// withinTilt about the before unit's centroid.
  Eigen::Isometry3d constrain(const Eigen::Isometry3d& motion_B) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace singulate::perception
