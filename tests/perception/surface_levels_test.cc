// Height steps in a unit's top surface: one item's top is one level, items of different
// heights side by side are two, and the flank of a can lying on its side is not a level.
#include "perception/surface_levels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/random.h"

namespace singulate::perception {
namespace {

constexpr double kTableZ = 0.75;

// Points of a unit on a table at z = kTableZ, sampled every 2 mm as a Kinect at about a
// metre samples them, with Gaussian height noise of `noise_m`.
class UnitBuilder {
 public:
  explicit UnitBuilder(double noise_m = 0.0, std::uint64_t seed = 3) : noise_m_(noise_m), rng_(seed) {}

  // The top of a box of height h over [x0, x1] x [y0, y1], and its side face towards -x.
  UnitBuilder& box(double x0, double x1, double y0, double y1, double h) {
    for (double x = x0; x < x1; x += kStep)
      for (double y = y0; y < y1; y += kStep) add(x, y, h);
    for (double z = 0.002; z < h; z += kStep)
      for (double y = y0; y < y1; y += kStep) add(x0, y, z);
    return *this;
  }
  // The seen upper half of a cylinder of radius r lying along y over [y0, y1], axis at x = cx.
  UnitBuilder& lyingCylinder(double cx, double r, double y0, double y1) {
    for (double a = 0.0; a <= M_PI; a += kStep / r)
      for (double y = y0; y < y1; y += kStep) add(cx + r * std::cos(a), y, r + r * std::sin(a));
    return *this;
  }
  SpatialUnit unit() const {
    SpatialUnit u;
    u.id = 1;
    u.points_B.resize(static_cast<Eigen::Index>(points_.size()), 3);
    for (std::size_t i = 0; i < points_.size(); ++i) u.points_B.row(static_cast<Eigen::Index>(i)) = points_[i].transpose();
    return u;
  }

 private:
  static constexpr double kStep = 0.002;
  void add(double x, double y, double h) { points_.emplace_back(x, y, kTableZ + h + noise_m_ * rng_.normal()); }
  double noise_m_;
  RandomGenerator rng_;
  std::vector<Eigen::Vector3d> points_;
};

TablePlane table() {
  TablePlane t;
  t.normal_B = Eigen::Vector3d::UnitZ();
  t.offset = -kTableZ;
  return t;
}

TEST(SurfaceLevels, OneBoxIsOneLevelWithOrWithoutNoise) {
  for (const double noise : {0.0, 0.0015}) {
    const SurfaceLevels l = surfaceLevels(UnitBuilder(noise).box(0.60, 0.66, 0.0, 0.04, 0.04).unit(), table(), {});
    EXPECT_EQ(l.levels, 1) << "noise " << noise;
    EXPECT_EQ(l.step_m, 0.0) << "noise " << noise;
    EXPECT_NEAR(l.top_area_m2, 0.06 * 0.04, 0.0006) << "noise " << noise;
  }
}

TEST(SurfaceLevels, ABoxBesideAFlatToyIsTwoLevelsWithTheirHeightDifference) {
  for (const double noise : {0.0, 0.0015}) {
    const SpatialUnit u = UnitBuilder(noise).box(0.60, 0.66, 0.0, 0.04, 0.04).box(0.66, 0.70, 0.0, 0.05, 0.012).unit();
    const SurfaceLevels l = surfaceLevels(u, table(), {});
    EXPECT_EQ(l.levels, 2) << "noise " << noise;
    EXPECT_NEAR(l.step_m, 0.028, 0.002) << "noise " << noise;
    // The highest level is the box's top, the next one down the toy's (each cell at its
    // highest point: the noise lifts a level by a sigma or so).
    EXPECT_NEAR(l.highest_m, 0.04, 0.003) << "noise " << noise;
    EXPECT_NEAR(l.next_below_m, 0.012, 0.003) << "noise " << noise;
    EXPECT_NEAR(l.highest_xy_B.x(), 0.63, 0.004) << "noise " << noise;
    EXPECT_NEAR(l.highest_xy_B.y(), 0.02, 0.004) << "noise " << noise;
    EXPECT_NEAR(l.highest_area_m2, 0.06 * 0.04, 0.0006) << "noise " << noise;
  }
}

TEST(SurfaceLevels, OneLevelHasNothingBelowIt) {
  const SurfaceLevels l = surfaceLevels(UnitBuilder().box(0.60, 0.66, 0.0, 0.04, 0.04).unit(), table(), {});
  ASSERT_EQ(l.levels, 1);
  EXPECT_NEAR(l.highest_m, 0.04, 1e-9);
  EXPECT_EQ(l.next_below_m, 0.0);
  // The box's top cells, without the side face's strip at x = 0.60.
  EXPECT_NEAR(l.highest_xy_B.x(), 0.63, 0.004);
}

TEST(SurfaceLevels, ACanLyingOnItsSideIsOneLevel) {
  const SurfaceLevels l = surfaceLevels(UnitBuilder(0.0015).lyingCylinder(0.62, 0.03, 0.0, 0.11).unit(), table(), {});
  EXPECT_EQ(l.levels, 1);
  EXPECT_EQ(l.step_m, 0.0);
}

TEST(SurfaceLevels, TwoBoxesOfOneHeightAreOneLevel) {
  // The limit of this evidence: nothing in the heights tells these apart.
  const SpatialUnit u = UnitBuilder(0.0015).box(0.60, 0.64, 0.0, 0.04, 0.03).box(0.64, 0.68, 0.0, 0.04, 0.03).unit();
  EXPECT_EQ(surfaceLevels(u, table(), {}).levels, 1);
}

TEST(SurfaceLevels, ARegionWithASmallInteriorIsNotALevel) {
  // A 2 x 2 cm top beside the box: 4 x 4 cells, 2 x 2 of them interior (1 cm²).
  const SpatialUnit u = UnitBuilder().box(0.60, 0.66, 0.0, 0.04, 0.04).box(0.66, 0.68, 0.0, 0.02, 0.01).unit();
  SurfaceLevelsConfig large;
  large.min_region_area_m2 = 1.5e-4;
  EXPECT_EQ(surfaceLevels(u, table(), large).levels, 1);
  EXPECT_EQ(surfaceLevels(u, table(), {}).levels, 2);
}

TEST(SurfaceLevels, ABadConfigNamesTheField) {
  SurfaceLevelsConfig c;
  c.cell_m = 0.0;
  try {
    surfaceLevels(UnitBuilder().box(0.6, 0.62, 0.0, 0.02, 0.02).unit(), table(), c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("surface_levels.cell_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace singulate::perception
