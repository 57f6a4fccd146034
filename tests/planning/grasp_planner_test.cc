// Tests for planning/grasp_planner: the footprint and centroid methods (a top-down grasp
// closing across the footprint's narrow axis, turned where a finger would land on a
// neighbour), the dispatch and the config. The seen_points method: seen_points_grasp_test.cc.
#include "planning/grasp_planner.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "planning/test_scenes.h"

namespace singulate::planning {
namespace {

using testing::makeBox;
using testing::makeScene;

constexpr double kDeg = M_PI / 180.0;

// Difference of two line directions (angles modulo pi), in [0, pi/2].
double lineAngleDiff(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}

TEST(GraspPlanner, ClosesAcrossNarrowAxisOfRotatedRectangle) {
  const GraspPlannerConfig config;
  for (double yaw_deg : {0.0, 30.0, 75.0, 100.0, -40.0, 170.0}) {
    // 10 cm long along the box's x axis, 4 cm wide: the narrow axis is the box's y axis.
    const auto scene = makeScene({makeBox(1, 0.7, 0.1, 0.10, 0.04, 0.05, yaw_deg * kDeg)});
    const GraspPlan g = planGrasp(scene, 1, config, 0.08);
    const double narrow_yaw = (yaw_deg + 90.0) * kDeg;
    // The hull is exact, so 1 deg and 1 mm are loose (observed residuals ~1e-15).
    EXPECT_LT(lineAngleDiff(g.closing_yaw_rad, narrow_yaw), 1.0 * kDeg) << "yaw " << yaw_deg;
    EXPECT_NEAR(g.unit_width_m, 0.04, 1e-3) << "yaw " << yaw_deg;
    EXPECT_GE(g.closing_yaw_rad, -M_PI / 2);
    EXPECT_LT(g.closing_yaw_rad, M_PI / 2);
    EXPECT_FALSE(g.wider_than_gripper);
    EXPECT_EQ(g.target_unit, 1);
  }
}

TEST(GraspPlanner, NarrowAxisOfAHullWithManyVertices) {
  // An octagon-ish hull: a 6 x 3 cm rectangle with cut corners, turned 20 deg.
  const double c = std::cos(20 * kDeg), s = std::sin(20 * kDeg);
  perception::SpatialUnit u = makeBox(1, 0.7, 0.0, 0.06, 0.03, 0.05);
  u.footprint_B.clear();
  for (const auto& k : std::vector<Eigen::Vector2d>{{-0.025, -0.015}, {0.025, -0.015}, {0.03, -0.01}, {0.03, 0.01},
                                                    {0.025, 0.015}, {-0.025, 0.015}, {-0.03, 0.01}, {-0.03, -0.01}}) {
    u.footprint_B.emplace_back(0.7 + c * k.x() - s * k.y(), s * k.x() + c * k.y());
  }
  const GraspPlan g = planGrasp(makeScene({u}), 1, GraspPlannerConfig{}, 0.08);
  EXPECT_LT(lineAngleDiff(g.closing_yaw_rad, 110 * kDeg), 1.0 * kDeg);
  EXPECT_NEAR(g.unit_width_m, 0.03, 1e-3);
}

TEST(GraspPlanner, FlagsUnitWiderThanGripper) {
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.12, 0.09, 0.05)});
  EXPECT_TRUE(planGrasp(scene, 1, GraspPlannerConfig{}, 0.08).wider_than_gripper);
  EXPECT_FALSE(planGrasp(scene, 1, GraspPlannerConfig{}, 0.10).wider_than_gripper);
}

TEST(GraspPlanner, GraspAtCentroidWithClampedHeight) {
  const GraspPlannerConfig config;
  auto at = [&](double height_m) {
    return planGrasp(makeScene({makeBox(1, 0.72, -0.05, 0.05, 0.03, height_m)}), 1, config, 0.08);
  };
  const GraspPlan mid = at(0.04);
  EXPECT_NEAR(mid.grasp_B.x(), 0.72, 1e-12);
  EXPECT_NEAR(mid.grasp_B.y(), -0.05, 1e-12);
  EXPECT_NEAR(mid.grasp_B.z(), 0.75 + config.grasp_depth_fraction * 0.04, 1e-12);
  EXPECT_NEAR(at(0.2).grasp_B.z(), 0.75 + config.max_grasp_height_m, 1e-12);
  EXPECT_NEAR(at(0.005).grasp_B.z(), 0.75 + config.min_grasp_height_m, 1e-12);
  EXPECT_EQ(mid.pregrasp_height_m, config.pregrasp_height_m);
}

// Seen points on the top of a box unit (yaw 0) every 2.5 mm, as the camera sees tops: the
// neighbours a descending finger would land on.
perception::SpatialUnit withTopPoints(perception::SpatialUnit u, double table_z = 0.75) {
  const testing::FootprintBounds b = testing::footprintBounds(u);
  std::vector<Eigen::Vector3d> points;
  for (double x = b.lo_x; x <= b.hi_x + 1e-9; x += 0.0025)
    for (double y = b.lo_y; y <= b.hi_y + 1e-9; y += 0.0025) points.emplace_back(x, y, table_z + u.height_m);
  u.points_B.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) u.points_B.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return u;
}

// Centres of the two finger pads of a plan, opened as the executor does (the plan's opening,
// else width + 3 cm, at most `max_opening_m`; pads 1 cm thick): an independent check of where
// the fingers land.
std::array<Eigen::Vector2d, 2> padCentres(const GraspPlan& g, double max_opening_m) {
  const double opening = std::min(max_opening_m, g.opening_m > 0 ? g.opening_m : g.unit_width_m + 0.03);
  const Eigen::Vector2d a(std::cos(g.closing_yaw_rad), std::sin(g.closing_yaw_rad));
  const Eigen::Vector2d c = g.grasp_B.head<2>();
  return {c + (0.5 * opening + 0.005) * a, c - (0.5 * opening + 0.005) * a};
}

TEST(GraspPlanner, TurnsTheClosingAxisSoNoFingerLandsOnATallNeighbour) {
  // A 3 x 5 cm target (narrow along x) and a 3 x 3 cm box 5 cm tall 5 cm beyond it along +x:
  // closing along x, the +x finger (pad 3-4 cm from the centre) would land on its top.
  const perception::SpatialUnit target = withTopPoints(makeBox(1, 0.70, 0.0, 0.03, 0.05, 0.04));
  const perception::SpatialUnit neighbour = withTopPoints(makeBox(2, 0.75, 0.0, 0.03, 0.03, 0.05));
  const double max_opening = 0.09;
  GraspPlannerConfig config;
  config.method = "footprint";  // seen_points fits a pad into the 2 cm gap instead (seen_points_grasp_test.cc)
  const GraspPlan alone = planGrasp(makeScene({target}), 1, config, max_opening);
  EXPECT_LT(lineAngleDiff(alone.closing_yaw_rad, 0.0), 1.0 * kDeg);
  for (const Eigen::Vector2d& p : padCentres(alone, max_opening)) {
    if (p.x() > 0.7) {
      EXPECT_LT(testing::distanceToAxisAlignedBox(p, neighbour), 1e-9) << "the test's premise";
    }
  }

  const GraspPlan g = planGrasp(makeScene({target, neighbour}), 1, config, max_opening);
  EXPECT_GT(lineAngleDiff(g.closing_yaw_rad, 0.0), 10.0 * kDeg);
  EXPECT_FALSE(g.wider_than_gripper);
  // Both pads (1 x 2 cm, so within ~1.2 cm of their centres) are clear of the neighbour.
  for (const Eigen::Vector2d& p : padCentres(g, max_opening)) {
    EXPECT_GT(testing::distanceToAxisAlignedBox(p, neighbour), 0.0112) << p.transpose();
  }
  // The gripper still spans the target along the new axis.
  EXPECT_LE(g.unit_width_m + 0.01, max_opening);
  EXPECT_NEAR(g.grasp_B.x(), 0.70, 1e-9);
  EXPECT_NEAR(g.grasp_B.y(), 0.0, 1e-9);
}

TEST(GraspPlanner, ThePlainPlannerIgnoresNeighboursAndGraspsAtTheCentroid) {
  // method: centroid keeps the narrow axis over the tall neighbour of the test above
  // and the centroid, even where it is off the footprint's middle.
  perception::SpatialUnit target = withTopPoints(makeBox(1, 0.70, 0.0, 0.03, 0.05, 0.04));
  target.centroid_B.x() = 0.705;
  const perception::SpatialUnit neighbour = withTopPoints(makeBox(2, 0.75, 0.0, 0.03, 0.03, 0.05));
  GraspPlannerConfig plain;
  plain.method = "centroid";
  const GraspPlan g = planGrasp(makeScene({target, neighbour}), 1, plain, 0.09);
  EXPECT_LT(lineAngleDiff(g.closing_yaw_rad, 0.0), 1.0 * kDeg);
  EXPECT_NEAR(g.grasp_B.x(), 0.705, 1e-9);
  EXPECT_NEAR(g.grasp_B.y(), 0.0, 1e-9);
}

TEST(GraspPlanner, KeepsTheNarrowAxisOverANeighbourBelowTheFingertips) {
  // The same neighbour 1 cm tall: the fingertips come down to 1 cm below the tool frame at
  // half the target's 6 cm, 2 cm above the table, so they pass above it.
  const perception::SpatialUnit target = withTopPoints(makeBox(1, 0.70, 0.0, 0.03, 0.05, 0.06));
  const perception::SpatialUnit low = withTopPoints(makeBox(2, 0.75, 0.0, 0.03, 0.03, 0.01));
  const GraspPlan g = planGrasp(makeScene({target, low}), 1, GraspPlannerConfig{}, 0.09);
  EXPECT_LT(lineAngleDiff(g.closing_yaw_rad, 0.0), 1.0 * kDeg);
}

TEST(GraspPlanner, CentresTheFingersOnTheSeenExtentNotTheCentroid) {
  // The centroid sits 1 cm off the footprint's middle along the closing axis (more points on
  // one side, as on an item seen from the side): the fingers still clear both edges equally.
  perception::SpatialUnit u = makeBox(1, 0.70, 0.0, 0.03, 0.06, 0.04);
  u.centroid_B.x() = 0.71;
  u.centroid_B.y() = 0.005;
  const GraspPlan g = planGrasp(makeScene({u}), 1, GraspPlannerConfig{}, 0.09);
  EXPECT_LT(lineAngleDiff(g.closing_yaw_rad, 0.0), 1.0 * kDeg);
  EXPECT_NEAR(g.grasp_B.x(), 0.70, 1e-9);
  EXPECT_NEAR(g.grasp_B.y(), 0.005, 1e-9);  // across the closing axis: level with the centroid
}

TEST(GraspPlanner, AUnitNoSeenPointsCandidateFitsIsGraspedFromItsFootprintNotTheOrigin) {
  // A 7 mm square of seen points (a fragment of an item): every closing line crosses it, but
  // no end offers a contact face 8 mm wide, so no seen-points candidate reaches the pads; the
  // plan falls back to the footprint, at the unit, and says why.
  perception::SpatialUnit u = makeBox(1, 0.60, -0.14, 0.007, 0.007, 0.02);
  u.points_B.resize(25, 3);
  for (int i = 0; i < 25; ++i) {
    u.points_B.row(i) << 0.5965 + 0.00175 * (i % 5), -0.1435 + 0.00175 * (i / 5), 0.77;
  }
  // Taller neighbours close on every side: the footprint plan has points under its pads too.
  std::vector<perception::SpatialUnit> units = {u};
  int id = 2;
  for (const Eigen::Vector2d& at : {Eigen::Vector2d(0.625, -0.14), Eigen::Vector2d(0.575, -0.14),
                                    Eigen::Vector2d(0.60, -0.115), Eigen::Vector2d(0.60, -0.165)}) {
    units.push_back(withTopPoints(makeBox(id++, at.x(), at.y(), 0.03, 0.03, 0.04)));
  }
  const GraspPlan g = planGrasp(makeScene(units), 1, GraspPlannerConfig{}, 0.09);
  EXPECT_FALSE(g.why_not_clear.empty());
  EXPECT_NEAR(g.grasp_B.x(), 0.60, 0.01);
  EXPECT_NEAR(g.grasp_B.y(), -0.14, 0.01);
}

TEST(GraspPlanner, UnknownTargetThrowsInputErrorListingIds) {
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.03, 0.04), makeBox(2, 0.8, 0.0, 0.05, 0.03, 0.04)});
  try {
    planGrasp(scene, 3, GraspPlannerConfig{}, 0.08);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].field, "target");
    EXPECT_NE(e.problems()[0].message.find("1, 2"), std::string::npos) << e.what();
  }
}

TEST(GraspPlannerConfig, DefaultsValidate) {
  Problems p;
  GraspPlannerConfig{}.validate(&p, "f", "grasp_planner");
  EXPECT_TRUE(p.empty());
}

TEST(GraspPlannerConfig, ValidationNamesBadFields) {
  GraspPlannerConfig c;
  c.grasp_depth_fraction = 0.0;
  c.max_grasp_height_m = 0.001;  // below min_grasp_height_m
  c.max_reach_checks = 501;
  Problems p;
  c.validate(&p, "planner.yaml", "grasp_planner");
  ASSERT_EQ(p.list().size(), 3u);
  EXPECT_EQ(p.list()[0].field, "grasp_planner.grasp_depth_fraction");
  EXPECT_EQ(p.list()[1].field, "grasp_planner.max_grasp_height_m");
  EXPECT_EQ(p.list()[2].field, "grasp_planner.max_reach_checks");
  EXPECT_NE(p.list()[2].message.find("501"), std::string::npos) << p.list()[2].message;
  EXPECT_THROW(planGrasp(makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.03, 0.04)}), 1, c, 0.08), InputError);
}

TEST(GraspPlannerConfig, LoadsYaml) {
  Problems p;
  const YAML::Node node =
      parseYaml("pregrasp_height_m: 0.12\ngrasp_depth_fraction: 0.6\nmethod: centroid\nmax_reach_checks: 7\n", "mem");
  YamlFields fields(node, "planner.yaml", "grasp_planner", &p);
  GraspPlannerConfig c;
  readConfig(fields, &c);
  fields.finish();
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(c.pregrasp_height_m, 0.12);
  EXPECT_EQ(c.grasp_depth_fraction, 0.6);
  EXPECT_EQ(c.method, "centroid");
  EXPECT_EQ(c.max_reach_checks, 7);
}

}  // namespace
}  // namespace singulate::planning
