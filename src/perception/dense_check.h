#pragma once
// Dense check of a candidate motion (paper Sec. V-C): every point of the before unit is
// moved by the candidate; it matches when the after unit has a point within
// match_radius whose colour is within color_threshold (CIE76 delta-E in L*a*b*, see
// color.h). Score = matched points / before points, in [0, 1].

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/error.h"
#include "frame/frame.h"
#include "perception/segmentation.h"

namespace singulate::perception {

/// What the dense check's visibility-aware score (DenseChecker::visibleScore) leaves out.
struct VisibilityConfig {
  bool enabled = true;               ///< false: the paper's score over all before points
  double occlusion_margin_m = 0.01;  ///< a surface this much nearer the camera hides a moved point
  double min_judged_fraction = 0.5;  ///< the denominator is at least this fraction of the points

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("enabled", enabled);
    f("occlusion_margin_m", occlusion_margin_m);
    f("min_judged_fraction", min_judged_fraction);
  }
};

struct DenseCheckConfig {
  double match_radius = 0.006;     ///< neighbourhood of a moved point, m
  double color_threshold = 20.0;   ///< largest CIE76 delta-E for similar colour

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("match_radius", match_radius);
    f("color_threshold", color_threshold);
  }
};

/// Scores candidate motions of one before unit against one after unit. Builds a voxel
/// grid of the after points once, so each score costs one grid lookup per before point.
class DenseChecker {
 public:
  /// Keeps references to nothing: the points and colours are copied. Throws InputError for a bad config.
  DenseChecker(const SpatialUnit& before, const SpatialUnit& after, const DenseCheckConfig& config);
  ~DenseChecker();
  DenseChecker(const DenseChecker&) = delete;
  DenseChecker& operator=(const DenseChecker&) = delete;

  /// Fraction of before points that, moved by motion_B (base frame), find a similar after point.
  double score(const Eigen::Isometry3d& motion_B) const;
  /// The same with another neighbourhood radius, at most the configured match_radius.
  double score(const Eigen::Isometry3d& motion_B, double radius) const;
  /// Per before point (in the unit's order), 1 when it matches under motion_B, else 0.
  std::vector<std::uint8_t> matched(const Eigen::Isometry3d& motion_B) const;
  /// The score over the before points the after frame can judge: a moved point without a
  /// match counts against the motion where the after camera sees its place, past it, or the
  /// after unit itself in front of it. Where another unit's surface lies more than
  /// occlusion_margin_m in front (a neighbour now hides the place), where there is no depth,
  /// and outside the image, the point says nothing. The unit's own surface does not excuse a
  /// point: a part that moved otherwise than the motion often stands where the motion puts
  /// the rest. At least min_judged_fraction of the points stay in the denominator, so a
  /// motion that hides the unit cannot score high. `after_frame` is the frame the after unit
  /// came from.
  double visibleScore(const Eigen::Isometry3d& motion_B, double radius, const Frame& after_frame,
                      const VisibilityConfig& visibility) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace singulate::perception
