// Tests for decision/failed_spots: one rule for which spot a centroid is at.
#include "decision/failed_spots.h"

#include <gtest/gtest.h>

namespace singulate::decision {
namespace {

TEST(FailedSpots, ACentroidWithinTheRadiusIsAtTheSpotAndFartherIsNot) {
  FailedSpots spots(0.03);
  spots.giveUp({0.70, 0.00, 0.80}, 1, "blocked");
  ASSERT_NE(spots.at({0.72, 0.01, 0.75}), nullptr);  // height does not count
  EXPECT_EQ(spots.at({0.72, 0.01, 0.75})->why, "blocked");
  EXPECT_EQ(spots.at({0.74, 0.00, 0.80}), nullptr);
  EXPECT_TRUE(spots.sameSpot({0.70, 0.0, 0.0}, {0.70, 0.03, 0.0}));
  EXPECT_FALSE(spots.sameSpot({0.70, 0.0, 0.0}, {0.70, 0.031, 0.0}));
}

TEST(FailedSpots, GiveUpsAreCountedOnTheSpotTheyAreReadFrom) {
  // Two spots 4 cm apart (closer than two radii): a centroid 2.5 cm from the first and
  // 1.5 cm from the second is at both. Its give-up goes to the nearer one, and that is
  // the one a lookup returns, so the count a unit is judged by includes its own give-ups.
  FailedSpots spots(0.03);
  spots.giveUp({0.70, 0.00, 0.0}, 1, "first");
  spots.giveUp({0.70, 0.04, 0.0}, 1, "second");
  ASSERT_EQ(spots.spots().size(), 2u);
  const Eigen::Vector3d between(0.70, 0.025, 0.0);
  spots.giveUp(between, 1, "between");
  ASSERT_EQ(spots.spots().size(), 2u);
  const FailedSpots::Spot* spot = spots.at(between);
  ASSERT_NE(spot, nullptr);
  EXPECT_EQ(spot->times_given_up, 2);
  EXPECT_EQ(spot->why, "between");
  EXPECT_DOUBLE_EQ(spot->centroid_B.y(), 0.04);
  EXPECT_EQ(spots.at({0.70, -0.01, 0.0})->times_given_up, 1);
}

TEST(FailedSpots, AGiveUpAwayFromEverySpotStartsANewOne) {
  FailedSpots spots(0.03);
  EXPECT_EQ(spots.at({0.0, 0.0, 0.0}), nullptr);
  spots.giveUp({0.0, 0.0, 0.0}, 2, "a");
  spots.giveUp({0.1, 0.0, 0.0}, 1, "b");
  ASSERT_EQ(spots.spots().size(), 2u);
  EXPECT_EQ(spots.spots()[0].times_given_up, 2);
  EXPECT_EQ(spots.spots()[1].times_given_up, 1);
}

}  // namespace
}  // namespace singulate::decision
