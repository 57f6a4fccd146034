// Tests for planning/push_planner: candidate pushes from the footprint boundary through
// the centroid, scored by forward/backward clearance, with collision-free starts.
#include "planning/push_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "planning/reach_up_to_x.h"
#include "planning/test_scenes.h"

namespace singulate::planning {
namespace {

using testing::distanceToAxisAlignedBox;
using testing::makeBox;
using testing::makeScene;
using testing::ReachUpToX;

// Geometry here is exact up to floating point; 1e-9 m is far above the observed residual (~1e-16).
constexpr double kTol = 1e-9;

// The boundary point a plan pushes from: start_B moved forward by the start offset.
Eigen::Vector2d boundaryPoint(const PushPlan& plan, const PushPlannerConfig& config) {
  return plan.start_B.head<2>() + config.start_offset_m * plan.direction_B.head<2>();
}

// A 6 cm target at (0.7, 0) and a long neighbour 8 cm to its +x.
perception::SceneState neighbourOnPlusX(double gap_m) {
  return makeScene({makeBox(1, 0.7, 0.0, 0.06, 0.06, 0.05), makeBox(2, 0.7 + 0.03 + gap_m + 0.03, 0.0, 0.06, 0.4, 0.05)});
}

TEST(PushPlanner, IsolatedUnitLengthIsCappedAtMax) {
  const PushPlannerConfig config;
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.2, 0.2, 0.05)});
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_EQ(r.plan.target_unit, 1);
  // Every boundary point of a 20 cm square is at least 10 cm from the centroid.
  EXPECT_DOUBLE_EQ(r.plan.length_m, config.max_push_length_m);
  EXPECT_EQ(r.candidates_considered, config.boundary_samples);
  EXPECT_EQ(r.candidates_feasible, config.boundary_samples);
  EXPECT_NEAR(r.plan.forward_clearance_m, config.clearance_horizon_m, kTol);
  EXPECT_NEAR(r.plan.direction_B.norm(), 1.0, kTol);
  EXPECT_EQ(r.plan.direction_B.z(), 0.0);
}

TEST(PushPlanner, LengthIsBoundaryToCentroidDistanceWhenShorter) {
  const PushPlannerConfig config;
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.05, 0.05)});
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  const double reach = (boundaryPoint(r.plan, config) - scene.units[0].centroid_B.head<2>()).norm();
  ASSERT_LT(reach, config.max_push_length_m);
  EXPECT_NEAR(r.plan.length_m, reach, kTol);
  // The push runs from the boundary point through the centroid.
  const Eigen::Vector2d to_c = scene.units[0].centroid_B.head<2>() - boundaryPoint(r.plan, config);
  EXPECT_NEAR(to_c.normalized().dot(r.plan.direction_B.head<2>()), 1.0, kTol);
}

TEST(PushPlanner, LengthIsRaisedToMin) {
  const PushPlannerConfig config;
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.01, 0.01, 0.05)});  // boundary 5-7 mm from the centroid
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_DOUBLE_EQ(r.plan.length_m, config.min_push_length_m);
}

TEST(PushPlanner, APushStopsShortOfTheUnitAhead) {
  // A 6 cm box in a channel: walls 1 cm away on +-y block the side starts, a wall 6 cm
  // behind it on -x leaves the starts there clear, and a box 2 cm ahead on +x is where every
  // clear push heads. The centroid is 3 cm from the boundary; with clearance_margin_m at 5 mm
  // the push stops that short of the box ahead (forward clearance 2 cm), and off (the
  // default) it goes 3 cm.
  const auto scene = makeScene(
      {makeBox(1, 0.7, 0.0, 0.06, 0.06, 0.05), makeBox(2, 0.7 + 0.03 + 0.02 + 0.03, 0.0, 0.06, 0.3, 0.05),
       makeBox(3, 0.7 - 0.03 - 0.06 - 0.03, 0.0, 0.06, 0.3, 0.05), makeBox(4, 0.7, 0.03 + 0.01 + 0.03, 0.1, 0.06, 0.05),
       makeBox(5, 0.7, -0.03 - 0.01 - 0.03, 0.1, 0.06, 0.05)});
  PushPlannerConfig config;
  config.clearance_margin_m = 0.005;
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  ASSERT_GT(r.plan.direction_B.x(), 0.9) << "the test's premise: the clear pushes head +x";
  ASSERT_LE(r.plan.forward_clearance_m, 0.02 + 1e-9);
  EXPECT_LE(r.plan.length_m, r.plan.forward_clearance_m - config.clearance_margin_m + 1e-9);
  EXPECT_GE(r.plan.length_m, config.min_push_length_m);

  const PushPlanResult paper = planPush(scene, 1, PushPlannerConfig{});
  ASSERT_EQ(paper.status, PlanStatus::kOk) << paper.reason;
  EXPECT_GT(paper.plan.length_m, 0.025);
}

TEST(PushPlanner, PushesAwayFromNeighbour) {
  const PushPlannerConfig config;
  const PushPlanResult r = planPush(neighbourOnPlusX(0.08), 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_GT(r.plan.direction_B.dot(-Eigen::Vector3d::UnitX()), 0.7);
  EXPECT_GT(r.plan.forward_clearance_m, r.plan.backward_clearance_m);
  // Straight away from the neighbour: the backward clearance is the 8 cm gap.
  EXPECT_NEAR(r.plan.backward_clearance_m, 0.08, 1e-6);
}

TEST(PushPlanner, ClearanceIsSweptFootprintNotJustVertices) {
  // A 1 cm neighbour 9.5 cm above the middle of a 10 cm target: rays from the target's
  // vertices (x = 0.65, 0.75) miss it; only the swept footprint sees it. Pushing -y then
  // scores best (backward 9.5 cm instead of the 30 cm horizon of every other direction).
  const PushPlannerConfig config;
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.1, 0.1, 0.05), makeBox(2, 0.7, 0.15, 0.01, 0.01, 0.05)});
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_GT(r.plan.direction_B.dot(-Eigen::Vector3d::UnitY()), 0.99);
  EXPECT_NEAR(r.plan.backward_clearance_m, 0.095, 1e-6);
  EXPECT_NEAR(r.plan.forward_clearance_m, config.clearance_horizon_m, 1e-6);
}

TEST(PushPlanner, TheWorkspaceEdgeIsAnObstacle) {
  // A lone unit 2 cm inside the workspace's -y edge (the camera sees nothing beyond it): the
  // push goes inwards, and the clearance towards the edge is the 2 cm left.
  const PushPlannerConfig config;
  auto scene = makeScene({makeBox(1, 0.7, -0.33, 0.06, 0.06, 0.05)});
  scene.workspace_min_B = Eigen::Vector2d(0.35, -0.38);
  scene.workspace_max_B = Eigen::Vector2d(1.15, 0.5);
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_GT(r.plan.direction_B.dot(Eigen::Vector3d::UnitY()), 0.99);
  EXPECT_NEAR(r.plan.backward_clearance_m, 0.02, 1e-6);
  EXPECT_NEAR(r.plan.forward_clearance_m, config.clearance_horizon_m, 1e-6);
  // Without the edge every direction is free and the first sample (from vertex 0, +x+y) wins.
  const PushPlanResult unbounded = planPush(makeScene({makeBox(1, 0.7, -0.33, 0.06, 0.06, 0.05)}), 1, config);
  EXPECT_LT(unbounded.plan.direction_B.dot(Eigen::Vector3d::UnitY()), 0.99);
}

TEST(PushPlanner, StartIsClearOfOtherUnits) {
  PushPlannerConfig config;
  // A 3 cm gap: the straight-away push would start 1 cm from the neighbour.
  auto scene = neighbourOnPlusX(0.03);
  scene.units.push_back(makeBox(3, 0.7, -0.1, 0.3, 0.06, 0.05));  // and one below, 7 cm away
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_LT(r.candidates_feasible, r.candidates_considered);
  EXPECT_GT(r.candidates_feasible, 0);
  for (const auto& u : scene.units) {
    if (u.id == 1) continue;
    EXPECT_GE(distanceToAxisAlignedBox(r.plan.start_B.head<2>(), u), config.gripper_clearance_m - kTol) << "unit " << u.id;
  }
  // And the start is outside the target itself.
  EXPECT_GT(distanceToAxisAlignedBox(r.plan.start_B.head<2>(), scene.units[0]), 0.0);
}

TEST(PushPlanner, AllStartsBlockedIsNoFeasiblePlan) {
  const PushPlannerConfig config;
  // A frame of four walls 1 cm from the 6 cm target on every side.
  const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.06, 0.06, 0.05),
                                makeBox(2, 0.7 + 0.08, 0.0, 0.08, 0.3, 0.05), makeBox(3, 0.7 - 0.08, 0.0, 0.08, 0.3, 0.05),
                                makeBox(4, 0.7, 0.08, 0.08, 0.08, 0.05), makeBox(5, 0.7, -0.08, 0.08, 0.08, 0.05)});
  const PushPlanResult r = planPush(scene, 1, config);
  EXPECT_EQ(r.status, PlanStatus::kNoFeasiblePlan);
  EXPECT_EQ(r.candidates_feasible, 0);
  EXPECT_EQ(r.candidates_considered, config.boundary_samples);
  EXPECT_NE(r.reason.find("gripper_clearance_m"), std::string::npos) << r.reason;
}

TEST(PushPlanner, AvoidDirectionsMakeADifferentDirectionWin) {
  const PushPlannerConfig config;
  const auto scene = neighbourOnPlusX(0.08);
  const PushPlanResult first = planPush(scene, 1, config);
  ASSERT_EQ(first.status, PlanStatus::kOk);
  const PushPlanResult second = planPush(scene, 1, config, {first.plan.direction_B});
  ASSERT_EQ(second.status, PlanStatus::kOk);
  const double angle_deg = std::acos(std::clamp(first.plan.direction_B.dot(second.plan.direction_B), -1.0, 1.0)) * 180 / M_PI;
  EXPECT_GT(angle_deg, config.repeat_penalty_angle_deg);

  // Without a penalty the history changes nothing.
  PushPlannerConfig no_penalty = config;
  no_penalty.repeat_penalty_m = 0.0;
  const PushPlanResult same = planPush(scene, 1, no_penalty, {first.plan.direction_B});
  EXPECT_NEAR(same.plan.direction_B.dot(first.plan.direction_B), 1.0, kTol);
}

TEST(PushPlanner, PushHeightIsFractionOfUnitHeightNeverBelowMin) {
  const PushPlannerConfig config;
  const PushPlanResult tall = planPush(makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.05, 0.08)}), 1, config);
  EXPECT_NEAR(tall.plan.start_B.z(), 0.75 + config.push_height_fraction * 0.08, kTol);
  const PushPlanResult flat = planPush(makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.05, 0.01)}), 1, config);
  EXPECT_NEAR(flat.plan.start_B.z(), 0.75 + config.min_push_height_m, kTol);
}

// Fills a box unit with a 2.5 mm grid of points on its top face (several per 5 mm cell of
// surface_levels.h): height `low_m` where x is above `split_x`, `high_m` elsewhere (a flat
// item beside a tall one, as one unit).
void fillTwoHeights(perception::SpatialUnit* u, double split_x, double low_m, double high_m, double table_z = 0.75) {
  const testing::FootprintBounds b = testing::footprintBounds(*u);
  std::vector<Eigen::Vector3d> points;
  for (double x = b.lo_x; x <= b.hi_x + 1e-9; x += 0.0025) {
    for (double y = b.lo_y; y <= b.hi_y + 1e-9; y += 0.0025) {
      points.emplace_back(x, y, table_z + (x > split_x ? low_m : high_m));
    }
  }
  u->points_B.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) u->points_B.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  u->height_m = std::max(low_m, high_m);
}

TEST(PushPlanner, PushHeightIsThatOfWhatTheGripperMeetsFirst) {
  // The push goes along -x (a neighbour 8 cm to +x), so the gripper meets the +x half first.
  // (Pushes of the upper part off: they aim above the lower part whatever its side.)
  PushPlannerConfig config;
  config.upper_part_min_step_m = 0.0;
  perception::SceneState low_first = neighbourOnPlusX(0.08);
  fillTwoHeights(&low_first.units[0], 0.7, 0.04, 0.10);
  const PushPlanResult r = planPush(low_first, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  ASSERT_GT(r.plan.direction_B.dot(-Eigen::Vector3d::UnitX()), 0.9);
  EXPECT_NEAR(r.plan.start_B.z(), 0.75 + config.push_height_fraction * 0.04, kTol);
  // Tall part first: half the tall part's height.
  perception::SceneState high_first = neighbourOnPlusX(0.08);
  fillTwoHeights(&high_first.units[0], 0.7, 0.10, 0.04);
  const PushPlanResult h = planPush(high_first, 1, config);
  ASSERT_EQ(h.status, PlanStatus::kOk) << h.reason;
  EXPECT_NEAR(h.plan.start_B.z(), 0.75 + config.push_height_fraction * 0.10, kTol);
  // With the band off, the whole unit's height, over the flat part.
  PushPlannerConfig whole = config;
  whole.contact_band_m = 0.0;
  const PushPlanResult w = planPush(low_first, 1, whole);
  EXPECT_NEAR(w.plan.start_B.z(), 0.75 + config.push_height_fraction * 0.10, kTol);
}

// The signed distance of the centroid from a plan's push line: positive when the centroid lies
// to the line's right (the line passes to its left, counter-clockwise of it seen from above).
double centroidRightOfLine(const PushPlan& plan, const PushPlannerConfig& config, const Eigen::Vector2d& centroid) {
  const Eigen::Vector2d d = plan.direction_B.head<2>();
  const Eigen::Vector2d to_c = centroid - boundaryPoint(plan, config);
  return -(d.x() * to_c.y() - d.y() * to_c.x());
}

TEST(PushPlanner, AUnitWithATallPartIsPushedAtThatPartAboveTheLowerOnesTop) {
  // A 6 cm square unit: a 10 cm tall part on -x of x = 0.7, a 4 cm one on +x; a neighbour 8 cm
  // to +x, so the push heads to -x and starts beside the low part.
  const PushPlannerConfig config;
  perception::SceneState scene = neighbourOnPlusX(0.08);
  fillTwoHeights(&scene.units[0], 0.7, 0.04, 0.10);
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_TRUE(r.plan.upper_part);
  // The tool point runs upper_part_clearance_m over the low part's top.
  EXPECT_NEAR(r.plan.start_B.z(), 0.75 + 0.04 + config.upper_part_clearance_m, 0.003);
  // The line passes through the tall part's centre (x about 0.685 m, y 0), not the unit's.
  const Eigen::Vector2d d = r.plan.direction_B.head<2>();
  const Eigen::Vector2d to_centre = Eigen::Vector2d(0.685, 0.0) - r.plan.start_B.head<2>();
  EXPECT_LT(std::abs(d.x() * to_centre.y() - d.y() * to_centre.x()), 0.004);
  // It travels over the low part before it meets the tall one.
  EXPECT_GT(r.plan.approach_m, config.start_offset_m);

  // One height: the usual push, at half the unit's height through its centroid.
  perception::SceneState flat = neighbourOnPlusX(0.08);
  fillTwoHeights(&flat.units[0], 0.7, 0.05, 0.05);
  const PushPlanResult f = planPush(flat, 1, config);
  ASSERT_EQ(f.status, PlanStatus::kOk) << f.reason;
  EXPECT_FALSE(f.plan.upper_part);
  EXPECT_NEAR(f.plan.start_B.z(), 0.75 + config.push_height_fraction * 0.05, kTol);
  EXPECT_NEAR(f.plan.approach_m, config.start_offset_m, kTol);

  // A step below upper_part_min_step_m, or the rule off: the near side's height.
  perception::SceneState small_step = neighbourOnPlusX(0.08);
  fillTwoHeights(&small_step.units[0], 0.7, 0.04, 0.04 + config.upper_part_min_step_m - 0.004);
  EXPECT_FALSE(planPush(small_step, 1, config).plan.upper_part);
  PushPlannerConfig off = config;
  off.upper_part_min_step_m = 0.0;
  const PushPlanResult o = planPush(scene, 1, off);
  EXPECT_FALSE(o.plan.upper_part);
  EXPECT_NEAR(o.plan.start_B.z(), 0.75 + config.push_height_fraction * 0.04, kTol);
}

TEST(PushPlanner, AimOffsetPushesFromTheBoundaryPointTowardAPointBesideTheCentroid) {
  // A 6 cm square with a wall 8 cm to one side: the push goes away from the wall, from one of
  // the 24 boundary samples (1 cm apart, the first at the (-x, -y) corner, counter-clockwise).
  // Aimed 1.5 cm beside the centroid, the line passes it at 1.5 r / sqrt(r^2 + 1.5^2) cm (r: the
  // sample's distance to it), to the right of it from even samples, to the left from odd ones.
  struct Wall {
    double x, y, sx, sy;
  };
  int left = 0, right = 0;
  for (const Wall& w : {Wall{0.7, -0.14, 0.4, 0.06}, Wall{0.7, 0.14, 0.4, 0.06}, Wall{0.56, 0.0, 0.06, 0.4},
                        Wall{0.84, 0.0, 0.06, 0.4}}) {
    const auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.06, 0.06, 0.05), makeBox(2, w.x, w.y, w.sx, w.sy, 0.05)});
    const Eigen::Vector2d c = scene.units[0].centroid_B.head<2>();
    PushPlannerConfig config;
    const PushPlanResult through = planPush(scene, 1, config);
    ASSERT_EQ(through.status, PlanStatus::kOk) << through.reason;
    EXPECT_NEAR(centroidRightOfLine(through.plan, config, c), 0.0, kTol);
    config.aim_offset_m = 0.015;
    // The best candidate, then the best once the earlier winners are penalised (other samples win).
    std::vector<Eigen::Vector3d> earlier;
    for (int round = 0; round < 4; ++round) {
      const PushPlanResult r = planPush(scene, 1, config, earlier);
      ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
      earlier.push_back(r.plan.direction_B);
      const Eigen::Vector2d entry = boundaryPoint(r.plan, config);
      EXPECT_NEAR(distanceToAxisAlignedBox(entry, scene.units[0]), 0.0, kTol);
      // The sample's index from its place on the perimeter.
      const Eigen::Vector2d q = entry - c;
      double arc = 0.0;
      if (std::abs(q.y() + 0.03) < 1e-9) {
        arc = q.x() + 0.03;
      } else if (std::abs(q.x() - 0.03) < 1e-9) {
        arc = 0.06 + q.y() + 0.03;
      } else if (std::abs(q.y() - 0.03) < 1e-9) {
        arc = 0.12 + 0.03 - q.x();
      } else {
        arc = 0.18 + 0.03 - q.y();
      }
      const int k = static_cast<int>(std::lround(arc / 0.01));
      const double reach = q.norm();
      const double side = centroidRightOfLine(r.plan, config, c);
      EXPECT_NEAR(std::abs(side), 0.015 * reach / std::hypot(reach, 0.015), kTol) << "sample " << k;
      EXPECT_EQ(side > 0, k % 2 == 1) << "sample " << k;
      (side > 0 ? left : right) += 1;
      EXPECT_NEAR(r.plan.length_m,
                  std::clamp(std::hypot(reach, 0.015), config.min_push_length_m, config.max_push_length_m), kTol);
    }
  }
  EXPECT_GT(left, 0);
  EXPECT_GT(right, 0);
}

TEST(PushPlanner, AUnitWithNeighboursCloseAllAroundIsBoxedIn) {
  const PushPlannerConfig config;
  // A 4 cm box with 6 cm boxes 1.5 cm away on all four sides.
  std::vector<perception::SpatialUnit> units{makeBox(1, 0.7, 0.0, 0.04, 0.04, 0.04)};
  const double off = 0.02 + 0.015 + 0.03;
  units.push_back(makeBox(2, 0.7 + off, 0.0, 0.06, 0.2, 0.04));
  units.push_back(makeBox(3, 0.7 - off, 0.0, 0.06, 0.2, 0.04));
  units.push_back(makeBox(4, 0.7, off, 0.2, 0.06, 0.04));
  units.push_back(makeBox(5, 0.7, -off, 0.2, 0.06, 0.04));
  const perception::SceneState boxed = makeScene(units);
  EXPECT_EQ(clearPushStarts(boxed, 1, config), 0);
  EXPECT_EQ(planPush(boxed, 1, config).status, PlanStatus::kNoFeasiblePlan);
  // One side opened: some starts are clear, and planPush finds one of them.
  units.pop_back();
  const perception::SceneState open = makeScene(units);
  EXPECT_GT(clearPushStarts(open, 1, config), 0);
  EXPECT_LT(clearPushStarts(open, 1, config), config.boundary_samples);
  EXPECT_EQ(planPush(open, 1, config).status, PlanStatus::kOk);
  EXPECT_EQ(clearPushStarts(makeScene({makeBox(1, 0.7, 0.0, 0.04, 0.04, 0.04)}), 1, config), config.boundary_samples);
  EXPECT_THROW(clearPushStarts(open, 9, config), InputError);
}

TEST(PushPlanner, AUnitInACornerOfItsNeighboursHasClearPushesButNoRoomAhead) {
  const PushPlannerConfig config;
  // A 3 cm box with 5 cm boxes 3 mm away on its +x and +y sides: pushes from the free sides
  // are clear, and every one of them heads into a neighbour.
  const perception::SceneState corner = makeScene({makeBox(1, 0.75, 0.0, 0.03, 0.03, 0.04),
                                                   makeBox(2, 0.75 + 0.015 + 0.003 + 0.025, 0.0, 0.05, 0.05, 0.04),
                                                   makeBox(3, 0.74, 0.015 + 0.003 + 0.025, 0.05, 0.05, 0.04)});
  const PushRoom room = pushRoom(corner, 1, config);
  EXPECT_GT(room.clear_starts, 0);
  EXPECT_EQ(room.clear_starts, clearPushStarts(corner, 1, config));
  EXPECT_LT(room.most_room_ahead_m, 0.005);
  // The neighbour on +x can be pushed along +y, past the other one, with the whole horizon free.
  EXPECT_NEAR(pushRoom(corner, 2, config).most_room_ahead_m, config.clearance_horizon_m, 1e-9);
  // Alone, the box has the horizon ahead every way.
  const PushRoom alone = pushRoom(makeScene({makeBox(1, 0.75, 0.0, 0.03, 0.03, 0.04)}), 1, config);
  EXPECT_EQ(alone.clear_starts, config.boundary_samples);
  EXPECT_NEAR(alone.most_room_ahead_m, config.clearance_horizon_m, 1e-9);
}

TEST(PushPlanner, PushHeightFollowsATiltedTable) {
  const PushPlannerConfig config;
  auto scene = makeScene({makeBox(1, 0.7, 0.0, 0.05, 0.05, 0.08)});
  scene.table.normal_B = Eigen::Vector3d(0.05, -0.03, 1.0).normalized();
  scene.table.offset = -scene.table.normal_B.dot(Eigen::Vector3d(0.7, 0.0, 0.75));
  const PushPlanResult r = planPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  // The start is 4 cm vertically above the table: perpendicular height 4 cm * n_z.
  EXPECT_NEAR(scene.table.height(r.plan.start_B), 0.04 * scene.table.normal_B.z(), kTol);
}

TEST(PushPlanner, IsDeterministic) {
  const PushPlannerConfig config;
  auto scene = neighbourOnPlusX(0.05);
  scene.units.push_back(makeBox(3, 0.6, 0.12, 0.05, 0.07, 0.03));
  const PushPlanResult a = planPush(scene, 1, config, {Eigen::Vector3d(-1, 0, 0)});
  const PushPlanResult b = planPush(scene, 1, config, {Eigen::Vector3d(-1, 0, 0)});
  EXPECT_EQ(a.plan.start_B, b.plan.start_B);
  EXPECT_EQ(a.plan.direction_B, b.plan.direction_B);
  EXPECT_EQ(a.plan.length_m, b.plan.length_m);
  EXPECT_EQ(a.candidates_feasible, b.candidates_feasible);
}

// A 6 cm target at (0.7, 0) and a long neighbour 6 cm to its -x: the best push is along +x.
perception::SceneState neighbourOnMinusX() {
  return makeScene({makeBox(1, 0.7, 0.0, 0.06, 0.06, 0.05), makeBox(2, 0.7 - 0.03 - 0.06 - 0.03, 0.0, 0.06, 0.4, 0.05)});
}

TEST(PushPlanner, APushThatWouldLeaveTheTargetBeyondReachIsNotPlanned) {
  const PushPlannerConfig config;
  const auto scene = neighbourOnMinusX();
  const PushPlanResult unchecked = planPush(scene, 1, config);
  ASSERT_EQ(unchecked.status, PlanStatus::kOk) << unchecked.reason;
  ASSERT_GT(unchecked.plan.direction_B.x(), 0.9) << "away from the neighbour, towards the reach limit";

  // The +x push itself stays within x <= 0.76 (it ends at 0.70), but it leaves the target's
  // far edge at 0.76: a push back would have to start beyond the limit.
  const ReachUpToX robot(0.76);
  const PushPlanResult r = planPush(scene, 1, config, {}, &robot);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_GT(r.candidates_unreachable, 0);
  EXPECT_GT(robot.push_queries, r.candidates_unreachable);  // the chosen one was asked too
  EXPECT_GT(robot.grasp_queries, 0);
  EXPECT_EQ(robot.whyUnreachable(r.plan), "");
  const double moved_centroid_x = 0.7 + r.plan.length_m * r.plan.direction_B.x();
  EXPECT_LE(moved_centroid_x + config.start_offset_m, 0.76);
  EXPECT_LT(r.plan.direction_B.x(), unchecked.plan.direction_B.x());
}

TEST(PushPlanner, ATargetBeyondReachHasNoFeasiblePushAndTheReasonSaysSo) {
  const ReachUpToX robot(0.6);
  const PushPlanResult r = planPush(neighbourOnMinusX(), 1, PushPlannerConfig{}, {}, &robot);
  EXPECT_EQ(r.status, PlanStatus::kNoFeasiblePlan);
  EXPECT_EQ(r.candidates_unreachable, r.candidates_feasible);
  EXPECT_NE(r.reason.find("out of the arm's reach"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("beyond x = 0.6"), std::string::npos) << r.reason;
}

// A 6 cm target at (0.73, 0) and a long neighbour 6 cm to its -y: the best push is along +y,
// which keeps the target at x = 0.73, 1 cm inside a reach limit at x = 0.74.
TEST(PushPlanner, TheGraspAfterAPushIsCheckedWithAMarginForDrift) {
  const perception::SceneState scene =
      makeScene({makeBox(1, 0.73, 0.0, 0.06, 0.06, 0.05), makeBox(2, 0.6, -0.03 - 0.06 - 0.03, 0.4, 0.06, 0.05)});
  const ReachUpToX robot(0.74);
  PushPlannerConfig no_margin;
  no_margin.reach_margin_m = 0.0;
  const PushPlanResult sideways = planPush(scene, 1, no_margin, {}, &robot);
  ASSERT_EQ(sideways.status, PlanStatus::kOk) << sideways.reason;
  EXPECT_GT(sideways.plan.direction_B.y(), 0.9) << "away from the neighbour";

  // With 2 cm for drift the grasp after any push is checked at x >= 0.75: nothing passes.
  PushPlannerConfig with_margin;
  with_margin.reach_margin_m = 0.02;
  const PushPlanResult r = planPush(scene, 1, with_margin, {}, &robot);
  EXPECT_EQ(r.status, PlanStatus::kNoFeasiblePlan);
  EXPECT_NE(r.reason.find("a grasp after it: grasp beyond x = 0.74"), std::string::npos) << r.reason;
}

TEST(PushPlanner, PushesKeepTheTargetInsideTheRobotsTableReach) {
  // The target at 0.72 m from the shoulder, 8 cm inside a reach band's outer edge, with its
  // neighbour on the shoulder's side: the paper's clearance alone pushes it outward, towards
  // the edge; the reach bounds the room ahead, and the push goes sideways instead.
  const auto scene = makeScene({makeBox(1, 0.72, 0.0, 0.06, 0.06, 0.05),
                                makeBox(2, 0.72 - 0.03 - 0.06 - 0.03, 0.0, 0.06, 0.4, 0.05)});
  ReachUpToX robot(10.0);
  robot.table_reach.bearing_rad = {-1.0, 1.0};
  robot.table_reach.inner_m = {0.3, 0.3};
  robot.table_reach.outer_m = {0.8, 0.8};
  PushPlannerConfig off;
  off.keep_in_reach = false;
  const PushPlanResult outward = planPush(scene, 1, off, {}, &robot);
  ASSERT_EQ(outward.status, PlanStatus::kOk) << outward.reason;
  EXPECT_GT(outward.plan.direction_B.x(), 0.9);

  const PushPlannerConfig on;
  const PushPlanResult r = planPush(scene, 1, on, {}, &robot);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_LT(r.plan.direction_B.x(), 0.5) << "not towards the reach's edge";
  EXPECT_LT(r.plan.forward_clearance_m, on.clearance_horizon_m);
  // Its room ahead ends where the centroid would come within the margin of the edge.
  const Eigen::Vector2d d = r.plan.direction_B.head<2>();
  const double free = robot.table_reach.freeDistance(Eigen::Vector2d(0.72, 0.0), d, on.reach_keep_margin_m, 1.0);
  EXPECT_LE(r.plan.forward_clearance_m, free + 1e-9);

  // A target already at the edge is pushed back in, away from it.
  const auto at_edge = makeScene({makeBox(1, 0.79, 0.0, 0.06, 0.06, 0.05), makeBox(3, 0.79, 0.25, 0.06, 0.06, 0.05)});
  const PushPlanResult back = planPush(at_edge, 1, on, {}, &robot);
  ASSERT_EQ(back.status, PlanStatus::kOk) << back.reason;
  const Eigen::Vector2d c(0.79, 0.0);
  const Eigen::Vector2d c_after = c + back.plan.length_m * back.plan.direction_B.head<2>();
  EXPECT_LT(back.plan.direction_B.x(), -0.2);
  EXPECT_LT(c_after.norm(), c.norm()) << "nearer the shoulder, at the origin";
}

TEST(PushPlanner, TheFarEndOfALongUnitIsKeptInReachToo) {
  // A 30 cm bar along x from 0.47 to 0.77 m, its centroid at 0.62, in a channel (walls 1 cm
  // away on +-y, one 6 cm behind its near end), the reach's outer edge at 0.8 m. Keeping only
  // the centroid in reach leaves it 15 cm of room outward, and the push carries the far end
  // towards the edge (the default); keeping the footprint in reach (margin 0) leaves 3 cm,
  // and the push goes back in.
  const auto scene =
      makeScene({makeBox(1, 0.62, 0.0, 0.30, 0.05, 0.05), makeBox(2, 0.47 - 0.06 - 0.03, 0.0, 0.06, 0.3, 0.05),
                 makeBox(3, 0.62, 0.025 + 0.01 + 0.03, 0.4, 0.06, 0.05),
                 makeBox(4, 0.62, -0.025 - 0.01 - 0.03, 0.4, 0.06, 0.05)});
  ReachUpToX robot(10.0);
  robot.table_reach.bearing_rad = {-1.0, 1.0};
  robot.table_reach.inner_m = {0.3, 0.3};
  robot.table_reach.outer_m = {0.8, 0.8};
  const PushPlanResult outward = planPush(scene, 1, PushPlannerConfig{}, {}, &robot);
  ASSERT_EQ(outward.status, PlanStatus::kOk) << outward.reason;
  EXPECT_GT(outward.plan.direction_B.x(), 0.9) << "the test's premise";

  PushPlannerConfig config;
  config.reach_keep_footprint_margin_m = 0.0;
  const PushPlanResult r = planPush(scene, 1, config, {}, &robot);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_LT(r.plan.direction_B.x(), -0.9);
  EXPECT_LE(0.77 + r.plan.length_m * r.plan.direction_B.x(), 0.8);
}

TEST(PushPlanner, ReachCheckOffIgnoresTheRobot) {
  PushPlannerConfig config;
  config.check_reach = false;
  const ReachUpToX robot(0.6);
  const PushPlanResult r = planPush(neighbourOnMinusX(), 1, config, {}, &robot);
  const PushPlanResult unchecked = planPush(neighbourOnMinusX(), 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_EQ(robot.push_queries + robot.grasp_queries, 0);
  EXPECT_EQ(r.plan.direction_B, unchecked.plan.direction_B);
  EXPECT_EQ(r.plan.start_B, unchecked.plan.start_B);
}

TEST(PushPlanner, UnknownTargetThrowsInputErrorListingIds) {
  const auto scene = neighbourOnPlusX(0.08);
  try {
    planPush(scene, 7, PushPlannerConfig{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].field, "target");
    EXPECT_NE(e.problems()[0].message.find("7"), std::string::npos);
    EXPECT_NE(e.problems()[0].message.find("1, 2"), std::string::npos) << e.what();
  }
}

TEST(PushPlanner, InvalidConfigThrowsInputError) {
  PushPlannerConfig config;
  config.start_offset_m = 0.0;
  EXPECT_THROW(planPush(neighbourOnPlusX(0.08), 1, config), InputError);
}

TEST(PushPlannerConfig, DefaultsValidate) {
  Problems p;
  PushPlannerConfig{}.validate(&p, "f", "push_planner");
  EXPECT_TRUE(p.empty());
}

TEST(PushPlannerConfig, ValidationNamesBadFields) {
  PushPlannerConfig c;
  c.boundary_samples = 0;
  c.push_height_fraction = 1.5;
  c.max_push_length_m = 0.005;  // below min_push_length_m
  c.reach_margin_m = -0.01;
  c.clearance_margin_m = 0.06;
  Problems p;
  c.validate(&p, "planner.yaml", "push_planner");
  ASSERT_EQ(p.list().size(), 5u);
  EXPECT_EQ(p.list()[0].file, "planner.yaml");
  EXPECT_EQ(p.list()[0].field, "push_planner.boundary_samples");
  EXPECT_EQ(p.list()[1].field, "push_planner.clearance_margin_m");
  EXPECT_NE(p.list()[1].message.find("0.06"), std::string::npos);
  EXPECT_EQ(p.list()[2].field, "push_planner.max_push_length_m");
  EXPECT_EQ(p.list()[3].field, "push_planner.push_height_fraction");
  EXPECT_NE(p.list()[3].message.find("1.5"), std::string::npos);
  EXPECT_EQ(p.list()[4].field, "push_planner.reach_margin_m");
  EXPECT_NE(p.list()[4].message.find("-0.01"), std::string::npos);
}

TEST(PushPlannerConfig, AimOffsetOutsideItsRangeIsNamed) {
  PushPlannerConfig c;
  c.aim_offset_m = 0.06;
  Problems p;
  c.validate(&p, "planner.yaml", "push_planner");
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "push_planner.aim_offset_m");
  EXPECT_NE(p.list()[0].message.find("0.06"), std::string::npos);
}

TEST(PushPlannerConfig, UpperPartSettingsOutsideTheirRangesAreNamed) {
  PushPlannerConfig c;
  c.upper_part_min_step_m = 0.3;
  c.upper_part_clearance_m = -0.01;
  Problems p;
  c.validate(&p, "planner.yaml", "push_planner");
  ASSERT_EQ(p.list().size(), 2u);
  EXPECT_EQ(p.list()[0].field, "push_planner.upper_part_min_step_m");
  EXPECT_NE(p.list()[0].message.find("0.3"), std::string::npos);
  EXPECT_EQ(p.list()[1].field, "push_planner.upper_part_clearance_m");
}

TEST(PushPlannerConfig, LoadsYamlAndReportsUnknownKeys) {
  Problems p;
  const YAML::Node node = parseYaml("boundary_samples: 36\nmax_push_length_m: 0.03\nbackwards_weight: 1\n", "mem");
  YamlFields fields(node, "planner.yaml", "push_planner", &p);
  PushPlannerConfig c;
  readConfig(fields, &c);
  fields.finish();
  EXPECT_EQ(c.boundary_samples, 36);
  EXPECT_EQ(c.max_push_length_m, 0.03);
  EXPECT_EQ(c.backward_weight, PushPlannerConfig{}.backward_weight);
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "push_planner.backwards_weight");
}

// A scene cropped to the default workspace's (x, y) box, with the given units.
perception::SceneState cropped(std::vector<perception::SpatialUnit> units) {
  perception::SceneState scene = makeScene(std::move(units));
  scene.workspace_min_B = Eigen::Vector2d(0.35, -0.38);
  scene.workspace_max_B = Eigen::Vector2d(1.15, 0.5);
  return scene;
}

TEST(InwardPush, PushesAUnitCutAtASideAlongItsInwardNormalFromBeyondItsUnseenPart) {
  // The seen part of a unit reaching out across y = -0.38.
  const perception::SceneState scene = cropped({makeBox(1, 0.7, -0.365, 0.06, 0.03, 0.04)});
  const PushPlannerConfig config;
  const PushPlanResult r = planInwardPush(scene, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_NEAR(r.plan.direction_B.x(), 0.0, kTol);
  EXPECT_NEAR(r.plan.direction_B.y(), 1.0, kTol);
  // From the seen rear (y = -0.38), inward_reach_out_m + start_offset_m further out.
  EXPECT_NEAR(r.plan.start_B.y(), -0.38 - config.inward_reach_out_m - config.start_offset_m, kTol);
  EXPECT_NEAR(r.plan.start_B.x(), 0.7, kTol);
  EXPECT_NEAR(r.plan.approach_m, config.inward_reach_out_m + config.start_offset_m, kTol);
  EXPECT_NEAR(r.plan.length_m, config.inward_push_length_m, kTol);
}

TEST(InwardPush, AtACornerPushesAlongTheDiagonal) {
  const perception::SceneState scene = cropped({makeBox(1, 0.37, -0.36, 0.04, 0.04, 0.04)});
  const PushPlanResult r = planInwardPush(scene, 1, PushPlannerConfig{});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_NEAR(r.plan.direction_B.x(), M_SQRT1_2, kTol);
  EXPECT_NEAR(r.plan.direction_B.y(), M_SQRT1_2, kTol);
}

TEST(InwardPush, TurnsAwayFromFailedDirectionsAndFromABlockedStart) {
  const PushPlannerConfig config;
  const perception::SceneState alone = cropped({makeBox(1, 0.7, -0.365, 0.06, 0.03, 0.04)});
  const PushPlanResult turned = planInwardPush(alone, 1, config, {Eigen::Vector3d::UnitY()});
  ASSERT_EQ(turned.status, PlanStatus::kOk) << turned.reason;
  EXPECT_NEAR(turned.plan.direction_B.y(), std::cos(20.0 * M_PI / 180.0), 1e-9);
  // A unit right where the straight push would start (but not ahead of the target) turns it too.
  const perception::SceneState blocked =
      cropped({makeBox(1, 0.7, -0.365, 0.06, 0.03, 0.04), makeBox(2, 0.7, -0.44, 0.04, 0.03, 0.04)});
  const PushPlanResult r = planInwardPush(blocked, 1, config);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  EXPECT_LT(r.plan.direction_B.y(), 0.99);
  EXPECT_GE(distanceToAxisAlignedBox(r.plan.start_B.head<2>(), blocked.units[1]), config.gripper_clearance_m);
  // Every direction failed: no plan, and the reason says why.
  std::vector<Eigen::Vector3d> all;
  for (double deg : {0.0, 20.0, -20.0, 40.0, -40.0}) {
    all.emplace_back(-std::sin(deg * M_PI / 180.0), std::cos(deg * M_PI / 180.0), 0.0);
  }
  const PushPlanResult none = planInwardPush(alone, 1, config, all);
  EXPECT_EQ(none.status, PlanStatus::kNoFeasiblePlan);
  EXPECT_NE(none.reason.find("failed before"), std::string::npos) << none.reason;
}

TEST(InwardPush, AUnitInsideTheWorkspaceHasNoInwardPush) {
  const PushPlanResult r = planInwardPush(cropped({makeBox(1, 0.7, 0.0, 0.06, 0.06, 0.04)}), 1, PushPlannerConfig{});
  EXPECT_EQ(r.status, PlanStatus::kNoFeasiblePlan);
  EXPECT_NE(r.reason.find("does not touch"), std::string::npos) << r.reason;
  EXPECT_THROW(planInwardPush(cropped({}), 3, PushPlannerConfig{}), InputError);
}

}  // namespace
}  // namespace singulate::planning
