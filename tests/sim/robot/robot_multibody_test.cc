#include "sim/robot/robot_multibody.h"

#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "common/paths.h"
#include "common/random.h"
#include "sim/world/world.h"

namespace singulate::sim {
namespace {

const RobotModel& pr2() {
  static const RobotModel model = RobotModel::fromFile(dataPath("assets/pr2/pr2.urdf"));
  return model;
}

std::map<std::string, double> randomConfiguration(const RobotModel& model, RandomGenerator& rng) {
  std::map<std::string, double> q;
  for (const auto& j : model.joints()) {
    if (!j.movable()) continue;
    q[j.name] = j.hasLimits() ? rng.uniform(j.lower, j.upper) : rng.uniform(-3.0, 3.0);
  }
  return q;
}

TEST(RobotMultibody, LinkPosesMatchTheUrdfForwardKinematics) {
  World world(PhysicsConfig{}, TableSpec{});
  RobotMultibody& robot = world.addRobot(pr2(), "pr2.urdf", {});
  RandomGenerator rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const auto q = randomConfiguration(pr2(), rng);
    robot.resetJoints(q);
    const auto expected = pr2().forwardKinematics(q);
    const auto actual = robot.linkPoses();
    for (std::size_t l = 0; l < expected.size(); ++l) {
      // Observed residual ~1e-15 (double-precision Bullet); 1e-9 leaves room for other builds.
      EXPECT_NEAR((expected[l].translation() - actual[l].translation()).norm(), 0, 1e-9) << pr2().links()[l].name;
      EXPECT_NEAR((expected[l].linear() - actual[l].linear()).norm(), 0, 1e-9) << pr2().links()[l].name;
    }
    for (const auto& [name, value] : q) EXPECT_NEAR(robot.jointPosition(name), value, 1e-12) << name;
  }
}

// An item that fell off the table's near edge onto the base touches the robot, but must not stop
// the arm's guarded descents: a guarded arm move watches the arm only.
TEST(RobotMultibody, AnItemLyingOnTheBaseTouchesTheRobotButNotTheArm) {
  World world(PhysicsConfig{}, TableSpec{});
  world.addRobot(pr2(), "pr2.urdf", {});
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
  X_BM.translation() = Eigen::Vector3d(0.22, 0.0, 0.33);  // above the base's top (0.281 m), clear of the torso
  world.addItem(ItemLibrary::shipped().get("box_checker"), X_BM);
  world.step(240);
  EXPECT_EQ(world.robotContactDescription(), "base_footprint touches item 1 (box_checker)");
  const std::set<std::string> arm = pr2().linksMovedBy("r_shoulder_pan_joint");
  EXPECT_FALSE(world.robotInContact(0.0, arm));
  EXPECT_EQ(world.robotContactDescription(0.0, arm), "");
}

// The test behind kinematic free moves: an item beside the gripper is not clear of the arm,
// the same item half a metre away is, the table counts as an obstacle, and links the query
// does not name are ignored.
TEST(RobotMultibody, ArmLinksAreClearOnlyBeyondTheClearance) {
  World world(PhysicsConfig{}, TableSpec{});
  // Torso up and the upper arm raised: the hand is well above the table top (0.75 m).
  RobotMultibody& robot = world.addRobot(pr2(), "pr2.urdf", {{"torso_lift_joint", 0.3}, {"r_shoulder_lift_joint", -0.5}});
  const std::set<std::string> arm = pr2().linksMovedBy("r_shoulder_pan_joint");
  const Eigen::Vector3d p_finger = robot.linkPose("r_gripper_l_finger_link").translation();
  ASSERT_GT(p_finger.z(), 1.0);
  EXPECT_TRUE(world.linksClear(arm, 0.02));  // no items: only the table, far below
  EXPECT_FALSE(world.linksClear(arm, p_finger.z() - 0.75));  // the clearance reaches the table top
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
  X_BM.translation() = p_finger + Eigen::Vector3d(0.5, 0, 0);
  const int id = world.addItem(ItemLibrary::shipped().get("box_checker"), X_BM);
  EXPECT_TRUE(world.linksClear(arm, 0.02));
  EXPECT_FALSE(world.linksClear(arm, 0.6));  // the clearance grows the boxes
  X_BM.translation() = p_finger + Eigen::Vector3d(0, 0, 0.03);
  world.setItemPose(id, X_BM);
  EXPECT_FALSE(world.linksClear(arm, 0.02));
  EXPECT_TRUE(world.linksClear({"l_gripper_l_finger_link"}, 0.02));  // the left hand is far away
}

// Clearance is measured between the shapes, not their world-aligned boxes: an item turned
// 45 deg about z, 3 cm beyond the arm along the diagonal, is clear at 2 cm although its box
// comes within 2 cm of the arm's boxes (the box test kept every rise from the pile simulated
// for its first ~5 cm).
TEST(RobotMultibody, ArmLinksAreClearByTheDistanceBetweenShapesNotBoxes) {
  World world(PhysicsConfig{}, TableSpec{});
  RobotMultibody& robot = world.addRobot(pr2(), "pr2.urdf", {{"torso_lift_joint", 0.3}, {"r_shoulder_lift_joint", -0.5}});
  const std::set<std::string> arm = pr2().linksMovedBy("r_shoulder_pan_joint");
  std::vector<Eigen::AlignedBox3d> link_boxes;
  for (const btCollisionObject* collider : robot.colliders()) {
    if (!arm.count(robot.linkNameOf(collider))) continue;
    btVector3 lo, hi;
    collider->getCollisionShape()->getAabb(collider->getWorldTransform(), lo, hi);
    link_boxes.emplace_back(Eigen::Vector3d(lo.x(), lo.y(), lo.z()), Eigen::Vector3d(hi.x(), hi.y(), hi.z()));
  }
  // The arm's box corner furthest along the diagonal u; the item's -x face (box_checker:
  // 6 x 4 x 3 cm) faces it 3 cm further along u, so every arm point is >= 3 cm from the item.
  const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0).normalized();
  Eigen::Vector3d corner = Eigen::Vector3d::Constant(-1e9);
  for (const Eigen::AlignedBox3d& box : link_boxes) {
    const Eigen::Vector3d c(box.max().x(), box.max().y(), box.center().z());
    if (u.dot(c) > u.dot(corner)) corner = c;
  }
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
  X_BM.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_BM.translation() = corner + (0.03 + 0.03) * u;
  world.addItem(ItemLibrary::shipped().get("box_checker"), X_BM);
  // Its world box reaches (3 + 2) / sqrt(2) cm along x and y: 1 cm from that arm box.
  const Eigen::Vector3d half(0.05 / std::sqrt(2.0), 0.05 / std::sqrt(2.0), 0.015);
  const Eigen::AlignedBox3d item_box(X_BM.translation() - half, X_BM.translation() + half);
  double box_gap = 1e9;
  for (const Eigen::AlignedBox3d& box : link_boxes) box_gap = std::min(box_gap, box.exteriorDistance(item_box));
  ASSERT_LT(box_gap, 0.015);
  EXPECT_TRUE(world.linksClear(arm, 0.02));
  EXPECT_FALSE(world.linksClear(arm, 0.2));
}

TEST(RobotMultibody, MotorsHoldThePoseUnderGravity) {
  World world(PhysicsConfig{}, TableSpec{});
  const std::map<std::string, double> q = {{"torso_lift_joint", 0.2},
                                           {"r_shoulder_lift_joint", 0.3},
                                           {"r_elbow_flex_joint", -1.0},
                                           {"head_tilt_joint", 1.0}};
  RobotMultibody& robot = world.addRobot(pr2(), "pr2.urdf", q);
  world.step(240);
  for (const auto& [name, value] : q) EXPECT_NEAR(robot.jointPosition(name), value, 0.01) << name;
}

TEST(RobotMultibody, MotorsTrackNewTargets) {
  World world(PhysicsConfig{}, TableSpec{});
  RobotMultibody& robot = world.addRobot(pr2(), "pr2.urdf", {{"r_elbow_flex_joint", -0.5}});
  robot.setJointTargets({{"r_elbow_flex_joint", -1.2}, {"r_gripper_l_finger_joint", 0.04}});
  world.step(480);
  EXPECT_NEAR(robot.jointPosition("r_elbow_flex_joint"), -1.2, 0.01);
  EXPECT_NEAR(robot.jointPosition("r_gripper_l_finger_joint"), 0.04, 0.002);
}

TEST(RobotMultibody, JointLimitsHoldAgainstTheMotor) {
  World world(PhysicsConfig{}, TableSpec{});
  RobotMultibody& robot = world.addRobot(pr2(), "pr2.urdf", {});
  robot.setJointTargets({{"r_elbow_flex_joint", 1.0}});  // upper limit is 0
  world.step(480);
  EXPECT_LT(robot.jointPosition("r_elbow_flex_joint"), 0.02);
}

TEST(RobotMultibody, MovingLinkWithoutMassIsAnInputError) {
  const std::string urdf = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const RobotModel model = RobotModel::fromString(urdf, "massless.urdf");
  World world(PhysicsConfig{}, TableSpec{});
  try {
    world.addRobot(model, "massless.urdf", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'b'"), std::string::npos);
  }
}

}  // namespace
}  // namespace singulate::sim
