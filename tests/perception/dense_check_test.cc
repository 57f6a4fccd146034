// Tests for perception/dense_check: the fraction of before points a motion explains.
#include "perception/dense_check.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

// A unit made of points on the faces of a box (a dense surface sampling) with a
// random colour per 1 cm cell.
SpatialUnit boxSurface(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, std::uint64_t seed) {
  RandomGenerator rng(seed);
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector3i> rgb;
  const double step = 0.003;
  for (double x = -size.x() / 2; x <= size.x() / 2; x += step) {
    for (double y = -size.y() / 2; y <= size.y() / 2; y += step) {
      pts.push_back(centre + Eigen::Vector3d(x, y, size.z() / 2));  // top
    }
    for (double z = -size.z() / 2; z <= size.z() / 2; z += step) {
      pts.push_back(centre + Eigen::Vector3d(x, -size.y() / 2, z));  // front side
    }
  }
  SpatialUnit u;
  u.points_B.resize(static_cast<Eigen::Index>(pts.size()), 3);
  u.colors_rgb.resize(u.points_B.rows(), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    u.points_B.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
    // Colour from the cell in the object's own coordinates, so it moves with the object.
    const Eigen::Vector3d local = pts[i] - centre;
    const auto cell = (static_cast<std::uint64_t>(std::floor(local.x() / 0.01) + 50) * 131 +
                       static_cast<std::uint64_t>(std::floor(local.y() / 0.01) + 50) * 17 +
                       static_cast<std::uint64_t>(std::floor(local.z() / 0.01) + 50)) ^ seed;
    RandomGenerator c(cell);
    u.colors_rgb.row(static_cast<Eigen::Index>(i)) << static_cast<std::uint8_t>(c.uniformInt(0, 255)),
        static_cast<std::uint8_t>(c.uniformInt(0, 255)), static_cast<std::uint8_t>(c.uniformInt(0, 255));
  }
  u.pixel_indices.resize(pts.size());
  return u;
}

SpatialUnit moved(const SpatialUnit& u, const Eigen::Isometry3d& X) {
  SpatialUnit out = u;
  for (Eigen::Index i = 0; i < u.points_B.rows(); ++i) {
    out.points_B.row(i) = (X * Eigen::Vector3d(u.points_B.row(i).transpose())).transpose();
  }
  return out;
}

SpatialUnit concat(const SpatialUnit& a, const SpatialUnit& b) {
  SpatialUnit out;
  out.points_B.resize(a.size() + b.size(), 3);
  out.points_B << a.points_B, b.points_B;
  out.colors_rgb.resize(a.size() + b.size(), 3);
  out.colors_rgb << a.colors_rgb, b.colors_rgb;
  out.pixel_indices.resize(static_cast<std::size_t>(a.size() + b.size()));
  return out;
}

Eigen::Isometry3d planar(double dx, double dy, double yaw_deg, const Eigen::Vector3d& about) {
  return Eigen::Translation3d(about + Eigen::Vector3d(dx, dy, 0)) *
         Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-about);
}

TEST(DenseCheckConfig, DefaultsValidate) {
  Problems p;
  DenseCheckConfig{}.validate(&p, "f", "dense");
  EXPECT_TRUE(p.empty());
  DenseCheckConfig bad;
  bad.match_radius = 0;
  EXPECT_THROW(DenseChecker(SpatialUnit{}, SpatialUnit{}, bad), InputError);
}

TEST(VisibilityConfig, OutOfRangeFieldsAreNamed) {
  Problems p;
  VisibilityConfig{}.validate(&p, "f", "visibility");
  EXPECT_TRUE(p.empty());
  VisibilityConfig bad;
  bad.occlusion_margin_m = 0.5;
  bad.min_judged_fraction = 0.0;
  bad.validate(&p, "f", "visibility");
  ASSERT_EQ(p.list().size(), 2u);
  EXPECT_EQ(p.list()[0].field, "visibility.occlusion_margin_m");
  EXPECT_EQ(p.list()[1].field, "visibility.min_judged_fraction");
}

TEST(DenseCheck, OneRigidObjectScoresHigh) {
  const Eigen::Vector3d c(0.75, 0.0, 0.8);
  const SpatialUnit before = boxSurface(c, {0.08, 0.06, 0.05}, 1);
  const Eigen::Isometry3d motion = planar(0.04, 0.01, 10, c);
  const SpatialUnit after = moved(before, motion);
  const DenseChecker checker(before, after, DenseCheckConfig{});
  EXPECT_GE(checker.score(motion), 0.95);
  // No motion at all explains few points.
  EXPECT_LT(checker.score(Eigen::Isometry3d::Identity()), 0.4);
}

TEST(DenseCheck, ColourMustAgree) {
  const Eigen::Vector3d c(0.75, 0.0, 0.8);
  const SpatialUnit before = boxSurface(c, {0.08, 0.06, 0.05}, 1);
  SpatialUnit repainted = before;
  repainted.colors_rgb = boxSurface(c, {0.08, 0.06, 0.05}, 99).colors_rgb;
  const DenseChecker checker(before, repainted, DenseCheckConfig{});
  // Same geometry, different paint: only chance colour matches remain.
  EXPECT_LT(checker.score(Eigen::Isometry3d::Identity()), 0.6);
}

TEST(DenseCheck, TwoObjectsMovingDifferentlyScoreClearlyLower) {
  const Eigen::Vector3d c1(0.75, -0.045, 0.8), c2(0.75, 0.045, 0.8);
  const SpatialUnit a = boxSurface(c1, {0.08, 0.08, 0.05}, 1), b = boxSurface(c2, {0.08, 0.08, 0.05}, 2);
  const Eigen::Isometry3d m1 = planar(0.05, 0.0, 0, c1), m2 = planar(0.01, 0.02, 20, c2);
  const SpatialUnit before = concat(a, b), after = concat(moved(a, m1), moved(b, m2));
  const DenseChecker checker(before, after, DenseCheckConfig{});
  const double s1 = checker.score(m1), s2 = checker.score(m2);
  // Each motion explains its own object only: about half of the unit.
  EXPECT_LT(s1, 0.65);
  EXPECT_LT(s2, 0.65);
  EXPECT_GT(s1, 0.4);
}

// A box on the table at y = 0 and a tall box (top at 0.91 m) between it and the camera at
// y = 0.06-0.16, so a push of the box 5 cm toward +y hides its far part behind the tall box.
testing::SyntheticScene besideATallBox(double target_dy) {
  testing::SyntheticScene s;
  s.boxes.push_back(testing::boxOnTable(0.80, 0.0, 0.0, {0.06, 0.06, 0.04}, 1));
  s.boxes.push_back(testing::boxOnTable(0.68, 0.11, 0.0, {0.04, 0.10, 0.16}, 2));
  s.boxes[0] = testing::movedBox(s.boxes[0], 0.0, target_dy, 0.0);
  return s;
}

TEST(DenseCheck, PointsTheAfterFrameCannotSeeSayNothing) {
  const Frame before_frame = testing::renderScene(besideATallBox(0.0));
  const Frame after_frame = testing::renderScene(besideATallBox(0.05));
  const SceneState before = testing::segmentOrDie(before_frame), after = testing::segmentOrDie(after_frame);
  const SpatialUnit& box_before = *before.find(testing::unitIdNear(before, 0.80, 0.0));
  const SpatialUnit& box_after = *after.find(testing::unitIdNear(after, 0.80, 0.05));
  ASSERT_LT(box_after.size(), 0.9 * box_before.size()) << "the tall box should hide part of the pushed one";
  const DenseChecker box_checker(box_before, box_after, DenseCheckConfig{});
  const Eigen::Isometry3d push(Eigen::Translation3d(0.0, 0.05, 0.0));
  const VisibilityConfig visibility;
  // The paper's score counts the hidden points against the right motion; the judged score does not.
  EXPECT_LT(box_checker.score(push), 0.9);
  EXPECT_GE(box_checker.visibleScore(push, 0.006, after_frame, visibility), 0.97);
  VisibilityConfig off;
  off.enabled = false;
  EXPECT_DOUBLE_EQ(box_checker.visibleScore(push, 0.006, after_frame, off), box_checker.score(push));
  // A wrong motion, whose places the camera sees, stays low.
  const Eigen::Isometry3d wrong(Eigen::Translation3d(0.0, -0.03, 0.0));
  EXPECT_LT(box_checker.visibleScore(wrong, 0.006, after_frame, visibility), 0.5);
  // A motion that hides most points behind the tall box cannot score above the judged floor's share.
  VisibilityConfig strict_floor;
  strict_floor.min_judged_fraction = 1.0;
  EXPECT_DOUBLE_EQ(box_checker.visibleScore(push, 0.006, after_frame, strict_floor), box_checker.score(push));
}

TEST(DenseCheck, ThePartLeftBehindStillCountsAgainstTheMotion) {
  // Two touching boxes make one unit; only one of them moves 4 cm, the other stays in view.
  testing::SyntheticScene s;
  s.boxes.push_back(testing::boxOnTable(0.80, -0.03, 0.0, {0.06, 0.06, 0.04}, 1));
  s.boxes.push_back(testing::boxOnTable(0.80, 0.03, 0.0, {0.06, 0.06, 0.04}, 2));
  testing::SyntheticScene a = s;
  a.boxes[0] = testing::movedBox(a.boxes[0], 0.0, -0.04, 0.0);
  const Frame before_frame = testing::renderScene(s), after_frame = testing::renderScene(a);
  const SceneState before = testing::segmentOrDie(before_frame), after = testing::segmentOrDie(after_frame);
  ASSERT_EQ(before.units.size(), 1u);
  ASSERT_EQ(after.units.size(), 2u);
  const SpatialUnit& moved_part = *after.find(testing::unitIdNear(after, 0.80, -0.07));
  const DenseChecker checker(before.units[0], moved_part, DenseCheckConfig{});
  const Eigen::Isometry3d push(Eigen::Translation3d(0.0, -0.04, 0.0));
  const double judged = checker.visibleScore(push, 0.006, after_frame, VisibilityConfig{});
  EXPECT_LT(judged, 0.7);
  EXPECT_NEAR(judged, checker.score(push), 0.1);
}

TEST(DenseCheck, EmptyUnitsScoreZero) {
  const DenseChecker checker(SpatialUnit{}, SpatialUnit{}, DenseCheckConfig{});
  EXPECT_EQ(checker.score(Eigen::Isometry3d::Identity()), 0.0);
}

}  // namespace
}  // namespace singulate::perception
