#pragma once
// Evaluation of one push (paper Sec. V-B to V-D, VI-D): match the target across the
// before and after frames, find candidate rigid motions (sparse corners + cascaded
// RANSAC, or shape-based registration), bring each within the motion model of an item
// on the table, refine the best ones on the dense points (ICP), keep the one the dense
// check likes best, and turn its score and motion into a per-push likelihood ratio.
// Base frame throughout.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/random.h"
#include "frame/frame.h"
#include "perception/dense_check.h"
#include "perception/likelihood_model.h"
#include "perception/motion_refinement.h"
#include "perception/rigid_ransac.h"
#include "perception/segmentation.h"
#include "perception/shape_registration.h"
#include "perception/sparse_correspondences.h"
#include "perception/split_evidence.h"
#include "perception/surface_levels.h"
#include "perception/unit_matching.h"

namespace singulate::perception {

/// Which candidate generator(s) evaluatePush uses.
enum class RegistrationMethod {
  kSparseThenShape,  ///< sparse corners; shape-based when fewer than min_sparse_pairs pairs (default)
  kSparse,           ///< sparse corners only
  kShape,            ///< shape-based only (textureless items)
};
/// The YAML and JSON names of the registration methods (common/config_fields.h).
constexpr std::array<std::pair<RegistrationMethod, const char*>, 3> enumNames(RegistrationMethod) {
  return {{{RegistrationMethod::kSparseThenShape, "sparse_then_shape"},
           {RegistrationMethod::kSparse, "sparse"},
           {RegistrationMethod::kShape, "shape"}}};
}

struct PushEvaluationConfig {
  UnitMatchingConfig matching;
  SparseCorrespondenceConfig sparse;
  RigidRansacConfig ransac;
  DenseCheckConfig dense;
  ShapeRegistrationConfig shape;
  MotionRefinementConfig refinement;  ///< the motion model and ICP on the best candidates
  SplitEvidenceConfig split;          ///< what the best motion leaves unexplained
  SurfaceLevelsConfig levels;         ///< height steps in the target's top surface (evidence beyond motion)
  VisibilityConfig visibility;        ///< which points the evidence scores count
  RegistrationMethod registration = RegistrationMethod::kSparseThenShape;
  int min_sparse_pairs = 8;   ///< fewer pairs than this counts as "textureless"

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("matching", matching);
    f("sparse", sparse);
    f("ransac", ransac);
    f("dense", dense);
    f("shape", shape);
    f("registration", registration);
    f("min_sparse_pairs", min_sparse_pairs);
    f("split", split);
    f("levels", levels);
    f("visibility", visibility);
    f("refinement", refinement);
  }
};

enum class PushOutcome {
  kNoMotion,        ///< nothing moved: no evidence, the accumulator is unchanged
  kTopologyChange,  ///< evidence of several items: the caller resets the target
  kEvaluated,       ///< one moved unit, a best transform and a likelihood ratio
  kNoTransform,     ///< one moved unit but no candidate motion was found
};

/// Everything one push evaluation found, for the CLI and the episode log.
struct PushEvaluation {
  PushOutcome outcome = PushOutcome::kNoMotion;
  std::string reason;  ///< a sentence saying why this outcome
  int target_before_id = 0;
  int target_after_id = 0;  ///< 0 unless kEvaluated / kNoTransform
  std::vector<int> moved_before_ids;
  std::vector<int> moved_after_ids;
  bool topology_change = false;
  std::string topology_reason;  ///< empty unless topology_change
  std::string registration_used;  ///< "sparse", "shape" or "" when none ran
  int num_corners = 0;
  int num_sparse_pairs = 0;
  SparseCorrespondences sparse;            ///< the pairs, for pictures
  std::vector<RigidCandidate> candidates;  ///< every candidate with its dense score, in generation order
  int best_candidate = -1;                 ///< index into candidates, -1 when none
  Eigen::Isometry3d best_motion_B = Eigen::Isometry3d::Identity();  ///< before -> after, base frame
  /// The best motion's dense score, over the points the after frame can judge when
  /// visibility.enabled (DenseChecker::visibleScore), else over all before points.
  double best_score = 0.0;
  double all_points_score = 0.0;  ///< the best motion's dense score over all before points (the paper's)
  double tight_score = 0.0;       ///< best_score's counterpart at split.tight_radius (split_evidence.h)
  double split_gain = 0.0;   ///< before points a second motion explains and the best does not, fraction
  double feature_value = 0.0;  ///< what the model's histograms count (LikelihoodModel::featureValue)
  /// The before target's top-surface levels: set whenever the target was found, whatever the outcome.
  SurfaceLevels target_levels;
  Eigen::Vector3d target_centroid_B = Eigen::Vector3d::Zero();  ///< before centroid, where motions are measured
  double translation_m = 0.0;  ///< displacement of the target's before centroid under the best motion, m
  double rotation_deg = 0.0;   ///< rotation angle of the best motion, degrees
  MotionClass motion_class = MotionClass::kSmall;
  /// The per-push ratio (LikelihoodModel::pushRatio): the feature's ratio times the split-gain
  /// ratio; set only when kEvaluated.
  std::optional<double> likelihood_ratio;
  /// The split gain's part of likelihood_ratio (LikelihoodModel::splitGainRatio).
  double split_gain_ratio = 1.0;
  /// The model's levels ratio of target_levels (LikelihoodModel::levelsRatio); taken once per target.
  double levels_ratio = 1.0;
};

/// Evaluates a push of target `target_id` (a unit of before_scene). The scenes must be
/// segmentations of the given frames. `expected_shift_B` is the push's expected motion of the
/// target on the table (direction times length; zero when unknown), which unit matching uses
/// to follow the target among changed neighbours. Throws InputError for an unknown target id,
/// a bad config or frames of different cameras; everything else is an outcome. Draws from
/// `rng` only.
PushEvaluation evaluatePush(const Frame& before_frame, const SceneState& before_scene, const Frame& after_frame,
                            const SceneState& after_scene, int target_id, const PushEvaluationConfig& config,
                            const LikelihoodModel& model, RandomGenerator& rng,
                            const Eigen::Vector2d& expected_shift_B = Eigen::Vector2d::Zero());

/// Folds one push into a target's evidence: a topology change resets it (the target is
/// gone), an evaluated push multiplies in its ratio, and the first on the target its levels
/// ratio too (the target's top looks the same push after push, so that evidence counts
/// once); anything else leaves it unchanged.
void accumulate(const PushEvaluation& evaluation, LikelihoodAccumulator* accumulator);

std::string toString(PushOutcome outcome);

}  // namespace singulate::perception
