// Tests for perception/unit_matching: stationary units, single moved unit, topology changes.
#include "perception/unit_matching.h"

#include <gtest/gtest.h>

#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

using testing::boxOnTable;
using testing::movedBox;
using testing::renderScene;
using testing::segmentOrDie;
using testing::SyntheticScene;
using testing::unitIdNear;

SyntheticScene threeBoxes() {
  SyntheticScene s;
  s.boxes.push_back(boxOnTable(0.70, -0.15, 0.0, {0.08, 0.06, 0.05}, 1));
  s.boxes.push_back(boxOnTable(0.72, 0.00, 0.3, {0.06, 0.06, 0.08}, 2));
  s.boxes.push_back(boxOnTable(0.85, 0.15, -0.2, {0.10, 0.05, 0.04}, 3));
  return s;
}

struct Pair {
  Frame before_frame, after_frame;
  SceneState before, after;
};

Pair render(const SyntheticScene& a, const SyntheticScene& b) {
  Pair p{renderScene(a), renderScene(b), {}, {}};
  p.before = segmentOrDie(p.before_frame);
  p.after = segmentOrDie(p.after_frame);
  return p;
}

// matchUnits on a rendered pair, the target a unit of its before scene.
UnitMatchResult match(const Pair& p, int target, const UnitMatchingConfig& config = {}) {
  return matchUnits(p.before_frame, p.before, p.after_frame, p.after, target, config);
}

TEST(UnitMatchingConfig, DefaultsValidate) {
  Problems p;
  UnitMatchingConfig{}.validate(&p, "f", "matching");
  EXPECT_TRUE(p.empty());
  UnitMatchingConfig bad;
  bad.stationary_min_fraction = 1.5;
  bad.validate(&p, "f", "matching");
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "matching.stationary_min_fraction");
}

TEST(UnitMatchingConfig, AMovedSizeRatioBetweenZeroAndOneIsNamed) {
  for (const double ratio : {0.0, 1.0, 10.0}) {
    Problems p;
    UnitMatchingConfig c;
    c.moved_size_ratio = ratio;
    c.validate(&p, "f", "matching");
    EXPECT_TRUE(p.empty()) << ratio;
  }
  for (const double ratio : {0.5, -1.0, 11.0}) {
    Problems p;
    UnitMatchingConfig c;
    c.moved_size_ratio = ratio;
    c.validate(&p, "f", "matching");
    ASSERT_EQ(p.list().size(), 1u) << ratio;
    EXPECT_EQ(p.list()[0].field, "matching.moved_size_ratio");
  }
}

TEST(UnitMatchingConfig, NearDistanceGrowsWithRangeLikeKinectQuantisation) {
  const UnitMatchingConfig c;
  // Step at z: z^2 * 0.125 px / (525 px * 0.075 m); "near" = max(5 mm, 2.5 steps).
  EXPECT_DOUBLE_EQ(c.nearDistance(0.5, 525.0), 0.005);  // 2.5 steps = 1.98 mm
  EXPECT_NEAR(c.nearDistance(1.1, 525.0), 2.5 * 1.21 * 0.125 / (525.0 * 0.075), 1e-12);  // 9.6 mm
  EXPECT_GT(c.nearDistance(2.0, 525.0), c.nearDistance(1.5, 525.0));
}

// Rewrites the after frame's depth at every other pixel of one unit by `dz` metres
// (0 = no reading), leaving its colour alone.
Frame withDepthChanged(const Frame& frame, const SpatialUnit& unit, double dz, bool drop) {
  Frame f = frame;
  f.depth = frame.depth.clone();
  const int width = frame.intrinsics.width;
  for (std::size_t i = 0; i < unit.pixel_indices.size(); i += 2) {
    const int u = unit.pixel_indices[i] % width, v = unit.pixel_indices[i] / width;
    auto& d = f.depth.at<std::uint16_t>(v, u);
    d = drop ? 0 : static_cast<std::uint16_t>(d + dz / frame.depth_scale);
  }
  return f;
}

TEST(UnitMatching, PointsCoveredOrWithoutDepthInTheOtherFrameAreLeftOut) {
  const Pair p = render(threeBoxes(), threeBoxes());
  const int still = unitIdNear(p.before, 0.70, -0.15);
  const SpatialUnit& unit = *p.before.find(still);
  UnitMatchingConfig config;
  config.stationary_window_px = 0;  // judge each point by its own pixel only
  auto fraction = [&](const Frame& after) {
    return matchUnits(p.before_frame, p.before, after, p.after, still, config)
        .before_unchanged_fraction[static_cast<std::size_t>(still - 1)];
  };
  // Something 5 cm in front of half the points: they may just be hidden, so not changed.
  EXPECT_DOUBLE_EQ(fraction(withDepthChanged(p.after_frame, unit, -0.05, false)), 1.0);
  // No depth reading there (shadow, dropout): says nothing either.
  EXPECT_DOUBLE_EQ(fraction(withDepthChanged(p.after_frame, unit, 0.0, true)), 1.0);
  // The camera sees 5 cm past half the points: they are gone, so the unit changed.
  EXPECT_NEAR(fraction(withDepthChanged(p.after_frame, unit, 0.05, false)), 0.5, 0.01);
}

TEST(UnitMatching, NothingMovedIsNoMotion) {
  const Pair p = render(threeBoxes(), threeBoxes());
  const UnitMatchResult r = match(p, 1);
  EXPECT_EQ(r.outcome, MatchOutcome::kNoMotion);
  EXPECT_TRUE(r.moved_before_ids.empty());
  EXPECT_TRUE(r.moved_after_ids.empty());
  for (double f : r.before_unchanged_fraction) EXPECT_EQ(f, 1.0);
}

TEST(UnitMatching, OnlyTheTargetMoved) {
  SyntheticScene after = threeBoxes();
  after.boxes[1] = movedBox(after.boxes[1], 0.04, 0.0, 0.1);
  const Pair p = render(threeBoxes(), after);
  const int target = unitIdNear(p.before, 0.72, 0.0);
  const UnitMatchResult r = match(p, target);
  ASSERT_EQ(r.outcome, MatchOutcome::kSingleMoved) << r.reason;
  EXPECT_EQ(r.moved_before_ids, std::vector<int>{target});
  EXPECT_EQ(r.target_after_id, unitIdNear(p.after, 0.76, 0.0));
  // The other two units are stationary.
  EXPECT_EQ(r.moved_after_ids.size(), 1u);
}

TEST(UnitMatching, SmallPushOfATexturedBoxIsNotStationary) {
  // 1 cm: most top-face pixels still see the box at the same depth, but the texture moved.
  SyntheticScene after = threeBoxes();
  after.boxes[0] = movedBox(after.boxes[0], 0.01, 0.0, 0.0);
  const Pair p = render(threeBoxes(), after);
  const int target = unitIdNear(p.before, 0.70, -0.15);
  const UnitMatchResult r = match(p, target);
  EXPECT_EQ(r.outcome, MatchOutcome::kSingleMoved) << r.reason;
}

TEST(UnitMatching, TargetSplitIsATopologyChange) {
  SyntheticScene before;
  before.boxes.push_back(boxOnTable(0.75, -0.04, 0.0, {0.08, 0.08, 0.05}, 1));
  before.boxes.push_back(boxOnTable(0.75, 0.04, 0.0, {0.08, 0.08, 0.05}, 2));
  SyntheticScene after = before;
  after.boxes[1] = movedBox(after.boxes[1], 0.0, 0.05, 0.0);
  after.boxes[0] = movedBox(after.boxes[0], 0.01, -0.01, 0.0);
  const Pair p = render(before, after);
  ASSERT_EQ(p.before.units.size(), 1u);
  ASSERT_EQ(p.after.units.size(), 2u);
  const UnitMatchResult r = match(p, 1);
  EXPECT_EQ(r.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(r.reason.find("split"), std::string::npos) << r.reason;
}

TEST(UnitMatching, ATargetThatCameOutHalfItsSizeShedAPart) {
  // Two touching boxes, one unit; after the push one of them lies 4 cm on and the other is
  // not seen at all (a box pushed off an item that stays hidden under or behind it).
  SyntheticScene before;
  before.boxes.push_back(boxOnTable(0.75, -0.04, 0.0, {0.08, 0.08, 0.05}, 1));
  before.boxes.push_back(boxOnTable(0.75, 0.04, 0.0, {0.08, 0.08, 0.05}, 2));
  SyntheticScene after;
  after.boxes.push_back(movedBox(before.boxes[0], 0.0, -0.04, 0.0));
  const Pair p = render(before, after);
  ASSERT_EQ(p.before.units.size(), 1u);
  ASSERT_EQ(p.after.units.size(), 1u);
  const UnitMatchResult r = match(p, 1);
  EXPECT_EQ(r.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(r.reason.find("shed or gained a part"), std::string::npos) << r.reason;
  // The paper's rule: the one changed unit is the target, whatever its size.
  UnitMatchingConfig paper;
  paper.moved_size_ratio = 0.0;
  const UnitMatchResult q = match(p, 1, paper);
  EXPECT_EQ(q.outcome, MatchOutcome::kSingleMoved) << q.reason;
  EXPECT_EQ(q.target_after_id, 1);
}

TEST(UnitMatching, TargetPushedAgainstAStillUnitIsAMergeNotASingleMove) {
  // Before: two units 4 cm apart. After: the target touches the other, which stayed where it
  // was, and both are one unit. Only one before unit and one after unit changed, but the after
  // unit is the target and the still unit together.
  SyntheticScene before;
  before.boxes.push_back(boxOnTable(0.75, -0.07, 0.0, {0.06, 0.06, 0.05}, 1));
  before.boxes.push_back(boxOnTable(0.75, 0.04, 0.0, {0.08, 0.08, 0.05}, 2));
  SyntheticScene after = before;
  after.boxes[0] = movedBox(after.boxes[0], 0.0, 0.04, 0.0);
  const Pair p = render(before, after);
  ASSERT_EQ(p.before.units.size(), 2u);
  ASSERT_EQ(p.after.units.size(), 1u);
  const int target = unitIdNear(p.before, 0.75, -0.07);
  const UnitMatchResult r = match(p, target);
  EXPECT_EQ(r.moved_before_ids, std::vector<int>{target});
  EXPECT_EQ(r.moved_after_ids.size(), 1u);
  EXPECT_EQ(r.outcome, MatchOutcome::kTopologyChange) << r.reason;
  EXPECT_NE(r.reason.find("merged with unit " + std::to_string(unitIdNear(p.before, 0.75, 0.04))), std::string::npos)
      << r.reason;
  // Pushed alongside the other unit without touching it, the target moved alone.
  SyntheticScene apart = before;
  apart.boxes[0] = movedBox(apart.boxes[0], 0.03, 0.0, 0.0);
  const Pair q = render(before, apart);
  ASSERT_EQ(q.after.units.size(), 2u);
  const UnitMatchResult s = match(q, target);
  EXPECT_EQ(s.outcome, MatchOutcome::kSingleMoved) << s.reason;
}

TEST(UnitMatching, AnotherUnitMovingWithTheTargetPairsAndTheTargetIsFollowed) {
  SyntheticScene after = threeBoxes();
  after.boxes[0] = movedBox(after.boxes[0], 0.03, 0.0, 0.0);
  after.boxes[2] = movedBox(after.boxes[2], 0.0, 0.03, 0.0);
  const Pair p = render(threeBoxes(), after);
  const int target = unitIdNear(p.before, 0.70, -0.15);
  const UnitMatchResult r = match(p, target);
  EXPECT_EQ(r.moved_before_ids.size(), 2u);
  ASSERT_EQ(r.outcome, MatchOutcome::kSingleMoved) << r.reason;
  EXPECT_EQ(r.target_after_id, unitIdNear(p.after, 0.73, -0.15));
  EXPECT_NE(r.reason.find("followed among 2 before and 2 after"), std::string::npos) << r.reason;
  // The paper's rule: any other moved unit is a topology change.
  UnitMatchingConfig paper;
  paper.pair_moved_units = false;
  const UnitMatchResult strict = match(p, target, paper);
  EXPECT_EQ(strict.outcome, MatchOutcome::kTopologyChange);
  // A neighbour pushed farther than pair_max_distance_m does not pair.
  UnitMatchingConfig near;
  near.pair_max_distance_m = 0.02;
  const UnitMatchResult far = match(p, target, near);
  EXPECT_EQ(far.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(far.reason.find("pair_max_distance_m"), std::string::npos) << far.reason;
  // The target stationary while another unit moved is a topology change.
  const int still = unitIdNear(p.before, 0.72, 0.0);
  const UnitMatchResult s = match(p, still);
  EXPECT_EQ(s.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(s.reason.find("did not move"), std::string::npos) << s.reason;
}

TEST(UnitMatching, TheTargetIsFollowedThroughANeighboursSplitButNotThroughItsOwn) {
  // The target moves 3 cm; a neighbour made of two boxes moves too and comes apart.
  SyntheticScene before = threeBoxes();
  before.boxes[2] = boxOnTable(0.85, 0.13, 0.0, {0.06, 0.04, 0.04}, 3);
  before.boxes.push_back(boxOnTable(0.85, 0.17, 0.0, {0.06, 0.04, 0.04}, 4));
  SyntheticScene after = before;
  after.boxes[0] = movedBox(after.boxes[0], 0.03, 0.0, 0.0);
  after.boxes[2] = movedBox(after.boxes[2], 0.01, -0.01, 0.0);
  after.boxes[3] = movedBox(after.boxes[3], 0.0, 0.04, 0.0);
  const Pair p = render(before, after);
  ASSERT_EQ(p.before.units.size(), 3u);
  ASSERT_EQ(p.after.units.size(), 4u);
  const int target = unitIdNear(p.before, 0.70, -0.15);
  const UnitMatchResult r = match(p, target);
  EXPECT_EQ(r.moved_before_ids.size(), 2u);
  EXPECT_EQ(r.moved_after_ids.size(), 3u);
  ASSERT_EQ(r.outcome, MatchOutcome::kSingleMoved) << r.reason;
  EXPECT_EQ(r.target_after_id, unitIdNear(p.after, 0.73, -0.15));
  EXPECT_NE(r.reason.find("followed among 2 before and 3 after"), std::string::npos) << r.reason;
  // The two-box unit as the target: its nearest part is half its size, so it split.
  const int pair = unitIdNear(p.before, 0.85, 0.15);
  const UnitMatchResult split = match(p, pair);
  EXPECT_EQ(split.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(split.reason.find("differ in size"), std::string::npos) << split.reason;
  // A size ratio loose enough to take a half for the whole still sees the other half.
  UnitMatchingConfig loose;
  loose.pair_size_ratio = 2.5;
  const UnitMatchResult halves = match(p, pair, loose);
  EXPECT_EQ(halves.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(halves.reason.find("the target split"), std::string::npos) << halves.reason;
}

TEST(UnitMatching, TheTargetIsLookedForWhereThePushWasExpectedToLeaveIt) {
  // A small box pushed 5 cm toward a large one, which it pushes 4 cm along: the small box's
  // new centroid lies inside the large box's old footprint, 3 cm from its own.
  SyntheticScene before;
  before.boxes.push_back(boxOnTable(0.70, -0.065, 0.0, {0.04, 0.04, 0.05}, 1));
  before.boxes.push_back(boxOnTable(0.70, 0.03, 0.0, {0.10, 0.10, 0.05}, 2));
  before.boxes.push_back(boxOnTable(0.90, -0.20, 0.0, {0.06, 0.06, 0.05}, 3));
  SyntheticScene after = before;
  after.boxes[0] = movedBox(after.boxes[0], 0.0, 0.05, 0.0);
  after.boxes[1] = movedBox(after.boxes[1], 0.0, 0.04, 0.0);
  const Pair p = render(before, after);
  ASSERT_EQ(p.before.units.size(), 3u);
  ASSERT_EQ(p.after.units.size(), 3u);
  const int target = unitIdNear(p.before, 0.70, -0.065);
  const Eigen::Vector2d push_shift_B(0.0, 0.05);
  const UnitMatchResult r =
      matchUnits(p.before_frame, p.before, p.after_frame, p.after, target, UnitMatchingConfig{}, push_shift_B);
  ASSERT_EQ(r.outcome, MatchOutcome::kSingleMoved) << r.reason;
  EXPECT_EQ(r.target_after_id, unitIdNear(p.after, 0.70, -0.015));
  // Looked for where it was, the small box seems to have become part of the large one.
  const UnitMatchResult unknown_shift = match(p, target);
  EXPECT_EQ(unknown_shift.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(unknown_shift.reason.find("nearer another changed unit's footprint"), std::string::npos)
      << unknown_shift.reason;
  UnitMatchingConfig where_it_was;
  where_it_was.follow_expected_shift = false;
  const UnitMatchResult off =
      matchUnits(p.before_frame, p.before, p.after_frame, p.after, target, where_it_was, push_shift_B);
  EXPECT_EQ(off.outcome, MatchOutcome::kTopologyChange) << off.reason;
  // The large box as the target, pushed 4 cm the same way, is followed either way.
  const int large = unitIdNear(p.before, 0.70, 0.03);
  const UnitMatchResult l = matchUnits(p.before_frame, p.before, p.after_frame, p.after, large, UnitMatchingConfig{},
                                       Eigen::Vector2d(0.0, 0.04));
  ASSERT_EQ(l.outcome, MatchOutcome::kSingleMoved) << l.reason;
  EXPECT_EQ(l.target_after_id, unitIdNear(p.after, 0.70, 0.07));
}

TEST(UnitMatching, VanishedTargetIsATopologyChange) {
  SyntheticScene after = threeBoxes();
  after.boxes.erase(after.boxes.begin());
  const Pair p = render(threeBoxes(), after);
  const int target = unitIdNear(p.before, 0.70, -0.15);
  const UnitMatchResult r = match(p, target);
  EXPECT_EQ(r.outcome, MatchOutcome::kTopologyChange);
  EXPECT_NE(r.reason.find("vanished"), std::string::npos) << r.reason;
}

TEST(UnitMatching, UnknownTargetThrowsNamingValidIds) {
  const Pair p = render(threeBoxes(), threeBoxes());
  try {
    match(p, 42);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no unit with id 42"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1, 2, 3]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace singulate::perception
