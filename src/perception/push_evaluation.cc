#include "perception/push_evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/yaml_fields.h"

namespace singulate::perception {
namespace {

// How well a motion fits: its dense score and its tight-radius score together. The dense
// check's radius (6 mm) cannot tell apart motions a few millimetres apart, the tight one can.
double fitQuality(const RigidCandidate& c) { return c.dense_score + c.tight_score; }

// Turns `best` about the vertical through where it moves the unit's centroid, over
// +-yaw_scan_deg in yaw_scan_step_deg steps, and keeps the turn whose tight-radius score is
// best if it beats the unturned motion's by yaw_scan_min_gain and fits at least as well
// overall (a gain within the noise would only quantise a good motion to the step). Geometry
// alone cannot fix the turn of a round item about its own axis; its texture, seen by the
// colour-aware dense check, can. The scan is coarse (4 steps apart), then fine around the best.
void scanYaw(const DenseChecker& checker, const Eigen::Vector3d& centroid_B, const MotionRefinementConfig& config,
             double tight_radius, RigidCandidate* best) {
  if (config.yaw_scan_deg <= 0) return;
  const Eigen::Vector3d pivot = best->motion_B * centroid_B;
  const double step_rad = config.yaw_scan_step_deg * M_PI / 180.0;
  const int steps = static_cast<int>(std::floor(config.yaw_scan_deg / config.yaw_scan_step_deg + 1e-9));
  const Eigen::Isometry3d start = best->motion_B;
  auto turned = [&](int k) {
    return Eigen::Isometry3d(Eigen::Translation3d(pivot) * Eigen::AngleAxisd(k * step_rad, Eigen::Vector3d::UnitZ()) *
                             Eigen::Translation3d(-pivot) * start);
  };
  int best_k = 0;
  double best_tight = best->tight_score;
  auto consider = [&](int k) {
    if (k == 0 || k < -steps || k > steps) return;
    const double tight = checker.score(turned(k), tight_radius);
    if (tight > best_tight) {
      best_tight = tight;
      best_k = k;
    }
  };
  constexpr int kCoarse = 4;
  for (int k = -steps; k <= steps; k += kCoarse) consider(k);
  const int coarse_k = best_k;
  for (int k = coarse_k - kCoarse + 1; k < coarse_k + kCoarse; ++k) consider(k);
  if (best_k == 0 || best_tight < best->tight_score + config.yaw_scan_min_gain) return;
  RigidCandidate candidate = *best;
  candidate.motion_B = turned(best_k);
  candidate.tight_score = best_tight;
  candidate.dense_score = checker.score(candidate.motion_B);
  if (fitQuality(candidate) >= fitQuality(*best)) *best = candidate;
}

}  // namespace

void PushEvaluationConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  matching.validate(p, file, s.field("matching"));
  sparse.validate(p, file, s.field("sparse"));
  ransac.validate(p, file, s.field("ransac"));
  dense.validate(p, file, s.field("dense"));
  shape.validate(p, file, s.field("shape"));
  refinement.validate(p, file, s.field("refinement"));
  split.validate(p, file, s.field("split"));
  levels.validate(p, file, s.field("levels"));
  visibility.validate(p, file, s.field("visibility"));
  // Checked only where both radii are valid on their own, so one bad value is one problem.
  const bool radii_valid = dense.match_radius > 0 && split.tight_radius > 0;
  s.check(!radii_valid || split.tight_radius <= dense.match_radius, "split.tight_radius",
          fmt::format("must not exceed dense.match_radius ({}), got {}", dense.match_radius, split.tight_radius));
  s.check(min_sparse_pairs >= 3, "min_sparse_pairs", fmt::format("must be at least 3, got {}", min_sparse_pairs));
}

void accumulate(const PushEvaluation& evaluation, LikelihoodAccumulator* accumulator) {
  if (evaluation.outcome == PushOutcome::kTopologyChange) {
    accumulator->reset();
  } else if (evaluation.outcome == PushOutcome::kEvaluated && evaluation.likelihood_ratio) {
    const double levels = accumulator->numPushes() == 0 ? evaluation.levels_ratio : 1.0;
    accumulator->add(levels * *evaluation.likelihood_ratio);
  }
}

std::string toString(PushOutcome outcome) {
  switch (outcome) {
    case PushOutcome::kNoMotion: return "no_motion";
    case PushOutcome::kTopologyChange: return "topology_change";
    case PushOutcome::kEvaluated: return "evaluated";
    case PushOutcome::kNoTransform: return "no_transform";
  }
  return "?";
}

PushEvaluation evaluatePush(const Frame& before_frame, const SceneState& before_scene, const Frame& after_frame,
                            const SceneState& after_scene, int target_id, const PushEvaluationConfig& config,
                            const LikelihoodModel& model, RandomGenerator& rng,
                            const Eigen::Vector2d& expected_shift_B) {
  Problems problems;
  config.validate(&problems, "<config>", "push_evaluation");
  model.validate(&problems, "<likelihood model>");
  problems.throwIfAny();
  checkFrame(before_frame, "<before frame>");
  checkFrame(after_frame, "<after frame>");
  if (before_frame.intrinsics.width != after_frame.intrinsics.width ||
      before_frame.intrinsics.height != after_frame.intrinsics.height) {
    throw InputError("<after frame>", "camera",
                     fmt::format("is {}x{} but the before frame is {}x{}", after_frame.intrinsics.width,
                                 after_frame.intrinsics.height, before_frame.intrinsics.width,
                                 before_frame.intrinsics.height));
  }

  // 1. Unit matching: only a single moved unit is evaluated further.
  PushEvaluation e;
  e.target_before_id = target_id;
  const UnitMatchResult match =
      matchUnits(before_frame, before_scene, after_frame, after_scene, target_id, config.matching, expected_shift_B);
  e.moved_before_ids = match.moved_before_ids;
  e.moved_after_ids = match.moved_after_ids;
  e.reason = match.reason;
  e.target_levels = surfaceLevels(*before_scene.find(target_id), before_scene.table, config.levels);
  if (match.outcome == MatchOutcome::kNoMotion) {
    e.outcome = PushOutcome::kNoMotion;
    return e;
  }
  if (match.outcome == MatchOutcome::kTopologyChange) {
    e.outcome = PushOutcome::kTopologyChange;
    e.topology_change = true;
    e.topology_reason = match.reason;
    return e;
  }
  e.target_after_id = match.target_after_id;
  const SpatialUnit& before = *before_scene.find(target_id);
  const SpatialUnit& after = *after_scene.find(match.target_after_id);
  e.target_centroid_B = before.centroid_B;
  const DenseChecker checker(before, after, config.dense);
  const MotionRefiner refiner(before, after, config.refinement);

  // 2-3. Sparse pairs and cascaded RANSAC, unless shape-only.
  bool use_shape = config.registration == RegistrationMethod::kShape;
  if (!use_shape) {
    e.registration_used = "sparse";
    e.sparse = findSparseCorrespondences(before_frame, after_frame, before.pixel_indices, after.pixel_indices,
                                         config.sparse);
    e.num_corners = e.sparse.num_corners;
    e.num_sparse_pairs = e.sparse.size();
    if (e.num_sparse_pairs >= config.min_sparse_pairs) {
      e.candidates = cascadedRansac(e.sparse.p_before_B, e.sparse.p_after_B, config.ransac, rng);
      // 4. Dense check of every candidate, within the motion model.
      for (RigidCandidate& c : e.candidates) {
        c.motion_B = refiner.constrain(c.motion_B);
        c.dense_score = checker.score(c.motion_B);
      }
    }
    if (e.candidates.empty() && config.registration == RegistrationMethod::kSparseThenShape) use_shape = true;
  }
  // 5. Shape-based registration for textureless units.
  if (use_shape) {
    e.registration_used = "shape";
    e.candidates = shapeCandidates(before, after, checker, refiner, config.shape, rng);
  }
  if (e.candidates.empty()) {
    e.outcome = PushOutcome::kNoTransform;
    e.reason = fmt::format("no candidate motion: {} sparse pairs (need {}) and no shape candidate", e.num_sparse_pairs,
                           config.min_sparse_pairs);
    return e;
  }

  // 6. ICP on the best-fitting candidates: a refined motion replaces its start when it fits
  // at least as well. Then keep the best, and scan its turn about the vertical.
  const double tight_radius = config.split.tight_radius;
  for (RigidCandidate& c : e.candidates) c.tight_score = checker.score(c.motion_B, tight_radius);
  std::vector<std::size_t> order(e.candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return fitQuality(e.candidates[a]) > fitQuality(e.candidates[b]);
  });
  const std::size_t num_refined = std::min(order.size(), static_cast<std::size_t>(config.refinement.refine_top));
  for (std::size_t k = 0; k < num_refined; ++k) {
    RigidCandidate& c = e.candidates[order[k]];
    RigidCandidate refined = c;
    refined.motion_B = refiner.refine(c.motion_B);
    refined.dense_score = checker.score(refined.motion_B);
    refined.tight_score = checker.score(refined.motion_B, tight_radius);
    refined.refined = true;
    if (fitQuality(refined) >= fitQuality(c)) c = refined;
  }
  e.best_candidate = 0;
  for (std::size_t i = 1; i < e.candidates.size(); ++i) {
    if (fitQuality(e.candidates[i]) > fitQuality(e.candidates[static_cast<std::size_t>(e.best_candidate)])) {
      e.best_candidate = static_cast<int>(i);
    }
  }
  RigidCandidate& best = e.candidates[static_cast<std::size_t>(e.best_candidate)];
  scanYaw(checker, before.centroid_B, config.refinement, tight_radius, &best);
  e.best_motion_B = best.motion_B;
  e.best_score = best.dense_score;
  // 7. What the best motion leaves unexplained (diagnostics, and the single-motion feature).
  std::vector<RigidCandidate> others = e.candidates;
  others.erase(others.begin() + e.best_candidate);
  const SplitEvidence split = splitEvidence(before, after, checker, best.motion_B, others, config.refinement, config.split);
  e.tight_score = split.tight_score;
  e.split_gain = split.split_gain;
  // The evidence scores count only the points the after frame can judge (the paper's count
  // every before point, so a single item half hidden after the push scored as several).
  e.all_points_score = e.best_score;
  if (config.visibility.enabled) {
    e.best_score = checker.visibleScore(best.motion_B, config.dense.match_radius, after_frame, config.visibility);
    e.tight_score = checker.visibleScore(best.motion_B, tight_radius, after_frame, config.visibility);
  }
  // Translation measured at the unit, not at the base origin, where the rotation would add to it.
  e.translation_m = (best.motion_B * before.centroid_B - before.centroid_B).norm();
  e.rotation_deg = rotationAngleDeg(best.motion_B);

  // 8. Per-push likelihood ratio.
  e.motion_class = model.classify(e.translation_m, e.rotation_deg);
  const PushScores scores{e.best_score, e.tight_score, e.split_gain};
  e.feature_value = model.featureValue(scores);
  e.likelihood_ratio = model.pushRatio(scores, e.motion_class);
  e.split_gain_ratio = model.splitGainRatio(e.split_gain);
  e.levels_ratio = model.levelsRatio(e.target_levels.step_m);
  e.outcome = PushOutcome::kEvaluated;
  e.reason = fmt::format("{}; best of {} {} candidates scores {:.3f} ({} motion)", match.reason, e.candidates.size(),
                         e.registration_used, e.best_score, toString(e.motion_class));
  return e;
}

}  // namespace singulate::perception
