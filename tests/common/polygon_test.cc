#include "common/polygon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace singulate {
namespace {

// A 2 x 1 rectangle from the origin, counter-clockwise.
Polygon2d rectangle() { return {{0, 0}, {2, 0}, {2, 1}, {0, 1}}; }

TEST(Polygon, OrientationTellsTheWinding) {
  Polygon2d r = rectangle();
  EXPECT_EQ(orientation(r), 1.0);
  std::reverse(r.begin(), r.end());
  EXPECT_EQ(orientation(r), -1.0);
}

TEST(Polygon, InsideConvexHoldsForEitherWindingWithATolerance) {
  Polygon2d r = rectangle();
  for (int pass = 0; pass < 2; ++pass) {
    EXPECT_TRUE(insideConvex(r, {1.0, 0.5}, 0.0));
    EXPECT_TRUE(insideConvex(r, {2.0, 0.5}, 0.0)) << "on an edge";
    EXPECT_FALSE(insideConvex(r, {2.1, 0.5}, 0.0));
    EXPECT_TRUE(insideConvex(r, {2.1, 0.5}, 0.2)) << "within the tolerance outside";
    EXPECT_FALSE(insideConvex(r, {1.95, 0.5}, -0.1)) << "less than 0.1 inside";
    std::reverse(r.begin(), r.end());
  }
  EXPECT_FALSE(insideConvex({{0, 0}, {1, 0}}, {0.5, 0.0}, 0.0)) << "a segment has no inside";
}

TEST(Polygon, DistanceIsZeroInsideAndToTheNearestEdgeOutside) {
  const Polygon2d r = rectangle();
  EXPECT_EQ(distanceToConvexPolygon({1.0, 0.5}, r), 0.0);
  EXPECT_NEAR(distanceToConvexPolygon({3.0, 0.5}, r), 1.0, 1e-12);
  EXPECT_NEAR(distanceToConvexPolygon({3.0, 2.0}, r), std::sqrt(2.0), 1e-12) << "to a corner";
  Polygon2d cw = r;
  std::reverse(cw.begin(), cw.end());
  EXPECT_EQ(distanceToConvexPolygon({1.0, 0.5}, cw), 0.0);
  EXPECT_NEAR(distanceToConvexPolygon({1.0, -0.5}, cw), 0.5, 1e-12);
  EXPECT_NEAR(distanceToConvexPolygon({0.5, 1.0}, {{0, 0}, {1, 0}}), 1.0, 1e-12) << "a segment";
  EXPECT_NEAR(distanceToConvexPolygon({3.0, 4.0}, {{0, 0}}), 5.0, 1e-12) << "a point";
  EXPECT_TRUE(std::isinf(distanceToConvexPolygon({0, 0}, {})));
}

TEST(Polygon, PointSegmentDistanceClampsToTheEnds) {
  EXPECT_NEAR(pointSegmentDistance({0.5, 1.0}, {0, 0}, {1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(pointSegmentDistance({2.0, 0.0}, {0, 0}, {1, 0}), 1.0, 1e-12);
  EXPECT_NEAR(pointSegmentDistance({1.0, 1.0}, {0, 0}, {0, 0}), std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace singulate
