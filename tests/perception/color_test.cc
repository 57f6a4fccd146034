// Tests for perception/color: sRGB to CIE L*a*b* and delta-E.
#include "perception/color.h"

#include <gtest/gtest.h>

namespace singulate::perception {
namespace {

TEST(Color, KnownLabValues) {
  // Reference values (D65): white (100, 0, 0), black (0, 0, 0), sRGB red (53.24, 80.09, 67.20).
  const Eigen::Vector3f white = rgbToLab(255, 255, 255), black = rgbToLab(0, 0, 0), red = rgbToLab(255, 0, 0);
  EXPECT_NEAR(white.x(), 100.0, 0.01);
  EXPECT_NEAR(white.y(), 0.0, 0.01);
  EXPECT_NEAR(white.z(), 0.0, 0.01);
  EXPECT_NEAR(black.norm(), 0.0, 1e-4);
  EXPECT_NEAR(red.x(), 53.24, 0.05);
  EXPECT_NEAR(red.y(), 80.09, 0.05);
  EXPECT_NEAR(red.z(), 67.20, 0.05);
}

TEST(Color, DeltaEIsSmallForSimilarAndLargeForDifferentColours) {
  EXPECT_LT(deltaE(rgbToLab(120, 60, 30), rgbToLab(122, 61, 30)), 2.0);
  EXPECT_GT(deltaE(rgbToLab(120, 60, 30), rgbToLab(30, 60, 120)), 40.0);
  EXPECT_FLOAT_EQ(deltaE(rgbToLab(1, 2, 3), rgbToLab(1, 2, 3)), 0.0f);
}

}  // namespace
}  // namespace singulate::perception
