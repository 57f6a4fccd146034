#pragma once
// Evidence beyond the best motion's dense score (paper Sec. V-C/D, extended): what the
// best single motion leaves unexplained. For one rigid item the before points the best
// motion misses are scattered (noisy edges, faces turning into or out of view); for
// several items that moved differently they are a whole part, which a second motion
// explains. Two numbers:
//   tight_score  the best motion's dense score at a smaller radius: a compromise motion
//                between two parts a few millimetres apart passes the 6 mm check, not a 3 mm one;
//   split_gain   the fraction of the unit's before points that a second motion matches and
//                the best does not. The second motion is the best of the other candidates and
//                of ICP run on the unmatched points alone, from the best motion.
// Base frame B throughout.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/error.h"
#include "perception/dense_check.h"
#include "perception/motion_refinement.h"
#include "perception/rigid_ransac.h"
#include "perception/segmentation.h"

namespace singulate::perception {

struct SplitEvidenceConfig {
  double tight_radius = 0.003;   ///< neighbourhood of tight_score, m (at most the dense check's match_radius)
  int min_residual_points = 30;  ///< fewer unmatched points than this are not searched for a second motion

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("tight_radius", tight_radius);
    f("min_residual_points", min_residual_points);
  }
};

struct SplitEvidence {
  double tight_score = 0.0;
  double split_gain = 0.0;
  int residual_points = 0;  ///< before points the best motion leaves unmatched
  Eigen::Isometry3d second_motion_B = Eigen::Isometry3d::Identity();  ///< the motion behind split_gain
};

/// The split evidence of `best` (a motion of `before` onto `after`), with `checker` and the
/// refinement config built for the same units; `others` are the remaining candidates.
SplitEvidence splitEvidence(const SpatialUnit& before, const SpatialUnit& after, const DenseChecker& checker,
                            const Eigen::Isometry3d& best, const std::vector<RigidCandidate>& others,
                            const MotionRefinementConfig& refinement, const SplitEvidenceConfig& config);

}  // namespace singulate::perception
