#include "robot/table_reach.h"

#include <gtest/gtest.h>

#include <cmath>

namespace singulate {
namespace {

// A band 0.3-0.8 m about (0, -0.2), narrowing to 0.6 m at +90 degrees.
TableReach band() {
  TableReach reach;
  reach.centre_B = Eigen::Vector2d(0.0, -0.2);
  reach.bearing_rad = {-M_PI_2, 0.0, M_PI_2};
  reach.inner_m = {0.3, 0.3, 0.3};
  reach.outer_m = {0.8, 0.8, 0.6};
  return reach;
}

TEST(TableReach, AnUnboundedReachHasNoExcessAndTheWholeHorizonFree) {
  const TableReach reach;
  EXPECT_FALSE(reach.bounded());
  EXPECT_EQ(reach.excess(Eigen::Vector2d(5, 5), 0.1), 0.0);
  EXPECT_EQ(reach.freeDistance(Eigen::Vector2d(5, 5), Eigen::Vector2d(1, 0), 0.1, 0.3), 0.3);
}

TEST(TableReach, ExcessIsTheRadialDistanceOutsideTheShrunkBand) {
  const TableReach reach = band();
  EXPECT_EQ(reach.excess(Eigen::Vector2d(0.5, -0.2), 0.0), 0.0);
  EXPECT_NEAR(reach.excess(Eigen::Vector2d(0.9, -0.2), 0.0), 0.1, 1e-12);
  EXPECT_NEAR(reach.excess(Eigen::Vector2d(0.9, -0.2), 0.05), 0.15, 1e-12);
  EXPECT_NEAR(reach.excess(Eigen::Vector2d(0.1, -0.2), 0.0), 0.2, 1e-12);
  // At +45 degrees the outer radius is interpolated: 0.7 m.
  const Eigen::Vector2d at45 = reach.centre_B + 0.75 * Eigen::Vector2d(std::sqrt(0.5), std::sqrt(0.5));
  EXPECT_NEAR(reach.excess(at45, 0.0), 0.05, 1e-9);
  // Beyond the last bearing the last one's radii hold.
  EXPECT_NEAR(reach.excess(reach.centre_B + Eigen::Vector2d(-0.65, 0.0), 0.0), 0.05, 1e-9);
}

TEST(TableReach, FreeDistanceEndsAtTheBandsEdgeAndLetsAnOutsidePointComeBack) {
  const TableReach reach = band();
  const Eigen::Vector2d out(1, 0), in(-1, 0);
  // From 0.6 m out along +x: 0.2 m to the outer edge, 0.15 m with a 5 cm margin.
  EXPECT_NEAR(reach.freeDistance(Eigen::Vector2d(0.6, -0.2), out, 0.0, 1.0), 0.2, 0.006);
  EXPECT_NEAR(reach.freeDistance(Eigen::Vector2d(0.6, -0.2), out, 0.05, 1.0), 0.15, 0.006);
  // Inward, the inner edge: 0.3 m.
  EXPECT_NEAR(reach.freeDistance(Eigen::Vector2d(0.6, -0.2), in, 0.0, 1.0), 0.3, 0.006);
  // Capped at the horizon.
  EXPECT_EQ(reach.freeDistance(Eigen::Vector2d(0.6, -0.2), in, 0.0, 0.1), 0.1);
  // Outside the band: no room further out, room back in.
  EXPECT_EQ(reach.freeDistance(Eigen::Vector2d(0.85, -0.2), out, 0.0, 0.3), 0.0);
  EXPECT_GT(reach.freeDistance(Eigen::Vector2d(0.85, -0.2), in, 0.0, 0.3), 0.25);
}

}  // namespace
}  // namespace singulate
