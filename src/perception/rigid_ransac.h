#pragma once
// Cascaded RANSAC for rigid motions (paper Sec. V-C): each round finds the rigid
// transform with most sparse inliers, removes its inliers and runs again on the rest,
// so a unit holding two items moving differently yields two candidates.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/random.h"

namespace singulate::perception {

/// Where a candidate motion came from.
enum class CandidateSource { kSparse, kShape };

/// A candidate rigid motion of a unit between the before and after frames.
struct RigidCandidate {
  /// Maps a before point to its after position, both in the base frame: p_after_B = motion_B * p_before_B.
  Eigen::Isometry3d motion_B = Eigen::Isometry3d::Identity();
  int num_inliers = 0;       ///< sparse pairs it explains (0 for shape candidates)
  double dense_score = -1;   ///< fraction of before points matched by the dense check; -1 until checked
  double tight_score = -1;   ///< the same at the split evidence's tight radius; -1 until checked
  CandidateSource source = CandidateSource::kSparse;
  bool refined = false;      ///< ICP on the dense points moved it (and the dense check liked that at least as well)
};

struct RigidRansacConfig {
  int max_candidates = 5;         ///< cascade rounds (the paper keeps at most 5 transforms)
  int iterations = 200;           ///< hypotheses per round
  double inlier_threshold = 0.008;///< pair residual |motion * p_before - p_after| for an inlier, m
  int min_inliers = 5;            ///< a round needs this many inliers (and stops the cascade otherwise)
  double min_sample_spread = 0.005;  ///< minimal samples whose points span less than this are skipped, m
  /// Hypotheses are planar motions (a turn about base z and a translation, fitPlanar), as a
  /// pushed item on the table makes; a full rigid fit of three nearly coplanar pairs tilts
  /// wildly with a pixel of tracking error. The refit on all inliers is rigid either way.
  bool planar_hypotheses = true;

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("max_candidates", max_candidates);
    f("iterations", iterations);
    f("inlier_threshold", inlier_threshold);
    f("min_inliers", min_inliers);
    f("min_sample_spread", min_sample_spread);
    f("planar_hypotheses", planar_hypotheses);
  }
};

/// Least-squares rigid transform (Kabsch/Umeyama, no scaling) taking rows of `from` onto
/// rows of `to`; both (n x 3) with n >= 3.
Eigen::Isometry3d fitRigid(const Eigen::Matrix<double, Eigen::Dynamic, 3>& from,
                           const Eigen::Matrix<double, Eigen::Dynamic, 3>& to);

/// Least-squares planar motion taking rows of `from` onto rows of `to`: a turn about z
/// through the origin (2-D Umeyama on x, y) and a translation whose z is the mean z shift.
Eigen::Isometry3d fitPlanar(const Eigen::Matrix<double, Eigen::Dynamic, 3>& from,
                            const Eigen::Matrix<double, Eigen::Dynamic, 3>& to);

/// Cascaded RANSAC on pairs (row i of p_before_B with row i of p_after_B, metres, base
/// frame). Returns up to max_candidates candidates, strongest first, each refitted on
/// its inliers. Draws from `rng` only. Throws InputError for a bad config or arrays of
/// different lengths.
std::vector<RigidCandidate> cascadedRansac(const Eigen::Matrix<double, Eigen::Dynamic, 3>& p_before_B,
                                           const Eigen::Matrix<double, Eigen::Dynamic, 3>& p_after_B,
                                           const RigidRansacConfig& config, RandomGenerator& rng);

/// Rotation angle (degrees) of a motion.
double rotationAngleDeg(const Eigen::Isometry3d& motion);

std::string toString(CandidateSource source);

}  // namespace singulate::perception
