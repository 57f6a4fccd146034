// Unit matching on rendered, noisy Kinect frames of a pile that did not move: two
// captures differ only by sensor noise, so every spatial unit must read as stationary.
// (On the noise-free synthetic frames of tests/perception/ this is trivial; here it
// checks that the stationarity test copes with the simulated Kinect's depth noise,
// quantisation, lateral jitter and edge dropout.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "common/paths.h"
#include "common/random.h"
#include "perception/perception_config.h"
#include "perception/segmentation.h"
#include "perception/unit_matching.h"
#include "sim/world/scene.h"
#include "sim/world/scene_camera.h"

namespace singulate::sim {
namespace {

TEST(StationarityOnRenderedFrames, EveryUnitOfAStillPileIsStationaryUnderKinectNoise) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_b.yaml"));
  // Defaults. With a fixed 5 mm "near" distance and a 3x3 window the lowest unit here
  // read 0.867 unchanged; with the range-scaled distance, the 5x5 window and occluded or
  // missing points left out it reads 0.987 (threshold 0.95).
  const perception::PerceptionConfig config;
  double lowest = 1.0;
  int units = 0;
  for (std::uint64_t seed : {101u, 102u, 103u}) {
    auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
    SceneCamera camera(*scene);
    RandomGenerator noise_a(deriveSeed(seed, 1)), noise_b(deriveSeed(seed, 2));
    const Frame before = camera.capture(noise_a);
    const Frame after = camera.capture(noise_b);
    RandomGenerator rng(seed);
    const auto seg_before = perception::segmentScene(before, config.segmentation, rng);
    const auto seg_after = perception::segmentScene(after, config.segmentation, rng);
    ASSERT_EQ(seg_before.status, perception::SegmentationStatus::kOk);
    ASSERT_EQ(seg_after.status, perception::SegmentationStatus::kOk);
    ASSERT_FALSE(seg_before.scene.units.empty());
    const int target = seg_before.scene.units.front().id;
    const perception::UnitMatchResult m = perception::matchUnits(
        before, seg_before.scene, after, seg_after.scene, target, config.push_evaluation.matching);
    for (double f : m.before_unchanged_fraction) lowest = std::min(lowest, f), ++units;
    for (double f : m.after_unchanged_fraction) lowest = std::min(lowest, f);
    EXPECT_EQ(m.outcome, perception::MatchOutcome::kNoMotion) << "seed " << seed << ": " << m.reason;
  }
  RecordProperty("lowest_unchanged_fraction", std::to_string(lowest));
  std::printf("lowest unchanged fraction over %d units: %.3f\n", units, lowest);
}

}  // namespace
}  // namespace singulate::sim
