// Perception benchmarks on a synthetic 640x480 frame pair of a 12-box pile,
// one box pushed 3 cm and turned 8.6 degrees. Targets: one push evaluated (segment both
// frames, match, sparse pairs, RANSAC, dense check) <= 50 ms median; one frame segmented
// <= 20 ms median. Run with --benchmark_repetitions=10 --benchmark_report_aggregates_only.
#include <benchmark/benchmark.h>

#include "common/config_fields.h"
#include "common/paths.h"
#include "frame/point_cloud.h"
#include "perception/push_evaluation.h"
#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

struct Fixture {
  Frame before, after;
  SceneState before_scene, after_scene;
  int target = 0;
  LikelihoodModel model = LikelihoodModel::load(dataPath("assets/models/likelihood_default.yaml").string());

  Fixture() {
    const testing::SyntheticScene a = testing::pileScene(12, 0.02, 3);
    testing::SyntheticScene b = a;
    b.boxes[1] = testing::movedBox(b.boxes[1], -0.03, 0.005, 0.15);
    before = testing::renderScene(a);
    after = testing::renderScene(b);
    before_scene = testing::segmentOrDie(before);
    after_scene = testing::segmentOrDie(after);
    const Eigen::Vector3d c = a.boxes[1].X_BO.translation();
    target = testing::unitIdNear(before_scene, c.x(), c.y());
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_OrganizedCloud(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(organizedCloud(f.before));
}
BENCHMARK(BM_OrganizedCloud)->Unit(benchmark::kMillisecond);

void BM_SegmentFrame(benchmark::State& state) {
  const Fixture& f = fixture();
  SegmentationConfig config;
  config.clustering = state.range(0) == 0 ? ClusteringMethod::kOrganized : ClusteringMethod::kEuclidean;
  state.SetLabel(enumName(config.clustering));
  for (auto _ : state) {
    RandomGenerator rng(1);
    const SegmentationResult r = segmentScene(f.before, config, rng);
    if (r.scene.units.size() != 12) state.SkipWithError("expected 12 units");
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SegmentFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_MatchUnits(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        matchUnits(f.before, f.before_scene, f.after, f.after_scene, f.target, UnitMatchingConfig{}));
  }
}
BENCHMARK(BM_MatchUnits)->Unit(benchmark::kMillisecond);

void BM_SparseCorrespondences(benchmark::State& state) {
  const Fixture& f = fixture();
  const UnitMatchResult m = matchUnits(f.before, f.before_scene, f.after, f.after_scene, f.target, UnitMatchingConfig{});
  const SpatialUnit& b = *f.before_scene.find(f.target);
  const SpatialUnit& a = *f.after_scene.find(m.target_after_id);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        findSparseCorrespondences(f.before, f.after, b.pixel_indices, a.pixel_indices, SparseCorrespondenceConfig{}));
  }
}
BENCHMARK(BM_SparseCorrespondences)->Unit(benchmark::kMillisecond);

void BM_RansacAndDenseCheck(benchmark::State& state) {
  const Fixture& f = fixture();
  const UnitMatchResult m = matchUnits(f.before, f.before_scene, f.after, f.after_scene, f.target, UnitMatchingConfig{});
  const SpatialUnit& b = *f.before_scene.find(f.target);
  const SpatialUnit& a = *f.after_scene.find(m.target_after_id);
  const SparseCorrespondences s =
      findSparseCorrespondences(f.before, f.after, b.pixel_indices, a.pixel_indices, SparseCorrespondenceConfig{});
  for (auto _ : state) {
    RandomGenerator rng(2);
    std::vector<RigidCandidate> c = cascadedRansac(s.p_before_B, s.p_after_B, RigidRansacConfig{}, rng);
    const DenseChecker checker(b, a, DenseCheckConfig{});
    for (RigidCandidate& cand : c) cand.dense_score = checker.score(cand.motion_B);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_RansacAndDenseCheck)->Unit(benchmark::kMillisecond);

void BM_ShapeRegistration(benchmark::State& state) {
  const Fixture& f = fixture();
  const UnitMatchResult m = matchUnits(f.before, f.before_scene, f.after, f.after_scene, f.target, UnitMatchingConfig{});
  const SpatialUnit& b = *f.before_scene.find(f.target);
  const SpatialUnit& a = *f.after_scene.find(m.target_after_id);
  for (auto _ : state) {
    RandomGenerator rng(2);
    const DenseChecker checker(b, a, DenseCheckConfig{});
    const MotionRefiner refiner(b, a, MotionRefinementConfig{});
    benchmark::DoNotOptimize(shapeCandidates(b, a, checker, refiner, ShapeRegistrationConfig{}, rng));
  }
}
BENCHMARK(BM_ShapeRegistration)->Unit(benchmark::kMillisecond);

// The paper's cascade alone: no ICP, no turn scan, no search for a second motion. Beside the
// default, it prices what the motion model and the split evidence add (arg 1: paper only).
PushEvaluationConfig evaluationConfig(bool paper_only) {
  PushEvaluationConfig c;
  if (paper_only) {
    c.refinement.refine_top = 0;
    c.refinement.yaw_scan_deg = 0;
    c.split.min_residual_points = 1000000;
  }
  return c;
}

// evaluatePush alone, on segmented scenes.
void BM_EvaluatePushOnScenes(benchmark::State& state) {
  const Fixture& f = fixture();
  const PushEvaluationConfig config = evaluationConfig(state.range(0) != 0);
  for (auto _ : state) {
    RandomGenerator rng(3);
    const PushEvaluation e =
        evaluatePush(f.before, f.before_scene, f.after, f.after_scene, f.target, config, f.model, rng);
    if (e.outcome != PushOutcome::kEvaluated) state.SkipWithError("push not evaluated");
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_EvaluatePushOnScenes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The timed whole (target <= 50 ms median): segment both frames, then evaluate the push.
void BM_EvaluatePushFull(benchmark::State& state) {
  const Fixture& f = fixture();
  const PushEvaluationConfig config = evaluationConfig(state.range(0) != 0);
  for (auto _ : state) {
    RandomGenerator rng_a(1), rng_b(2), rng(3);
    const SegmentationResult a = segmentScene(f.before, SegmentationConfig{}, rng_a);
    const SegmentationResult b = segmentScene(f.after, SegmentationConfig{}, rng_b);
    const PushEvaluation e =
        evaluatePush(f.before, a.scene, f.after, b.scene, f.target, config, f.model, rng);
    if (e.outcome != PushOutcome::kEvaluated) state.SkipWithError("push not evaluated");
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_EvaluatePushFull)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace singulate::perception

BENCHMARK_MAIN();
