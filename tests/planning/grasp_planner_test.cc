// Tests for planning/grasp_planner: a top-down grasp at the centroid closing across the
// footprint's narrow axis.
#include "planning/grasp_planner.h"

#include <gtest/gtest.h>

#include <cmath>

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
  Problems p;
  c.validate(&p, "planner.yaml", "grasp_planner");
  ASSERT_EQ(p.list().size(), 2u);
  EXPECT_EQ(p.list()[0].field, "grasp_planner.grasp_depth_fraction");
  EXPECT_EQ(p.list()[1].field, "grasp_planner.max_grasp_height_m");
  EXPECT_THROW(planGrasp(makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.03, 0.04)}), 1, c, 0.08), InputError);
}

TEST(GraspPlannerConfig, LoadsYaml) {
  Problems p;
  const YAML::Node node = parseYaml("pregrasp_height_m: 0.12\ngrasp_depth_fraction: 0.6\n", "mem");
  YamlFields fields(node, "planner.yaml", "grasp_planner", &p);
  GraspPlannerConfig c;
  c.load(fields);
  fields.finish();
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(c.pregrasp_height_m, 0.12);
  EXPECT_EQ(c.grasp_depth_fraction, 0.6);
}

}  // namespace
}  // namespace singulate::planning
