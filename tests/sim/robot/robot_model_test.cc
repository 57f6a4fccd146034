#include "sim/robot/robot_model.h"

#include <gtest/gtest.h>

#include <numbers>

#include "common/error.h"
#include "common/paths.h"

namespace singulate::sim {
namespace {

constexpr double kPi = std::numbers::pi;
// Tolerance: the poses are exact compositions of published offsets; 1e-9 m is far above round-off.
constexpr double kTol = 1e-9;

const RobotModel& pr2() {
  static const RobotModel model = RobotModel::fromFile(dataPath("assets/pr2/pr2.urdf"));
  return model;
}

TEST(RobotModel, Pr2HasTheExpectedLinksAndJoints) {
  EXPECT_EQ(pr2().name(), "pr2");
  EXPECT_EQ(pr2().links().size(), 37u);
  EXPECT_EQ(pr2().joints().size(), 36u);
  // torso + 2 x (7 arm joints + 2 fingers) + head pan and tilt
  EXPECT_EQ(pr2().movableJointCount(), 21);
  EXPECT_EQ(pr2().links()[static_cast<std::size_t>(pr2().rootLink())].name, "base_footprint");
}

TEST(RobotModel, TheShoulderPanMovesTheWholeRightArmAndNothingElse) {
  const std::set<std::string> moved = pr2().linksMovedBy("r_shoulder_pan_joint");
  for (const char* link : {"r_shoulder_pan_link", "r_forearm_link", "r_gripper_palm_link", "r_gripper_l_finger_link",
                           "r_gripper_r_finger_link", "r_gripper_tool_frame"}) {
    EXPECT_EQ(moved.count(link), 1u) << link;
  }
  for (const char* link : {"base_footprint", "base_link", "torso_lift_link", "l_shoulder_pan_link", "head_pan_link"}) {
    EXPECT_EQ(moved.count(link), 0u) << link;
  }
  EXPECT_THROW(pr2().linksMovedBy("no_such_joint"), std::out_of_range);
}

TEST(RobotModel, JointLimitsAreLoaded) {
  const auto& elbow = pr2().joints()[static_cast<std::size_t>(pr2().jointIndex("r_elbow_flex_joint"))];
  EXPECT_EQ(elbow.type, JointSpec::Type::kRevolute);
  EXPECT_DOUBLE_EQ(elbow.lower, -2.3213);
  EXPECT_DOUBLE_EQ(elbow.upper, 0.0);
  EXPECT_DOUBLE_EQ(elbow.effort, 30.0);
  EXPECT_DOUBLE_EQ(elbow.velocity, 3.3);
  const auto& torso = pr2().joints()[static_cast<std::size_t>(pr2().jointIndex("torso_lift_joint"))];
  EXPECT_EQ(torso.type, JointSpec::Type::kPrismatic);
  EXPECT_DOUBLE_EQ(torso.upper, 0.33);
  const auto& roll = pr2().joints()[static_cast<std::size_t>(pr2().jointIndex("l_upper_arm_roll_joint"))];
  EXPECT_DOUBLE_EQ(roll.lower, -0.8);
  EXPECT_DOUBLE_EQ(roll.upper, 3.9);
  const auto& wrist = pr2().joints()[static_cast<std::size_t>(pr2().jointIndex("r_wrist_roll_joint"))];
  EXPECT_EQ(wrist.type, JointSpec::Type::kContinuous);
  const auto& finger = pr2().joints()[static_cast<std::size_t>(pr2().jointIndex("r_gripper_l_finger_joint"))];
  EXPECT_DOUBLE_EQ(finger.upper, 0.045);
}

// Hand-computed from the published offsets: torso at (-0.05, 0, 0.051 + 0.739675 + lift), shoulder
// pan 0.188 to the right, then 0.1 + 0.4 + 0.321 + 0.18 = 1.001 m from the pan axis to the tool frame.
TEST(RobotModel, RightArmForwardKinematicsMatchesHandComputedPoses) {
  const double lift = 0.2, z_shoulder = 0.051 + 0.739675 + lift;
  {
    const auto X = pr2().linkPose("r_gripper_tool_frame", {{"torso_lift_joint", lift}});
    EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.951, -0.188, z_shoulder)).norm(), 0, kTol);
    EXPECT_NEAR((X.linear() - Eigen::Matrix3d::Identity()).norm(), 0, kTol);
  }
  {  // shoulder lift +90 deg: the arm points straight down
    const auto X = pr2().linkPose("r_gripper_tool_frame", {{"torso_lift_joint", lift}, {"r_shoulder_lift_joint", kPi / 2}});
    EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.05, -0.188, z_shoulder - 0.901)).norm(), 0, kTol);
  }
  {  // shoulder pan +90 deg: the arm points to the robot's left (+y)
    const auto X = pr2().linkPose("r_gripper_tool_frame", {{"torso_lift_joint", lift}, {"r_shoulder_pan_joint", kPi / 2}});
    EXPECT_NEAR((X.translation() - Eigen::Vector3d(-0.05, -0.188 + 1.001, z_shoulder)).norm(), 0, kTol);
  }
  {  // elbow flex -90 deg: the forearm points up from the elbow at x = 0.45
    const auto X = pr2().linkPose("r_gripper_tool_frame", {{"torso_lift_joint", lift}, {"r_elbow_flex_joint", -kPi / 2}});
    EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.45, -0.188, z_shoulder + 0.501)).norm(), 0, kTol);
  }
}

TEST(RobotModel, KinectOpticalFrameLooksAlongTheHeadAxis) {
  // Optical z (forward) must be the head's x axis, optical x its -y (right), optical y its -z (down).
  const auto X = pr2().linkPose("head_mount_kinect_rgb_optical_frame", {});
  EXPECT_NEAR((X.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-6);
  EXPECT_NEAR((X.linear().col(0) + Eigen::Vector3d::UnitY()).norm(), 0, 1e-6);
  EXPECT_NEAR((X.linear().col(1) + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-6);
}

TEST(RobotModel, MalformedUrdfIsAnInputErrorNamingTheSource) {
  try {
    RobotModel::fromString("<robot name='x'><link name='a'/><joint name='j' type='revolute'></joint></robot>", "bad.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.urdf"), std::string::npos);
  }
  EXPECT_THROW(RobotModel::fromString("not xml at all", "junk.urdf"), InputError);
  EXPECT_THROW(RobotModel::fromFile("/nonexistent/robot.urdf"), InputError);
}

TEST(RobotModel, BadGeometryNamesTheLink) {
  const std::string urdf = R"(<robot name="r">
    <link name="base"><collision><geometry><mesh filename="missing.obj"/></geometry></collision></link>
  </robot>)";
  try {
    RobotModel::fromString(urdf, "mesh.urdf", "/tmp");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'base'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("missing.obj"), std::string::npos);
  }
}

// The message fromString refuses `urdf` with, or "" when it loads.
std::string urdfError(const std::string& urdf) {
  try {
    RobotModel::fromString(urdf, "r.urdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, NonFiniteBoxesAndUnboundedLimitsAreRejected) {
  const std::string box = R"(<robot name="r"><link name="a"><collision><geometry><box size="nan 0.1 0.1"/>
    </geometry></collision></link></robot>)";
  EXPECT_NE(urdfError(box).find("r.urdf"), std::string::npos);
  auto joint = [](const std::string& limit) {
    return R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>)" +
           limit + "</joint></robot>";
  };
  EXPECT_EQ(urdfError(joint(R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)")), "");
  // A joint move lasts |dq| / velocity: a velocity near 0 would take forever to simulate.
  EXPECT_NE(urdfError(joint(R"(<limit lower="-1" upper="1" effort="1" velocity="1e-300"/>)"))
                .find("velocity in [0.001, 100]"),
            std::string::npos);
  EXPECT_NE(urdfError(joint(R"(<limit lower="-1e300" upper="1" effort="1" velocity="1"/>)")).find("limits must be in"),
            std::string::npos);
  EXPECT_NE(urdfError(joint(R"(<limit lower="-1" upper="1" effort="1" velocity="1"/><dynamics damping="1e300"/>)"))
                .find("damping must be in [0, 1000]"),
            std::string::npos);
}

TEST(RobotModel, NegativeMassAndInvertedLimitsAreRejected) {
  const std::string mass = R"(<robot name="r"><link name="a"><inertial><mass value="-1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)";
  EXPECT_THROW(RobotModel::fromString(mass, "mass.urdf"), InputError);
  const std::string limits = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>)";
  try {
    RobotModel::fromString(limits, "limits.urdf");
    FAIL();
  } catch (const InputError& e) {
    // urdfdom may reject it itself; either way the file is named.
    EXPECT_NE(std::string(e.what()).find("limits.urdf"), std::string::npos);
  }
}

}  // namespace
}  // namespace singulate::sim
