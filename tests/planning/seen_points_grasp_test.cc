// Tests for planning/seen_points_grasp: grasps chosen from the unit's seen points, for
// concave items, between neighbours, under the palm and behind what the camera saw.
#include "planning/seen_points_grasp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "planning/grasp_planner.h"
#include "planning/gripper_geometry.h"
#include "planning/reach_up_to_x.h"
#include "planning/test_scenes.h"

namespace singulate::planning {
namespace {

constexpr double kTableZ = 0.75;
constexpr double kDeg = M_PI / 180.0;

// An axis-aligned rectangle of material on the table, (x, y) of its corners.
struct Rect {
  double lo_x, lo_y, hi_x, hi_y;
  bool contains(const Eigen::Vector2d& p, double margin = 0.0) const {
    return p.x() >= lo_x - margin && p.x() <= hi_x + margin && p.y() >= lo_y - margin && p.y() <= hi_y + margin;
  }
};

// A unit made of rectangles of material `height_m` tall, seen as top points every 2.5 mm;
// its footprint is their convex hull and its centroid the points' mean, as segmentation makes them.
perception::SpatialUnit unitOf(int id, const std::vector<Rect>& rects, double height_m) {
  std::vector<Eigen::Vector3d> points;
  for (const Rect& r : rects)
    for (double x = r.lo_x; x <= r.hi_x + 1e-9; x += 0.0025)
      for (double y = r.lo_y; y <= r.hi_y + 1e-9; y += 0.0025) {
        const Eigen::Vector2d p(x, y);
        bool seen_before = false;  // overlapping rectangles: one point per place
        for (const Rect& o : rects) {
          if (&o == &r) break;
          seen_before = seen_before || o.contains(p, -1e-9);
        }
        if (!seen_before) points.emplace_back(x, y, kTableZ + height_m);
      }
  perception::SpatialUnit u;
  u.id = id;
  u.points_B.resize(static_cast<Eigen::Index>(points.size()), 3);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::vector<cv::Point2f> xy, hull;
  for (std::size_t i = 0; i < points.size(); ++i) {
    u.points_B.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
    sum += points[i];
    xy.emplace_back(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()));
  }
  cv::convexHull(xy, hull);
  for (const cv::Point2f& p : hull) u.footprint_B.emplace_back(p.x, p.y);
  u.centroid_B = sum / static_cast<double>(points.size());
  u.centroid_B.z() = kTableZ + 0.5 * height_m;
  u.height_m = height_m;
  return u;
}

bool onMaterial(const std::vector<Rect>& rects, const Eigen::Vector2d& p) {
  for (const Rect& r : rects)
    if (r.contains(p)) return true;
  return false;
}

// The 2 x 1 cm rectangle (closing axis x pad width) of each open pad, as corners.
std::vector<std::vector<Eigen::Vector2d>> padRects(const GraspPlan& g) {
  const Eigen::Vector2d a(std::cos(g.closing_yaw_rad), std::sin(g.closing_yaw_rad)), b(-a.y(), a.x());
  const Eigen::Vector2d c = g.grasp_B.head<2>();
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (double side : {-1.0, 1.0}) {
    std::vector<Eigen::Vector2d> r;
    for (double s : {0.5 * g.opening_m, 0.5 * g.opening_m + kPadThicknessM})
      for (double t : {-0.5 * kPadWidthM, 0.5 * kPadWidthM}) r.push_back(c + side * s * a + t * b);
    out.push_back(r);
  }
  return out;
}

// Distance between a convex quadrilateral's corners and an axis-aligned rectangle, 0 when
// they overlap (an independent check of where a pad lands; the pads are small).
double padToRect(const std::vector<Eigen::Vector2d>& pad, const Rect& r) {
  std::vector<cv::Point2f> p, q, overlap;
  for (const Eigen::Vector2d& v : pad) p.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()));
  std::swap(p[2], p[3]);
  for (const auto& v : {Eigen::Vector2d(r.lo_x, r.lo_y), Eigen::Vector2d(r.hi_x, r.lo_y), Eigen::Vector2d(r.hi_x, r.hi_y),
                        Eigen::Vector2d(r.lo_x, r.hi_y)})
    q.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()));
  if (cv::intersectConvexConvex(p, q, overlap) > 0) return 0.0;
  double d = 1e9;
  for (const Eigen::Vector2d& v : pad) {
    const double dx = std::max({r.lo_x - v.x(), 0.0, v.x() - r.hi_x});
    const double dy = std::max({r.lo_y - v.y(), 0.0, v.y() - r.hi_y});
    d = std::min(d, std::hypot(dx, dy));
  }
  return d;
}

// Concave items whose footprint's centre (its bounding box's centre, (0.685, 0.03)) and
// whose points' centroid lie off their material, 7 x 6 cm overall with 2 cm arms: an L each
// way round, a T with its stem at one end of the bar, and a U.
std::vector<std::pair<std::string, std::vector<Rect>>> concaveShapes() {
  const double x = 0.65, y = 0.0;
  return {
      {"L", {{x, y, x + 0.02, y + 0.06}, {x, y, x + 0.07, y + 0.02}}},
      {"L turned", {{x + 0.05, y, x + 0.07, y + 0.06}, {x, y + 0.04, x + 0.07, y + 0.06}}},
      {"T off-centre", {{x, y + 0.04, x + 0.07, y + 0.06}, {x + 0.005, y, x + 0.025, y + 0.06}}},
      {"U", {{x, y, x + 0.02, y + 0.06}, {x + 0.05, y, x + 0.07, y + 0.06}, {x, y, x + 0.07, y + 0.02}}},
  };
}

TEST(SeenPointsGrasp, ConcaveItemsAreGraspedOnTheirMaterialWhereTheFootprintsCentreIsNot) {
  for (const auto& [name, rects] : concaveShapes()) {
    const perception::SpatialUnit u = unitOf(1, rects, 0.025);
    ASSERT_FALSE(onMaterial(rects, Eigen::Vector2d(0.685, 0.03))) << name << ": the test's premise";
    ASSERT_FALSE(onMaterial(rects, u.centroid_B.head<2>())) << name << ": the test's premise";
    const GraspPlan g = planGrasp(testing::makeScene({u}), 1, GraspPlannerConfig{}, 0.09);
    EXPECT_TRUE(g.why_not_clear.empty()) << name << ": " << g.why_not_clear;
    // Where the fingers first touch, just inside either end of the span, is material.
    const Eigen::Vector2d a(std::cos(g.closing_yaw_rad), std::sin(g.closing_yaw_rad));
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector2d contact = g.grasp_B.head<2>() + side * (0.5 * g.unit_width_m - 0.002) * a;
      EXPECT_TRUE(onMaterial(rects, contact)) << name << ": contact at " << contact.transpose();
    }
    EXPECT_LE(g.opening_m, 0.09) << name;
    // Neither pad comes down on the item itself.
    for (const auto& pad : padRects(g))
      for (const Rect& r : rects) EXPECT_GT(padToRect(pad, r), 0.0) << name;
  }
}

TEST(SeenPointsGrasp, ClosesAlongTheLongAxisWhenANeighbourLiesAlongTheNarrowOne) {
  // An 8 x 5 cm box 3 cm tall with a 3 cm tall box 1.2 cm off its long side (along +y): a pad
  // 1 cm thick cannot come down in the gap, so the fingers close along x (8 cm, within 9).
  const Rect box{0.60, -0.025, 0.68, 0.025}, neighbour{0.60, 0.037, 0.66, 0.077};
  const auto scene = testing::makeScene({unitOf(1, {box}, 0.03), unitOf(2, {neighbour}, 0.03)});
  const GraspPlan g = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09);
  EXPECT_TRUE(g.why_not_clear.empty()) << g.why_not_clear;
  EXPECT_LT(std::abs(std::sin(g.closing_yaw_rad)), std::sin(2 * kDeg)) << g.closing_yaw_rad / kDeg;
  for (const auto& pad : padRects(g)) EXPECT_GT(padToRect(pad, neighbour), 0.001);
  EXPECT_NEAR(g.unit_width_m, 0.08, 0.003);
}

TEST(SeenPointsGrasp, SaysWhyWhenNoGraspIsClear) {
  // The same box between two such neighbours and a third at its end: every closing line puts
  // a pad on a neighbour. The planner says why, and plans the least blocked of its own
  // candidates and the footprint plan.
  const Rect box{0.60, -0.025, 0.68, 0.025};
  const auto scene = testing::makeScene({unitOf(1, {box}, 0.03), unitOf(2, {{0.60, 0.035, 0.68, 0.075}}, 0.03),
                                         unitOf(3, {{0.60, -0.075, 0.68, -0.035}}, 0.03),
                                         unitOf(4, {{0.69, -0.04, 0.73, 0.04}}, 0.03)});
  const GraspPlan g = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09);
  EXPECT_NE(g.why_not_clear.find("put a pad over seen points"), std::string::npos) << g.why_not_clear;
  const SeenPointsGrasp own = planSeenPointsGrasp(scene, *scene.find(1), SeenPointsGraspParams{}, 0.09);
  EXPECT_FALSE(own.feasible);
  EXPECT_GT(own.blocking_points, 0);
}

TEST(SeenPointsGrasp, ThePalmStaysClearOfATallNeighbour) {
  // A 4 x 2 cm item 1.5 cm tall beside a can 12 cm tall, 2.5 cm beyond its long side:
  // closing across y the pads are clear, but the palm (8 cm above the tool frame, 4 cm either
  // side along the closing axis) would come down on the can.
  const Rect item{0.64, -0.01, 0.68, 0.01}, can{0.64, 0.035, 0.68, 0.075};
  const auto scene = testing::makeScene({unitOf(1, {item}, 0.015), unitOf(2, {can}, 0.12)});
  const GraspPlan g = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09);
  EXPECT_TRUE(g.why_not_clear.empty()) << g.why_not_clear;
  // The palm box, +-4 cm along the closing axis and +-2.5 cm across, misses the can.
  const Eigen::Vector2d a(std::cos(g.closing_yaw_rad), std::sin(g.closing_yaw_rad)), b(-a.y(), a.x());
  const Eigen::Vector2d c = g.grasp_B.head<2>();
  std::vector<Eigen::Vector2d> palm;
  for (double s : {-kPalmHalfLengthM, kPalmHalfLengthM})
    for (double t : {-kPalmHalfWidthM, kPalmHalfWidthM}) palm.push_back(c + s * a + t * b);
  EXPECT_GT(padToRect(palm, can), 0.0) << "yaw " << g.closing_yaw_rad / kDeg;
  // Without the can the same item is grasped across its narrow axis (y).
  const GraspPlan alone = planGrasp(testing::makeScene({unitOf(1, {item}, 0.015)}), 1, GraspPlannerConfig{}, 0.09);
  EXPECT_GT(std::abs(std::sin(alone.closing_yaw_rad)), std::sin(88 * kDeg));
}

TEST(SeenPointsGrasp, PadsLandWhereTheCameraSawRatherThanBehindATallItem) {
  // A 4 x 4 cm item 6 cm tall seen from a camera 0.75 m above the table, 0.55 m to one side:
  // the table just beyond the item is hidden by its top, so closing along the line of sight
  // lands a pad where the camera could not see. Across it both pads land in view.
  const Rect item{0.63, -0.02, 0.67, 0.02};
  perception::SceneState scene = testing::makeScene({unitOf(1, {item}, 0.06)});
  scene.camera_B = Eigen::Vector3d(0.10, 0.0, kTableZ + 0.75);  // on the -x side
  const GraspPlan across_x = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09);
  EXPECT_TRUE(across_x.why_not_clear.empty()) << across_x.why_not_clear;
  EXPECT_GT(std::abs(std::sin(across_x.closing_yaw_rad)), std::sin(80 * kDeg)) << across_x.closing_yaw_rad / kDeg;
  scene.camera_B = Eigen::Vector3d(0.65, -0.55, kTableZ + 0.75);  // on the -y side
  const GraspPlan across_y = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09);
  EXPECT_TRUE(across_y.why_not_clear.empty()) << across_y.why_not_clear;
  EXPECT_LT(std::abs(std::sin(across_y.closing_yaw_rad)), std::sin(10 * kDeg)) << across_y.closing_yaw_rad / kDeg;
}

TEST(SeenPointsGrasp, TheDepthFollowsThePartTheFingersCloseOn) {
  // A low 2 x 6 cm slab 1.5 cm tall joined to a 2 x 2 cm post 6 cm tall: closing across the
  // slab far from the post, the tool frame goes to half the slab's height (clamped to 1.3 cm),
  // not half the unit's 6 cm.
  const Rect slab{0.60, -0.03, 0.62, 0.05}, post{0.60, -0.05, 0.62, -0.03};
  perception::SpatialUnit u = unitOf(1, {slab}, 0.015);
  const perception::SpatialUnit p = unitOf(1, {post}, 0.06);
  Eigen::Matrix<double, Eigen::Dynamic, 3> all(u.points_B.rows() + p.points_B.rows(), 3);
  all << u.points_B, p.points_B;
  u.points_B = all;
  const GraspPlan g = planGrasp(testing::makeScene({u}), 1, GraspPlannerConfig{}, 0.09);
  ASSERT_TRUE(g.why_not_clear.empty()) << g.why_not_clear;
  if (g.grasp_B.y() > -0.015) {  // across the slab, clear of the post
    EXPECT_NEAR(g.grasp_B.z() - kTableZ, 0.013, 1e-6);
  } else {
    EXPECT_NEAR(g.grasp_B.z() - kTableZ, 0.03, 1e-6);
  }
}

TEST(SeenPointsGrasp, ConfigRangesAreNamedAndTheNestedMapLoads) {
  GraspPlannerConfig c;
  c.seen_points.yaw_steps = 0;
  c.seen_points.pad_clearance_m = 0.01;  // not below min_margin_m
  c.method = "nearest";
  Problems p;
  c.validate(&p, "planner.yaml", "grasp_planner");
  ASSERT_EQ(p.list().size(), 3u);
  EXPECT_EQ(p.list()[0].field, "grasp_planner.method");
  EXPECT_EQ(p.list()[1].field, "grasp_planner.seen_points.yaw_steps");
  EXPECT_EQ(p.list()[2].field, "grasp_planner.seen_points.pad_clearance_m");

  Problems q;
  YamlFields fields(parseYaml("method: footprint\nseen_points: {yaw_steps: 24, turn_cost: 0.5}\n", "mem"), "planner.yaml",
                    "grasp_planner", &q);
  GraspPlannerConfig loaded;
  readConfig(fields, &loaded);
  fields.finish();
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(loaded.method, "footprint");
  EXPECT_EQ(loaded.seen_points.yaw_steps, 24);
  EXPECT_EQ(loaded.seen_points.turn_cost, 0.5);

  Problems r;
  YamlFields bad(parseYaml("seen_points: {yaw_step: 24}\n", "mem"), "planner.yaml", "grasp_planner", &r);
  GraspPlannerConfig ignored;
  readConfig(bad, &ignored);
  bad.finish();
  ASSERT_EQ(r.list().size(), 1u);
  EXPECT_EQ(r.list()[0].field, "grasp_planner.seen_points.yaw_step");
}

TEST(SeenPointsGrasp, AUnitWhoseCentreIsOutOfReachIsGraspedByItsNearEnd) {
  // A 10 x 4 cm bar lying along x from 0.75 to 0.85 m, the arm reaching to x = 0.78: the
  // cheapest grasp (across the bar at its centre, x = 0.80) is out of reach, one nearer the
  // robot across the same bar is not.
  const Rect bar{0.75, -0.02, 0.85, 0.02};
  const auto scene = testing::makeScene({unitOf(1, {bar}, 0.03)});
  const GraspPlan blind = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09);
  ASSERT_GT(blind.grasp_B.x(), 0.78) << "the test's premise: the cheapest grasp is beyond the reach";

  const testing::ReachUpToX robot(0.78);
  const GraspPlan g = planGrasp(scene, 1, GraspPlannerConfig{}, 0.09, &robot);
  EXPECT_TRUE(g.why_unreachable.empty()) << g.why_unreachable;
  EXPECT_TRUE(g.why_not_clear.empty()) << g.why_not_clear;
  EXPECT_LE(g.grasp_B.x(), 0.78);
  EXPECT_TRUE(bar.contains(g.grasp_B.head<2>())) << g.grasp_B.transpose();
  EXPECT_GT(robot.grasp_queries, 1);
  EXPECT_LE(robot.grasp_queries, GraspPlannerConfig{}.max_reach_checks);
}

TEST(SeenPointsGrasp, AUnitWhollyOutOfReachSaysSoAndAsksABoundedNumberOfTimes) {
  const auto scene = testing::makeScene({unitOf(1, {{0.85, -0.02, 0.89, 0.02}}, 0.03)});
  GraspPlannerConfig config;
  config.max_reach_checks = 5;
  const testing::ReachUpToX robot(0.78);
  const GraspPlan g = planGrasp(scene, 1, config, 0.09, &robot);
  EXPECT_NE(g.why_unreachable.find("none of the 5 cheapest"), std::string::npos) << g.why_unreachable;
  EXPECT_NE(g.why_unreachable.find("grasp beyond x"), std::string::npos) << g.why_unreachable;
  EXPECT_EQ(robot.grasp_queries, 5);
  // The plan is still the cheapest, for a caller that reports it.
  EXPECT_EQ(g.grasp_B, planGrasp(scene, 1, config, 0.09).grasp_B);

  // 0 checks: reach is not asked and nothing is said about it.
  config.max_reach_checks = 0;
  const testing::ReachUpToX unasked(0.78);
  EXPECT_TRUE(planGrasp(scene, 1, config, 0.09, &unasked).why_unreachable.empty());
  EXPECT_EQ(unasked.grasp_queries, 0);
}

}  // namespace
}  // namespace singulate::planning
