#include "perception/push_evaluation.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate::perception {

void PushEvaluationConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  auto f = [&](const char* name) { return path.empty() ? std::string(name) : path + "." + name; };
  matching.validate(p, file, f("matching"));
  sparse.validate(p, file, f("sparse"));
  ransac.validate(p, file, f("ransac"));
  dense.validate(p, file, f("dense"));
  shape.validate(p, file, f("shape"));
  p->check(min_sparse_pairs >= 3, file, f("min_sparse_pairs"), fmt::format("must be at least 3, got {}", min_sparse_pairs));
  p->check(refine_iterations >= 0, file, f("refine_iterations"),
           fmt::format("must not be negative, got {}", refine_iterations));
}

void PushEvaluationConfig::load(YamlFields& y) {
  auto section = [&](const char* key, auto* config) {
    YamlFields child = y.child(key);
    config->load(child);
    child.finish();
  };
  section("matching", &matching);
  section("sparse", &sparse);
  section("ransac", &ransac);
  section("dense", &dense);
  section("shape", &shape);
  std::string method;
  y.read("registration", &method);
  if (method == "sparse_then_shape") {
    registration = RegistrationMethod::kSparseThenShape;
  } else if (method == "sparse") {
    registration = RegistrationMethod::kSparse;
  } else if (method == "shape") {
    registration = RegistrationMethod::kShape;
  } else if (!method.empty()) {
    y.problems()->add(y.file(), y.fieldPath("registration"),
                      fmt::format("expected 'sparse_then_shape', 'sparse' or 'shape', got '{}'", method));
  }
  y.read("min_sparse_pairs", &min_sparse_pairs);
  y.read("refine_iterations", &refine_iterations);
}

void accumulate(const PushEvaluation& evaluation, LikelihoodAccumulator* accumulator) {
  if (evaluation.outcome == PushOutcome::kTopologyChange) {
    accumulator->reset();
  } else if (evaluation.outcome == PushOutcome::kEvaluated && evaluation.likelihood_ratio) {
    accumulator->add(*evaluation.likelihood_ratio);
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

std::string toString(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::kSparseThenShape: return "sparse_then_shape";
    case RegistrationMethod::kSparse: return "sparse";
    case RegistrationMethod::kShape: return "shape";
  }
  return "?";
}

PushEvaluation evaluatePush(const Frame& before_frame, const SceneState& before_scene, const Frame& after_frame,
                            const SceneState& after_scene, int target_id, const PushEvaluationConfig& config,
                            const LikelihoodModel& model, RandomGenerator& rng) {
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
      matchUnits(before_frame, before_scene, after_frame, after_scene, target_id, config.matching);
  e.moved_before_ids = match.moved_before_ids;
  e.moved_after_ids = match.moved_after_ids;
  e.reason = match.reason;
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
      // 4. Dense check of every candidate.
      for (RigidCandidate& c : e.candidates) c.dense_score = checker.score(c.motion_B);
    }
    if (e.candidates.empty() && config.registration == RegistrationMethod::kSparseThenShape) use_shape = true;
  }
  // 5. Shape-based registration for textureless units.
  if (use_shape) {
    e.registration_used = "shape";
    e.candidates = shapeCandidates(before, after, checker, config.shape, rng);
  }
  if (e.candidates.empty()) {
    e.outcome = PushOutcome::kNoTransform;
    e.reason = fmt::format("no candidate motion: {} sparse pairs (need {}) and no shape candidate", e.num_sparse_pairs,
                           config.min_sparse_pairs);
    return e;
  }

  // Keep the best-scoring candidate; polish a sparse winner with a few ICP steps.
  e.best_candidate = 0;
  for (std::size_t i = 1; i < e.candidates.size(); ++i) {
    if (e.candidates[i].dense_score > e.candidates[static_cast<std::size_t>(e.best_candidate)].dense_score) {
      e.best_candidate = static_cast<int>(i);
    }
  }
  RigidCandidate best = e.candidates[static_cast<std::size_t>(e.best_candidate)];
  if (best.source == CandidateSource::kSparse && config.refine_iterations > 0) {
    const Eigen::Isometry3d refined = checker.refine(best.motion_B, config.refine_iterations);
    const double refined_score = checker.score(refined);
    if (refined_score >= best.dense_score) {
      best.motion_B = refined;
      best.dense_score = refined_score;
    }
  }
  e.best_motion_B = best.motion_B;
  e.best_score = best.dense_score;
  // Translation measured at the unit, not at the base origin, where the rotation would add to it.
  e.translation_m = (best.motion_B * before.centroid_B - before.centroid_B).norm();
  e.rotation_deg = rotationAngleDeg(best.motion_B);

  // 6. Per-push likelihood ratio.
  e.motion_class = model.classify(e.translation_m, e.rotation_deg);
  e.likelihood_ratio = model.ratio(e.best_score, e.motion_class);
  e.outcome = PushOutcome::kEvaluated;
  e.reason = fmt::format("{}; best of {} {} candidates scores {:.3f} ({} motion)", match.reason, e.candidates.size(),
                         e.registration_used, e.best_score, toString(e.motion_class));
  return e;
}

}  // namespace singulate::perception
