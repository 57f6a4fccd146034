#include "sim/robot/arm_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/paths.h"
#include "sim/pr2/simulated_pr2.h"

namespace singulate::sim {
namespace {

// One box on the table: a scene for the arm's torso pose.
std::unique_ptr<Scene> oneBoxScene() {
  return Scene::build(loadScenario(dataPath("scenarios/single_item.yaml")), 1, ItemLibrary::shipped());
}

ArmKinematics pr2RightArm() {
  static const RobotModel model = RobotModel::fromFile(dataPath("assets/pr2/pr2.urdf"));
  return ArmKinematics(model, kPr2ArmBaseLink, kPr2ToolLink);
}

TEST(ArmKinematics, ReachesTopDownPosesOverThePileAndFailsCleanlyBeyond) {
  auto scene = oneBoxScene();
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  const Eigen::Isometry3d X_BT = scene->world().robot()->linkPose("torso_lift_link");
  int reached = 0, total = 0;
  // The pile region of the shipped scenarios (top-down reach ends about 0.8 m from the shoulder).
  for (double x = 0.45; x <= 0.71; x += 0.05) {
    for (double y = -0.35; y <= 0.051; y += 0.05) {
      for (double h : {0.02, 0.1}) {
        Eigen::Isometry3d X_B = Eigen::Isometry3d::Identity();
        X_B.linear() = SimulatedPr2::topDownRotation(0.3);
        X_B.translation() << x, y, 0.75 + h;
        const IkResult ik = robot.kinematics().inverse(X_BT.inverse() * X_B, Eigen::VectorXd::Zero(7));
        ++total;
        EXPECT_TRUE(ik.ok) << x << ", " << y << ", " << h << ": " << ik.reason;
        if (ik.ok) {
          ++reached;
          const Eigen::Isometry3d X = X_BT * robot.kinematics().forward(ik.q);
          EXPECT_LT((X.translation() - X_B.translation()).norm(), 1e-3);
          EXPECT_TRUE((ik.q.array() >= robot.kinematics().lowerLimits().array() - 1e-9).all());
          EXPECT_TRUE((ik.q.array() <= robot.kinematics().upperLimits().array() + 1e-9).all());
        }
      }
    }
  }
  EXPECT_EQ(reached, total);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 1.6, 0, 0.8;
  const IkResult ik = robot.kinematics().inverse(X_BT.inverse() * far, Eigen::VectorXd::Zero(7));
  EXPECT_FALSE(ik.ok);
  EXPECT_NE(ik.reason.find("unreachable"), std::string::npos);
}

TEST(ArmKinematics, ContinuousJointsTakeTheTurnNearestTheSeed) {
  // Forearm and wrist roll have no limits: a solution a full turn from the seed is the same
  // pose, but following it spins the joint 2 pi between two waypoints 4 mm apart.
  auto scene = oneBoxScene();
  SimulatedPr2 robot(*scene, ManipulationConfig{}, 1);
  const ArmKinematics& arm = robot.kinematics();
  const Eigen::Isometry3d X_BT = scene->world().robot()->linkPose("torso_lift_link");
  std::vector<int> continuous;
  for (int i = 0; i < arm.dof(); ++i) {
    if (arm.upperLimits()[i] - arm.lowerLimits()[i] > 2 * M_PI + 1e-6) continuous.push_back(i);
  }
  ASSERT_EQ(continuous.size(), 2u) << "PR2: forearm roll and wrist roll";
  int solved = 0;
  for (double x = 0.45; x <= 0.71; x += 0.13) {
    for (double seed_roll : {-4.0, -1.0, 2.0, 5.0}) {
      Eigen::Isometry3d X_B = Eigen::Isometry3d::Identity();
      X_B.linear() = SimulatedPr2::topDownRotation(0.7);
      X_B.translation() << x, -0.1, 0.80;
      Eigen::VectorXd seed = Eigen::VectorXd::Zero(arm.dof());
      for (int i : continuous) seed[i] = seed_roll;
      const IkResult ik = arm.inverse(X_BT.inverse() * X_B, seed);
      if (!ik.ok) continue;
      ++solved;
      for (int i : continuous) EXPECT_LE(std::abs(ik.q[i] - seed[i]), M_PI + 1e-9) << "joint " << i << " x " << x;
    }
  }
  EXPECT_GE(solved, 6);
}

TEST(ArmKinematics, WaypointsAlongTheShoulderLiftLimitConvergeInAFewIterations) {
  // A 36 cm move recorded in a paper_b episode (torso frame), along which the shoulder lift sits
  // on its lower limit. Clamping the Newton step there (KDL's NR_JL) converges linearly: 0.4-3 ms
  // a waypoint instead of ~30 µs. Holding the joint and solving for the others takes a few steps.
  const ArmKinematics arm = pr2RightArm();
  Eigen::Isometry3d X_start = Eigen::Isometry3d::Identity();
  X_start.matrix().topRows<3>() << 0.000116, 0.128187, -0.991750, 0.716767,  //
      0.000027, -0.991750, -0.128187, -0.097235,                            //
      -1.000000, -0.000012, -0.000118, -0.040805;
  const Eigen::Vector3d p_end(0.500469, -0.383261, -0.040805);
  Eigen::VectorXd q(arm.dof());
  q << -0.130111, -0.522371, -2.336285, -0.936616, -0.689649, -1.381458, 0.374146;
  const int n = 91;  // 4 mm waypoints
  int on_limit = 0;
  for (int k = 1; k <= n; ++k) {
    Eigen::Isometry3d X = X_start;
    X.translation() += (static_cast<double>(k) / n) * (p_end - X_start.translation());
    const IkResult ik = arm.inverse(X, q);
    ASSERT_TRUE(ik.ok) << "waypoint " << k << ": " << ik.reason;
    EXPECT_LE(ik.iterations, 10) << "waypoint " << k;
    EXPECT_EQ(ik.fallbacks, 0) << "waypoint " << k << ": KDL's NR_JL was needed";
    EXPECT_LT(ik.position_error_m, 1e-5) << "waypoint " << k;
    EXPECT_TRUE((ik.q.array() >= arm.lowerLimits().array()).all() && (ik.q.array() <= arm.upperLimits().array()).all());
    on_limit += ik.q[1] == arm.lowerLimits()[1];
    q = ik.q;
  }
  EXPECT_GE(on_limit, 10) << "the move should run along the shoulder lift's limit";
}

TEST(ArmKinematics, AContinuousJointTurnsPastItsRangeInsteadOfStickingAtIt) {
  // The wrist roll has no limits; the solver's +-2 pi range for it is ours. A seed just below
  // +2 pi that must turn further wraps round by one turn and converges from that seed.
  const ArmKinematics arm = pr2RightArm();
  const int wrist_roll = arm.dof() - 1;
  ASSERT_GT(arm.upperLimits()[wrist_roll] - arm.lowerLimits()[wrist_roll], 2 * M_PI + 1e-6);
  Eigen::Isometry3d X_over = Eigen::Isometry3d::Identity();
  X_over.linear() = topDownToolRotation(0.3);
  X_over.translation() << 0.55, -0.15, 0.05;
  const IkResult over = arm.inverse(X_over, Eigen::VectorXd::Zero(arm.dof()));
  ASSERT_TRUE(over.ok) << over.reason;
  Eigen::VectorXd seed = over.q, goal = over.q;
  seed[wrist_roll] = 2 * M_PI - 0.05;
  goal[wrist_roll] = 0.15;  // the same pose as 2 pi + 0.15
  const IkResult ik = arm.inverse(arm.forward(goal), seed);
  ASSERT_TRUE(ik.ok) << ik.reason;
  EXPECT_LE(ik.iterations, 10) << "solved from the caller's seed, not a fallback seed";
  EXPECT_EQ(ik.fallbacks, 0);
  EXPECT_NEAR(ik.q[wrist_roll], 0.15, 0.02);  // the redundant arm shares the turn a little
  EXPECT_LT((arm.forward(ik.q).translation() - X_over.translation()).norm(), 1e-5);
}

TEST(ArmKinematics, APoseJustOutOfReachIsRejectedOnceEverySolveStalls) {
  // 1 cm beyond the reach (0.80 m out solves from the same seed). Every seed is tried both ways,
  // but each solve stops once its error stalls, instead of running to its iteration limit: 2400
  // iterations and ~28 ms per rejected pose before, most of the push planner's reach checks.
  const ArmKinematics arm = pr2RightArm();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = topDownToolRotation(0.0);
  X.translation() << 0.80, -0.2, -0.05;
  ASSERT_TRUE(arm.inverse(X, Eigen::VectorXd::Zero(arm.dof())).ok);
  X.translation().x() = 0.82;
  const IkResult ik = arm.inverse(X, Eigen::VectorXd::Zero(arm.dof()));
  EXPECT_FALSE(ik.ok);
  EXPECT_EQ(ik.fallbacks, 4) << "every seed is tried with clamping too";
  EXPECT_LE(ik.iterations, 8 * 40) << "8 solves, each stopped where it stalled";
  EXPECT_GT(ik.position_error_m, 0.005);
  EXPECT_LT(ik.position_error_m, 0.02) << "the best solution reaches as far as the arm can";
}

TEST(ArmKinematics, WhereHoldingALimitTrapsTheSolveKdlsNrJlFromTheSameSeedSolvesIt) {
  // From the zero seed, holding limits stalls 6 mm short of this pre-grasp pose over the pile,
  // with joints held on their limits; NR_JL's clamping gets there. (If our solver learns to escape
  // this trap, the fallback needs another pose to be tested on.)
  auto scene = oneBoxScene();
  const ArmKinematics arm = pr2RightArm();
  const Eigen::Isometry3d X_BT = scene->world().robot()->linkPose(kPr2ArmBaseLink);
  Eigen::Isometry3d X_B = Eigen::Isometry3d::Identity();
  X_B.linear() = topDownToolRotation(0.0);
  X_B.translation() << 0.60, -0.20, 0.87;
  const IkResult ik = arm.inverse(X_BT.inverse() * X_B, Eigen::VectorXd::Zero(arm.dof()));
  ASSERT_TRUE(ik.ok) << ik.reason;
  EXPECT_GE(ik.fallbacks, 1);
  EXPECT_LT(((X_BT * arm.forward(ik.q)).translation() - X_B.translation()).norm(), 1e-3);
}

}  // namespace
}  // namespace singulate::sim
