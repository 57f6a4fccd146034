#include "sim/pr2/simulated_pr2.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/paths.h"
#include "sim/world/oracle.h"

namespace singulate::sim {
namespace {

ScenarioSpec singleItem(const std::string& type) {
  ScenarioSpec spec = loadScenario(dataPath("scenarios/single_item.yaml"));
  spec.items = {ItemCount{type, 1}};
  return spec;
}

TEST(SimulatedPr2, PushMovesAnIsolatedBoxInThePlannedDirection) {
  int good = 0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto scene = Scene::build(singleItem("box_checker"), static_cast<std::uint64_t>(seed), ItemLibrary::shipped());
    SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
    const ItemState before = scene->world().item(1);
    const double angle = 2 * M_PI * seed / seeds;
    PushPlan plan;
    plan.direction_B = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0);
    const double radius = scene->world().itemType(1).bounding_radius;
    plan.start_B = before.X_BM.translation() - (radius + 0.02) * plan.direction_B;
    plan.start_B.z() = 0.75 + 0.015;
    // Free travel to the box's near face: its support distance along -d (half extents on rotated axes).
    const Eigen::Vector3d half = 0.5 * scene->world().itemType(1).extents;
    double near_face = 0.0;
    for (int a = 0; a < 3; ++a) near_face += half[a] * std::abs(before.X_BM.linear().col(a).dot(plan.direction_B));
    plan.approach_m = radius + 0.02 - near_face;
    plan.length_m = 0.03;
    EXPECT_EQ(robot.whyUnreachable(plan), "") << "seed " << seed;
    const double clock0 = robot.clockSeconds();
    const ActionReport report = robot.push(plan);
    ASSERT_EQ(report.status, ActionStatus::kDone) << report.reason;
    EXPECT_NEAR(robot.clockSeconds() - clock0, report.duration_s, 1e-9);
    const Eigen::Vector3d moved = scene->world().item(1).X_BM.translation() - before.X_BM.translation();
    const double along = moved.head<2>().dot(plan.direction_B.head<2>());
    const double angle_error = std::acos(std::clamp(along / std::max(1e-9, moved.head<2>().norm()), -1.0, 1.0));
    const bool ok = angle_error < 20.0 * M_PI / 180 && moved.head<2>().norm() > 0.5 * plan.length_m &&
                    moved.head<2>().norm() < 1.5 * plan.length_m;
    good += ok;
    if (!ok)
      std::printf("seed %d: moved %.4f m at %.1f deg off\n", seed, moved.head<2>().norm(), angle_error * 180 / M_PI);
  }
  EXPECT_GE(good, 18);  // 90% of seeds
}

TEST(SimulatedPr2, ReachCheckAgreesWithWhatTheArmCanDo) {
  // Pushes along +x and grasps over the empty table (y = 0.1, clear of the item at y = -0.15),
  // from well inside the reach to beyond it: the planners' reach check must say "unreachable"
  // exactly where the action then fails, or pushes strand items or good pushes are refused.
  auto scene = Scene::build(singleItem("box_checker"), 1, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  int reachable = 0, unreachable = 0;
  for (double x = 0.62; x <= 0.90; x += 0.04) {
    PushPlan push;
    push.start_B = Eigen::Vector3d(x, 0.1, 0.75 + 0.015);
    push.direction_B = Eigen::Vector3d::UnitX();
    push.approach_m = 0.02;
    push.length_m = 0.03;
    const std::string why_push = robot.whyUnreachable(push);
    const ActionReport pushed = robot.push(push);
    EXPECT_EQ(why_push.empty(), pushed.status == ActionStatus::kDone)
        << "push at x " << x << ": check '" << why_push << "', action '" << pushed.reason << "'";
    GraspPlan grasp;
    grasp.grasp_B = Eigen::Vector3d(x, 0.1, 0.75 + 0.02);
    grasp.closing_yaw_rad = 0.4;
    const std::string why_grasp = robot.whyUnreachable(grasp);
    const GraspReport grasped = robot.grasp(grasp);
    EXPECT_EQ(why_grasp.empty(), grasped.status == ActionStatus::kDone)
        << "grasp at x " << x << ": check '" << why_grasp << "', action '" << grasped.reason << "'";
    (why_push.empty() ? reachable : unreachable) += 1;
  }
  EXPECT_GE(reachable, 2);
  EXPECT_GE(unreachable, 2);
}

TEST(SimulatedPr2, TableReachIsWhereTopDownGraspsSolve) {
  // Inside the band, 2 cm from each edge, grasps at any closing yaw solve; 3 cm beyond the
  // outer edge they do not. The pile sits well inside it.
  auto scene = Scene::build(singleItem("box_checker"), 1, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  const TableReach reach = robot.tableReach();
  ASSERT_TRUE(reach.bounded());
  ASSERT_EQ(reach.bearing_rad.size(), reach.inner_m.size());
  ASSERT_EQ(reach.bearing_rad.size(), reach.outer_m.size());
  const double z = scene->world().tableTop() + 0.03;
  int inside_ok = 0, inside = 0, beyond_ok = 0, beyond = 0;
  for (std::size_t i = 0; i < reach.bearing_rad.size(); ++i) {
    const double b = reach.bearing_rad[i];
    EXPECT_LT(reach.inner_m[i], reach.outer_m[i]);
    const Eigen::Vector2d u(std::cos(b), std::sin(b));
    for (double yaw : {0.0, 0.7, 1.9}) {
      auto solves = [&](double radius) {
        GraspPlan probe;
        const Eigen::Vector2d p = reach.centre_B + radius * u;
        probe.grasp_B = Eigen::Vector3d(p.x(), p.y(), z);
        probe.closing_yaw_rad = yaw;
        return robot.whyUnreachable(probe).empty();
      };
      for (double r : {reach.inner_m[i] + 0.02, 0.5 * (reach.inner_m[i] + reach.outer_m[i]), reach.outer_m[i] - 0.02}) {
        ++inside;
        inside_ok += solves(r);
      }
      ++beyond;
      beyond_ok += solves(reach.outer_m[i] + 0.03);
    }
  }
  EXPECT_GE(inside_ok, 0.95 * inside);
  EXPECT_LE(beyond_ok, 0.05 * beyond);
  // The shoulder is right of the base's origin, and the default pile's centre (0.6, -0.1) is reachable.
  EXPECT_LT(reach.centre_B.y(), 0.0);
  EXPECT_EQ(reach.excess(Eigen::Vector2d(0.6, -0.1), 0.05), 0.0);
  EXPECT_GT(reach.excess(Eigen::Vector2d(1.1, -0.1), 0.0), 0.1);
}

// A top-down grasp at the item's true centre (tests may use ground truth to plan).
GraspPlan truthGrasp(const Scene& scene, int id) {
  const ItemState s = scene.world().item(id);
  const ItemType& type = scene.world().itemType(id);
  GraspPlan plan;
  plan.grasp_B = s.X_BM.translation();
  // The fingertips reach 1 cm below the tool frame: keep the tool at least 1.3 cm above the table.
  plan.grasp_B.z() = std::max(0.75 + 0.013, s.X_BM.translation().z());
  // Close across the item's narrowest horizontal extent.
  double best = 1e9;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d a = s.X_BM.linear().col(axis);
    if (std::abs(a.z()) > 0.7) continue;  // the vertical axis
    if (type.extents[axis] < best) {
      best = type.extents[axis];
      plan.closing_yaw_rad = std::atan2(a.y(), a.x());
    }
  }
  plan.unit_width_m = best;
  return plan;
}

TEST(SimulatedPr2, GraspLiftsAndCountsEveryItemTypeNarrowerThanTheGripper) {
  const int seeds = 20;
  for (const std::string& type : ItemLibrary::shipped().names()) {
    int counted = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      auto scene = Scene::build(singleItem(type), static_cast<std::uint64_t>(seed), ItemLibrary::shipped());
      SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
      const auto before = scene->world().items();
      GraspReport report;
      std::vector<int> lifted;
      try {
        report = robot.grasp(truthGrasp(*scene, 1));
        lifted = itemsLifted(scene->world(), before);
      } catch (const SimulationError& e) {
        report.reason = e.what();  // a blow-up counts as a failed grasp
      }
      counted += report.holding && lifted.size() == 1;
      if (!(report.holding && lifted.size() == 1) && std::getenv("SINGULATE_DEBUG")) {
        std::printf("%s seed %d: holding %d gap %.4f lifted %zu %s z %.3f\n", type.c_str(), seed, report.holding,
                    report.fingertip_gap_m, lifted.size(), report.reason.c_str(), before[0].X_BM.translation().z());
      }
    }
    EXPECT_GE(counted, 18) << type << ": " << counted << " of " << seeds;
  }
}

TEST(SimulatedPr2, GraspOverEmptyTableReadsEmpty) {
  auto scene = Scene::build(singleItem("box_checker"), 1, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  GraspPlan plan;
  plan.grasp_B = Eigen::Vector3d(0.55, 0.1, 0.77);
  const GraspReport report = robot.grasp(plan);
  EXPECT_EQ(report.status, ActionStatus::kDone) << report.reason;
  EXPECT_FALSE(report.holding);
  EXPECT_LT(report.fingertip_gap_m, 0.004);
}

TEST(SimulatedPr2, GraspWhoseLastDescentLandsOnANeighbourClosesWhereItStopped) {
  // A 4.5 cm cube with a 3 cm tall box 5 mm beside it, under the +y finger of a grasp
  // closing along y: the descent stops with the fingertips on the box's top, 3 cm up,
  // where closing still takes the cube. Rising the retry height (3 cm) before closing,
  // as the last descent once did, closes above the cube's top on nothing.
  ScenarioSpec spec = singleItem("cube_dots");
  spec.items.push_back(ItemCount{"box_checker", 1});
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  World& world = scene->world();
  int cube = 0, box = 0;
  for (const ItemState& it : world.items()) (it.type == "cube_dots" ? cube : box) = it.id;
  ASSERT_TRUE(cube > 0 && box > 0);
  const Eigen::Vector2d c(0.60, -0.15);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << c, world.tableTop() + 0.5 * world.itemType(cube).extents.z() + 0.001;
  world.setItemPose(cube, X);
  X.translation() << c.x(), c.y() + 0.0225 + 0.005 + 0.02,
      world.tableTop() + 0.5 * world.itemType(box).extents.z() + 0.001;
  world.setItemPose(box, X);
  world.step(static_cast<int>(std::ceil(1.0 / world.physics().time_step)));

  ManipulationConfig one_descent;
  one_descent.grasp_descent_retries = 1;  // no shifted retries: the first descent is the last
  SimulatedPr2 robot(*scene, one_descent, 1);
  const auto before = world.items();
  GraspPlan plan;
  plan.grasp_B << world.item(cube).X_BM.translation().head<2>(), world.tableTop() + 0.0225;
  plan.closing_yaw_rad = M_PI / 2;
  plan.unit_width_m = 0.045;  // opens to 7.5 cm: the +y finger's pad spans 3.75-4.75 cm, over the box
  const GraspReport report = robot.grasp(plan);
  EXPECT_EQ(report.status, ActionStatus::kDone) << report.reason;
  EXPECT_TRUE(report.holding) << "gap " << report.fingertip_gap_m;
  EXPECT_EQ(itemsLifted(world, before), std::vector<int>{cube});
}

TEST(SimulatedPr2, PlaceCarriesTheHeldItemToTheArrangementArea) {
  auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  const ActionReport report = robot.place();
  EXPECT_EQ(report.status, ActionStatus::kDone) << report.reason;
  scene->world().step(240);
  EXPECT_EQ(itemsInArea(scene->world(), robot.arrangementSlots()), std::vector<int>{1});
  EXPECT_TRUE(lostItems(scene->world(), scene->spec()).empty());
}

TEST(SimulatedPr2, WithBoxShapesAHeldBoxIsSetDownInItsSlotNotPressedIntoTheTable) {
  // Squeezing a HullBox, the pads' contacts settle just above zero distance; the set-down
  // guard still knows the item is held, so the hand stops when it rests on the table.
  for (const char* type : {"box_checker", "box_blocks"}) {
    for (std::uint64_t seed : {1, 2}) {
      ScenarioSpec spec = singleItem(type);
      spec.physics.box_shapes = true;
      auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
      SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
      ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding) << type << " seed " << seed;
      const ActionReport report = robot.place();
      EXPECT_EQ(report.status, ActionStatus::kDone) << type << " seed " << seed << ": " << report.reason;
      scene->world().step(240);
      EXPECT_EQ(itemsInArea(scene->world(), robot.arrangementSlots()), std::vector<int>{1}) << type << " seed " << seed;
      const World& world = scene->world();
      EXPECT_GT(world.item(1).X_BM.translation().z(), world.tableTop() + 0.4 * world.itemType(1).extents.z())
          << type << " seed " << seed << ": pressed into the table";
    }
  }
}

TEST(SimulatedPr2, APlaceWithNothingInHandKeepsTheSlotForTheNextItem) {
  // An item that slips out on the way leaves the hand empty above the slot: the slot stays
  // free, and the next item held goes into it.
  auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  const PlaceReport empty = robot.place();
  EXPECT_EQ(empty.status, ActionStatus::kDone) << empty.reason;
  EXPECT_FALSE(empty.delivered);
  EXPECT_EQ(robot.nextSlot(), 0);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  const PlaceReport placed = robot.place();
  EXPECT_TRUE(placed.delivered);
  EXPECT_EQ(robot.nextSlot(), 1);
  scene->world().step(240);
  const Eigen::Vector2d at = scene->world().item(1).X_BM.translation().head<2>();
  EXPECT_LT((at - robot.arrangementSlots()[0]).norm(), 0.03);
}

// Kinematic free moves change wall time, not the robot's work: a grasp and a place put the
// item in the same slot in about the same robot time, and the arm ends where the fully
// simulated run leaves it. (Not exactly: a simulated arm lags its command by a few mm, a
// kinematic one does not, so the fingers close on the item a little differently.)
TEST(SimulatedPr2, KinematicFreeMovesEndWhereSimulatedOnesDo) {
  struct Outcome {
    Eigen::Vector3d p_item, p_tool;
    double clock_s;
    long kinematic_steps, simulated_steps;
    std::vector<int> in_area;
  };
  auto run = [](bool kinematic) {
    auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
    ManipulationConfig config;
    config.kinematic_free_moves = kinematic;
    SimulatedPr2 robot(*scene, config, 1);
    EXPECT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
    EXPECT_EQ(robot.place().status, ActionStatus::kDone);
    robot.retract();
    return Outcome{scene->world().item(1).X_BM.translation(),
                   robot.toolPose().translation(),
                   robot.clockSeconds(),
                   robot.kinematicSteps(),
                   robot.simulatedSteps(),
                   itemsInArea(scene->world(), robot.arrangementSlots())};
  };
  const Outcome simulated = run(false), kinematic = run(true);
  EXPECT_EQ(simulated.kinematic_steps, 0);
  // Most of a grasp and place is near the item or carrying it, but a third of it is not.
  EXPECT_GT(kinematic.kinematic_steps, kinematic.simulated_steps / 2);
  EXPECT_EQ(kinematic.in_area, std::vector<int>{1});
  EXPECT_EQ(simulated.in_area, std::vector<int>{1});
  EXPECT_LT((kinematic.p_item - simulated.p_item).norm(), 0.02);
  EXPECT_LT((kinematic.p_tool - simulated.p_tool).norm(), 0.002);
  EXPECT_NEAR(kinematic.clock_s, simulated.clock_s, 0.25);
}

// timing.json's split of the physics steps: every simulated step is counted under the phase
// the arm was in, and a grasp and place spends some in each of its simulated phases.
TEST(SimulatedPr2, SimulatedStepsAreSplitByPhase) {
  auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  ASSERT_EQ(robot.place().status, ActionStatus::kDone);
  long sum = 0;
  for (const auto& [phase, steps] : robot.simulatedStepsByPhase()) sum += steps;
  EXPECT_EQ(sum, robot.simulatedSteps());
  for (const char* phase : {"descending to grasp", "closing the gripper on the target", "lifting the grasp",
                            "placing in the arrangement area", "releasing in a slot"}) {
    EXPECT_GT(robot.simulatedStepsByPhase().count(phase) ? robot.simulatedStepsByPhase().at(phase) : 0, 0) << phase;
  }
}

// While an item still moves, every step is simulated: an item frozen mid-fall or mid-slide
// would change the pile. An item dropped from rest starts with no speed, so speed alone is not
// enough. Once it is still, a move far from it is kinematic.
TEST(SimulatedPr2, AnItemInMotionIsSimulatedWhileTheArmMovesFarAway) {
  auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  ASSERT_EQ(robot.kinematics().dof(), 7);
  Eigen::VectorXd q_side(7);
  q_side << -1.2, -0.2, -1.5, -1.6, 0.0, -1.0, 0.0;  // the retract pose, 0.4 rad closer to the table
  Eigen::Isometry3d X_BM = scene->world().item(1).X_BM;
  X_BM.translation() += Eigen::Vector3d(0, 0.05, 0.5);  // released from rest half a metre up
  scene->world().setItemPose(1, X_BM);
  ASSERT_GT(robot.moveArmJoints(q_side).duration_s, 0.5);  // longer than the fall (0.32 s)
  EXPECT_LT(scene->world().item(1).X_BM.translation().z(), scene->world().tableTop() + 0.05);
  EXPECT_GT(robot.simulatedSteps(), 0.32 * 240);
  scene->world().step(480);  // let it come to rest
  robot.retract();
  EXPECT_GT(robot.kinematicSteps(), 0);
}

// The fingers open and close without physics steps too, where the arm could: beside the
// table with the pile at rest. A grasp far beyond the reach fails before the arm leaves the
// retract pose, so every step of it is the gripper's.
TEST(SimulatedPr2, TheGripperMovesKinematicallyWhereTheArmWould) {
  for (const bool kinematic : {true, false}) {
    auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
    scene->world().step(720);  // let the item come to rest
    ManipulationConfig config;
    config.kinematic_free_moves = kinematic;
    SimulatedPr2 robot(*scene, config, 1);
    GraspPlan far;
    far.grasp_B = Eigen::Vector3d(1.6, -0.2, 0.77);
    far.pregrasp_height_m = 0.1;
    far.unit_width_m = 0.03;
    const GraspReport report = robot.grasp(far);
    ASSERT_EQ(report.status, ActionStatus::kFailed);
    EXPECT_NEAR(report.fingertip_gap_m, 0.03 + config.grasp_opening_margin_m, 0.002) << "kinematic " << kinematic;
    if (kinematic) {
      EXPECT_EQ(robot.simulatedSteps(), 0);
      EXPECT_GT(robot.kinematicSteps(), std::lround(config.settle_time_s * 240));
    } else {
      EXPECT_GT(robot.simulatedSteps(), std::lround(config.settle_time_s * 240));
    }
  }
}

TEST(SimulatedPr2, PlacingBesideAnArrangedItemLeavesItInItsSlot) {
  // Two items placed one after the other into neighbouring slots, 8 cm apart: the second place
  // must not disturb the first item. With the fingers opened fully in one physics step the
  // neighbour is struck and thrown off the table. The first item is placed by the robot too,
  // so it lies in its slot as places leave items (a 10 x 6 cm box with its long side across the
  // row, not along it toward the fingers).
  for (std::uint64_t seed : {1, 2, 3}) {
    ScenarioSpec spec = singleItem("box_blocks");
    spec.items = {ItemCount{"box_blocks", 2}};
    auto scene = Scene::build(spec, seed, ItemLibrary::shipped());
    SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
    const std::vector<Eigen::Vector2d> slots = robot.arrangementSlots();
    Eigen::Isometry3d X_apart = scene->world().item(1).X_BM;  // item 2 apart, so grasps are clean
    X_apart.translation() += Eigen::Vector3d(0, 0.2, 0.002);
    scene->world().setItemPose(2, X_apart);
    scene->world().step(240);
    ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding) << "seed " << seed;
    const ActionReport first = robot.place();
    ASSERT_EQ(first.status, ActionStatus::kDone) << "seed " << seed << ": " << first.reason;
    scene->world().step(240);
    const Eigen::Vector3d p_before = scene->world().item(1).X_BM.translation();
    ASSERT_LT((p_before.head<2>() - slots[0]).norm(), 0.03) << "seed " << seed;
    ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 2)).holding) << "seed " << seed;
    const ActionReport report = robot.place();
    ASSERT_EQ(report.status, ActionStatus::kDone) << report.reason;
    scene->world().step(240);
    const Eigen::Vector3d p_after = scene->world().item(1).X_BM.translation();
    EXPECT_LT((p_after - p_before).head<2>().norm(), 0.01)
        << "seed " << seed << ": the neighbour moved from " << p_before.transpose() << " to " << p_after.transpose();
    EXPECT_EQ(itemsInArea(scene->world(), slots).size(), 2u) << "seed " << seed;
  }
}

TEST(SimulatedPr2, AUnitHeldNearOneEndIsPlacedWithItsCentroidOnTheSlot) {
  // A 10 cm box grasped 3 cm from its centre along its long side: placed by the hand's
  // position its centre lands 3 cm off the slot; placed by the plan's unit centroid, on it.
  for (bool with_centroid : {false, true}) {
    auto scene = Scene::build(singleItem("box_blocks"), 1, ItemLibrary::shipped());
    SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
    const ItemState s = scene->world().item(1);
    const ItemType& type = scene->world().itemType(1);
    int long_axis = -1;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(s.X_BM.linear().col(axis).z()) > 0.7) continue;
      if (long_axis < 0 || type.extents[axis] > type.extents[long_axis]) long_axis = axis;
    }
    ASSERT_GE(long_axis, 0);
    ASSERT_GT(type.extents[long_axis], 0.08) << "the test's premise: a long box";
    GraspPlan plan = truthGrasp(*scene, 1);
    plan.grasp_B += 0.03 * s.X_BM.linear().col(long_axis);
    if (with_centroid) plan.unit_centroid_B = s.X_BM.translation();
    ASSERT_TRUE(robot.grasp(plan).holding) << "with centroid " << with_centroid;
    const Eigen::Vector2d slot = robot.arrangementSlots().front();
    const ActionReport report = robot.place();
    ASSERT_EQ(report.status, ActionStatus::kDone) << report.reason;
    scene->world().step(240);
    const double off_slot_m = (scene->world().item(1).X_BM.translation().head<2>() - slot).norm();
    if (with_centroid) {
      EXPECT_LT(off_slot_m, 0.012);
    } else {
      EXPECT_GT(off_slot_m, 0.02) << "the test's premise: the hand's offset shows";
    }
  }
}

TEST(SimulatedPr2, AnItemSetDownOnSomethingInItsSlotIsPlacedInTheNextSlotInstead) {
  // A 7 cm can stands in the first slot. The box's descent there is stopped by the can's top,
  // far above the height the box was picked from; released there it would fall off the can.
  ScenarioSpec spec = singleItem("box_checker");
  spec.items = {ItemCount{"box_checker", 1}, ItemCount{"can_checker", 1}};
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  World& world = scene->world();
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  const std::vector<Eigen::Vector2d> slots = robot.arrangementSlots();
  Eigen::Isometry3d X_can = Eigen::Isometry3d::Identity();
  X_can.translation() << slots[0].x(), slots[0].y(), world.tableTop() + 0.5 * world.itemType(2).extents.z() + 0.002;
  world.setItemPose(2, X_can);
  world.step(480);
  ASSERT_LT((world.item(2).X_BM.translation().head<2>() - slots[0]).norm(), 0.005) << "the test's premise";
  const double box_rest_z = world.item(1).X_BM.translation().z();
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  const ActionReport report = robot.place();
  ASSERT_EQ(report.status, ActionStatus::kDone) << report.reason;
  world.step(240);
  const Eigen::Vector3d box = world.item(1).X_BM.translation();
  EXPECT_NEAR(box.z(), box_rest_z, 0.005) << "the box lies on the table, not on the can";
  EXPECT_LT((box.head<2>() - slots[1]).norm(), 0.03) << "in the second slot: " << box.transpose();
  EXPECT_LT((world.item(2).X_BM.translation().head<2>() - slots[0]).norm(), 0.01) << "the can stays in its slot";
}

TEST(SimulatedPr2, ASlotLeftAfterAHighSetDownIsTriedAgainOnceTheOthersAreUsed) {
  // Two slots. A can stands in the first, so the box goes to the second; then the can is
  // taken out of its slot and grasped itself. With the second slot used, the first, set aside
  // after the high set-down, is tried again and is free: the can is placed there, not beside
  // the table.
  ScenarioSpec spec = singleItem("box_checker");
  spec.items = {ItemCount{"box_checker", 1}, ItemCount{"can_checker", 1}};
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  World& world = scene->world();
  ManipulationConfig two_slots;
  two_slots.arrangement_columns = 2;
  two_slots.arrangement_rows = 1;
  SimulatedPr2 robot(*scene, two_slots, 1);
  const std::vector<Eigen::Vector2d> slots = robot.arrangementSlots();
  ASSERT_EQ(slots.size(), 2u);
  const Eigen::Isometry3d X_can_on_pile = world.item(2).X_BM;
  Eigen::Isometry3d X_can = Eigen::Isometry3d::Identity();
  X_can.translation() << slots[0].x(), slots[0].y(), world.tableTop() + 0.5 * world.itemType(2).extents.z() + 0.002;
  world.setItemPose(2, X_can);
  world.step(480);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  ASSERT_EQ(robot.place().status, ActionStatus::kDone);
  EXPECT_EQ(robot.nextSlot(), 0) << "the first slot, set aside";

  world.setItemPose(2, X_can_on_pile);
  world.step(480);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 2)).holding);
  const PlaceReport placed = robot.place();
  EXPECT_EQ(placed.status, ActionStatus::kDone) << placed.reason;
  EXPECT_TRUE(placed.delivered);
  EXPECT_EQ(robot.nextSlot(), -1);
  world.step(240);
  EXPECT_LT((world.item(2).X_BM.translation().head<2>() - slots[0]).norm(), 0.03)
      << world.item(2).X_BM.translation().transpose();
  EXPECT_TRUE(lostItems(world, scene->spec()).empty());
}

TEST(SimulatedPr2, PlaceWithNoReachableSlotNeverReleasesOverTheTable) {
  // The arrangement area beyond the arm's reach: place must fail, and the item must not
  // fall back onto the table (where it would be seen and counted again).
  auto scene = Scene::build(singleItem("box_checker"), 2, ItemLibrary::shipped());
  ManipulationConfig config;
  config.arrangement_origin_B = Eigen::Vector2d(1.6, -1.2);
  SimulatedPr2 robot(*scene, config, 1);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  const ActionReport report = robot.place();
  EXPECT_EQ(report.status, ActionStatus::kFailed);
  EXPECT_NE(report.reason.find("released beside the table"), std::string::npos) << report.reason;
  scene->world().step(480);
  const Eigen::Vector3d p = scene->world().item(1).X_BM.translation();
  const TableSpec& table = scene->world().table();
  const bool over_table = ((p.head<2>() - table.centre).cwiseAbs().array() <= 0.5 * table.size.array()).all();
  EXPECT_FALSE(over_table && p.z() > table.height) << "item at " << p.transpose();
}

// Far out over the table the arm cannot rise to the transfer height where it grasped. Taking the
// item off beside the table must not drag it level through what lies between: a finger can then
// press an item into the table (a blow-up). A 14 cm tower of boxes stands on the way to the near
// edge, above the held can's bottom (11.5 cm at the height reached here). Level, the can knocks
// it over (its items move by centimetres).
TEST(SimulatedPr2, AnItemTakenOffFromFarOutRisesOverWhatLiesOnTheWay) {
  auto scene = Scene::build(singleItem("can_checker"), 2, ItemLibrary::shipped());
  World& world = scene->world();
  ItemLibrary& library = ItemLibrary::shipped();
  auto at = [](double x, double y, double z) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, y, z);
    return X;
  };
  world.setItemPose(1, at(0.75, -0.04, 0.785));  // the can, standing far out
  const Eigen::Vector2d edge(0.75 - 0.4 - 0.12, ManipulationConfig{}.staging_B.y());
  const Eigen::Vector2d p_tower = Eigen::Vector2d(0.75, -0.04) + 0.35 * (edge - Eigen::Vector2d(0.75, -0.04));
  const std::vector<int> tower = {world.addItem(library.get("box_blocks"), at(p_tower.x(), p_tower.y(), 0.771)),
                                  world.addItem(library.get("box_blocks"), at(p_tower.x(), p_tower.y(), 0.812)),
                                  world.addItem(library.get("box_blocks"), at(p_tower.x(), p_tower.y(), 0.853)),
                                  world.addItem(library.get("box_flat"), at(p_tower.x(), p_tower.y(), 0.884))};
  world.step(480);
  std::vector<Eigen::Vector3d> p_tower_items;
  for (int id : tower) p_tower_items.push_back(world.item(id).X_BM.translation());
  ASSERT_GT(p_tower_items.back().z(), 0.875);  // the tower stands, its top 14 cm above the table

  ManipulationConfig config;
  config.arrangement_origin_B = Eigen::Vector2d(1.6, -1.2);  // no slot in reach: take it off
  config.transfer_height_m = 0.30;                           // out of reach here; 0.225 too, 0.15 not
  SimulatedPr2 robot(*scene, config, 1);
  ASSERT_TRUE(robot.grasp(truthGrasp(*scene, 1)).holding);
  const ActionReport report = robot.place();
  EXPECT_NE(report.reason.find("released beside the table"), std::string::npos) << report.reason;
  world.step(240);
  for (std::size_t i = 0; i < tower.size(); ++i)
    EXPECT_LT((world.item(tower[i]).X_BM.translation() - p_tower_items[i]).norm(), 0.005) << "tower item " << i;
}

TEST(SimulatedPr2, PushDescentThatTouchesTheTargetBacksOffAndPushes) {
  // A start 5 mm behind the box's near face: the 2 cm deep fingers land on the box, so
  // the first descent touches it; a retry further back must still push the box.
  auto scene = Scene::build(singleItem("box_checker"), 4, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  const ItemState before = scene->world().item(1);
  const ItemType& type = scene->world().itemType(1);
  const Eigen::Vector3d d(1, 0, 0);
  // Half the box's extent along x in the base frame, from its rotated extents.
  const Eigen::Vector3d half = 0.5 * type.extents;
  const Eigen::Matrix3d R = before.X_BM.linear();
  const double half_x = std::abs(R(0, 0)) * half.x() + std::abs(R(0, 1)) * half.y() + std::abs(R(0, 2)) * half.z();
  PushPlan plan;
  plan.direction_B = d;
  plan.start_B = before.X_BM.translation() - (half_x + 0.005) * d;
  plan.start_B.z() = 0.75 + 0.02;
  plan.approach_m = 0.005;
  plan.length_m = 0.03;
  const ActionReport report = robot.push(plan);
  EXPECT_EQ(report.status, ActionStatus::kDone) << report.reason;
  const Eigen::Vector3d moved = scene->world().item(1).X_BM.translation() - before.X_BM.translation();
  EXPECT_GT(moved.x(), 0.01) << "moved " << moved.transpose();

  // Without retries the same push stops at the first touch.
  auto again = Scene::build(singleItem("box_checker"), 4, ItemLibrary::shipped());
  ManipulationConfig no_retry;
  no_retry.push_descent_retries = 0;
  SimulatedPr2 robot_no_retry(*again, no_retry, 1);
  const ActionReport refused = robot_no_retry.push(plan);
  EXPECT_EQ(refused.status, ActionStatus::kFailed);
  EXPECT_NE(refused.reason.find("touches item 1"), std::string::npos) << refused.reason;
}

TEST(SimulatedPr2, RetractedArmLeavesThePileRegionClear) {
  auto scene = Scene::build(singleItem("box_checker"), 3, ItemLibrary::shipped());
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  robot.grasp(truthGrasp(*scene, 1));  // ends retracted (or holding above the table)
  robot.place();
  SceneCamera camera(*scene, 0xFFFF);  // robot pixels labelled 0xFFFF
  const Frame frame = camera.captureIdeal();
  // Pile region: pixels whose back-projected table point lies within 0.25 m of the pile centre.
  int robot_pixels = 0;
  for (int v = 0; v < frame.intrinsics.height; ++v) {
    for (int u = 0; u < frame.intrinsics.width; ++u) {
      if (frame.labels.at<std::uint16_t>(v, u) != 0xFFFF) continue;
      const Eigen::Vector3d ray = frame.X_BC.linear() * backProject(frame.intrinsics, u, v, 1.0);
      const double s = (0.75 - frame.X_BC.translation().z()) / ray.z();
      const Eigen::Vector3d hit = frame.X_BC.translation() + s * ray;
      if (s > 0 && (hit.head<2>() - scene->spec().pile.centre).norm() < 0.25) ++robot_pixels;
    }
  }
  EXPECT_EQ(robot_pixels, 0);
}

TEST(Oracle, ReportsTwoItemsForAUnitOfTwoTouchingItems) {
  ScenarioSpec spec = singleItem("box_checker");
  spec.items = {ItemCount{"box_checker", 2}};
  spec.pile.spread = 0.0;
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  // Place the two boxes side by side, touching.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0.6, -0.12, 0.765;
  scene->world().setItemPose(1, X);
  X.translation().y() += 0.0405;
  scene->world().setItemPose(2, X);
  scene->world().step(120);
  SceneCamera camera(*scene);
  const Frame frame = camera.captureIdeal();
  std::vector<int> all_pixels;
  for (int i = 0; i < frame.intrinsics.width * frame.intrinsics.height; ++i) all_pixels.push_back(i);
  EXPECT_EQ(itemsInPixels(frame.labels, all_pixels), (std::vector<int>{1, 2}));
}

}  // namespace
}  // namespace singulate::sim
