#pragma once
// Shape-based registration for textureless units (paper Sec. VI-D): align the
// centroids and principal axes of the before and after clouds, perturb that alignment
// with small random rotations, and score every candidate with the dense check. Every
// candidate is brought within the motion model's tilt (motion_refinement.h) first.

#include <string>
#include <vector>

#include "common/error.h"
#include "common/random.h"
#include "perception/dense_check.h"
#include "perception/motion_refinement.h"
#include "perception/rigid_ransac.h"
#include "perception/segmentation.h"

namespace singulate::perception {

struct ShapeRegistrationConfig {
  /// Turns about the table normal (B's z) through the after centroid, evenly spaced over a full
  /// turn, tried beside the four principal-axis alignments. A shape whose in-plane variances
  /// are equal (a cross, a square) has no in-plane principal axes: their alignment is
  /// arbitrary in yaw, and pushed items turn mostly about the normal. 0: none.
  int yaw_candidates = 36;
  int num_perturbations = 24;          ///< random rotations around the best alignment
  double max_perturbation_deg = 8.0;   ///< largest perturbation angle, degrees (about the after centroid)
  int max_candidates = 5;              ///< best-scoring candidates returned

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("yaw_candidates", yaw_candidates);
    f("num_perturbations", num_perturbations);
    f("max_perturbation_deg", max_perturbation_deg);
    f("max_candidates", max_candidates);
  }
};

/// Candidates from shape alone, scored by `checker` (built on the same two units), best
/// first. The four sign choices of the principal axes and the yaw candidates are tried
/// (centroids aligned); the best one is perturbed with random rotations drawn from `rng`.
/// Each candidate is constrained by `refiner` (built on the same units) before it is
/// scored; the caller refines the winners. Throws InputError for a bad config. Empty
/// when either unit has fewer than 3 points.
std::vector<RigidCandidate> shapeCandidates(const SpatialUnit& before, const SpatialUnit& after,
                                            const DenseChecker& checker, const MotionRefiner& refiner,
                                            const ShapeRegistrationConfig& config, RandomGenerator& rng);

}  // namespace singulate::perception
