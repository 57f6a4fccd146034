#include "sim/robot/simulated_pr2.h"

#include <fmt/format.h>

#include <cmath>

namespace singulate::sim {
namespace {

constexpr const char* kArmBase = "torso_lift_link";
constexpr const char* kTool = "r_gripper_tool_frame";
constexpr const char* kLeftFinger = "r_gripper_l_finger_joint";
constexpr const char* kRightFinger = "r_gripper_r_finger_joint";
constexpr double kFingerEffortMax = 1000.0;  // URDF effort of the finger joints, N
// The closed fingers' pushing face leads the tool frame by half the pad depth (URDF finger box z / 2).
constexpr double kPadHalfDepth = 0.01;
// Height above the table of the via poses between the retract pose and the pile.
constexpr double kViaHeight = 0.30;

ActionReport failed(std::string reason, double duration) {
  ActionReport r;
  r.status = ActionStatus::kFailed;
  r.reason = std::move(reason);
  r.duration_s = duration;
  return r;
}

}  // namespace

SimulatedPr2::SimulatedPr2(Scene& scene, const ManipulationConfig& config, std::uint64_t noise_seed)
    : scene_(scene), config_(config), noise_rng_(noise_seed) {
  camera_ = std::make_unique<SceneCamera>(scene_);
  arm_ = std::make_unique<ArmKinematics>(scene_.robotModel(), kArmBase, kTool);
  const int n = arm_->dof();
  q_cmd_.resize(n);
  velocity_limits_.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::string& name = arm_->jointNames()[static_cast<std::size_t>(i)];
    q_cmd_[i] = scene_.world().robot()->jointPosition(name);
    velocity_limits_[i] =
        scene_.robotModel().joints()[static_cast<std::size_t>(scene_.robotModel().jointIndex(name))].velocity;
  }
  q_retract_ = q_cmd_;
  for (int i = 0; i < n; ++i) {
    const auto it = config_.retract_joints.find(arm_->jointNames()[static_cast<std::size_t>(i)]);
    if (it != config_.retract_joints.end()) q_retract_[i] = it->second;
  }
}

SimulatedPr2::~SimulatedPr2() = default;

Eigen::Isometry3d SimulatedPr2::X_BT() const { return scene_.world().robot()->linkPose(kArmBase); }

Eigen::Isometry3d SimulatedPr2::toolPose() const { return scene_.world().robot()->linkPose(kTool); }

double SimulatedPr2::fingertipGap() const {
  const RobotMultibody& robot = *scene_.world().robot();
  return robot.jointPosition(kLeftFinger) + robot.jointPosition(kRightFinger);
}

Eigen::Matrix3d SimulatedPr2::topDownRotation(double closing_yaw_rad) {
  // Tool x (the approach axis) points down, tool y (the closing axis) along the yaw.
  const Eigen::Vector3d x(0, 0, -1), y(std::cos(closing_yaw_rad), std::sin(closing_yaw_rad), 0);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return R;
}

std::vector<Eigen::Vector2d> SimulatedPr2::arrangementSlots() const {
  std::vector<Eigen::Vector2d> slots;
  for (int r = 0; r < config_.arrangement_rows; ++r)
    for (int c = 0; c < config_.arrangement_columns; ++c)
      slots.push_back(config_.arrangement_origin_B +
                      config_.arrangement_spacing_m * Eigen::Vector2d(c, -r));
  return slots;
}

void SimulatedPr2::run(double seconds) {
  const double dt = scene_.world().physics().time_step;
  const int steps = std::max(1, static_cast<int>(std::lround(seconds / dt)));
  scene_.world().step(steps);
  clock_s_ += steps * dt;
}

std::string SimulatedPr2::moveJoints(const Eigen::VectorXd& q_target) {
  // Linear joint-space interpolation at a fraction of each joint's velocity limit.
  const Eigen::VectorXd dq = q_target - q_cmd_;
  double duration = 0.2;
  for (Eigen::Index i = 0; i < dq.size(); ++i) {
    duration = std::max(duration, std::abs(dq[i]) / (config_.joint_speed_fraction * velocity_limits_[i]));
  }
  const double dt = scene_.world().physics().time_step;
  interpolateTo(q_target, static_cast<int>(std::ceil(duration / dt)), /*guarded=*/false);
  run(config_.settle_time_s);
  return {};
}

void SimulatedPr2::commandArm(const Eigen::VectorXd& q) {
  q_cmd_ = q;
  std::map<std::string, double> targets;
  for (int i = 0; i < arm_->dof(); ++i) targets[arm_->jointNames()[static_cast<std::size_t>(i)]] = q_cmd_[i];
  scene_.world().robot()->setJointTargets(targets);
}

bool SimulatedPr2::interpolateTo(const Eigen::VectorXd& q_target, int steps, bool guarded) {
  const double dt = scene_.world().physics().time_step;
  const Eigen::VectorXd q_start = q_cmd_;
  const Eigen::VectorXd dq = q_target - q_start;
  for (int s = 1; s <= steps; ++s) {
    commandArm(q_start + dq * (static_cast<double>(s) / steps));
    run(dt);
    if (guarded && scene_.world().robotInContact()) {
      // Hold where the arm is instead of driving on into the obstacle.
      commandArm(measuredArmJoints());
      run(config_.settle_time_s);
      return false;
    }
  }
  return true;
}

Eigen::VectorXd SimulatedPr2::measuredArmJoints() const {
  Eigen::VectorXd q(arm_->dof());
  for (int i = 0; i < arm_->dof(); ++i) {
    q[i] = scene_.world().robot()->jointPosition(arm_->jointNames()[static_cast<std::size_t>(i)]);
  }
  return q;
}

std::string SimulatedPr2::moveLinear(const Eigen::Isometry3d& X_B_goal, double speed, bool guarded) {
  const Eigen::Isometry3d X_TB = X_BT().inverse();
  const Eigen::Isometry3d X_T_start = arm_->forward(q_cmd_);
  const Eigen::Isometry3d X_T_goal = X_TB * X_B_goal;
  const double distance = (X_T_goal.translation() - X_T_start.translation()).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(distance / config_.waypoint_spacing_m)));
  const Eigen::Quaterniond q0(X_T_start.linear()), q1(X_T_goal.linear());
  // Solve every waypoint first: an unreachable path fails before the arm moves.
  std::vector<Eigen::VectorXd> path;
  Eigen::VectorXd seed = q_cmd_;
  for (int k = 1; k <= n; ++k) {
    const double a = static_cast<double>(k) / n;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = (1 - a) * X_T_start.translation() + a * X_T_goal.translation();
    X.linear() = q0.slerp(a, q1).toRotationMatrix();
    const IkResult ik = arm_->inverse(X, seed);
    if (!ik.ok) return fmt::format("waypoint {} of {}: {}", k, n, ik.reason);

    path.push_back(ik.q);
    seed = ik.q;
  }
  const double dt = scene_.world().physics().time_step;
  for (const Eigen::VectorXd& q_next : path) {
    // Each segment lasts long enough for the Cartesian speed and every joint's velocity limit.
    const Eigen::VectorXd dq = q_next - q_cmd_;
    double duration = (distance / n) / speed;
    for (Eigen::Index i = 0; i < dq.size(); ++i) duration = std::max(duration, std::abs(dq[i]) / velocity_limits_[i]);
    if (!interpolateTo(q_next, std::max(1, static_cast<int>(std::ceil(duration / dt))), guarded)) return kContact;
  }
  run(config_.settle_time_s);
  return {};
}

std::string SimulatedPr2::moveAbove(const Eigen::Vector3d& p_B, double yaw, double height) {
  Eigen::Isometry3d X_B_goal = Eigen::Isometry3d::Identity();
  X_B_goal.linear() = topDownRotation(yaw);
  X_B_goal.translation() = p_B + Eigen::Vector3d(0, 0, height);
  // From the retract pose a joint-space move could sweep the hand through the pile:
  // go in joint space only to a pose high above the goal, then straight down.
  // "From the retract side": the hand is not above the table (the tuck, the retract pose).
  const Eigen::Vector3d p_tool = (X_BT() * arm_->forward(q_cmd_)).translation();
  const TableSpec& table = scene_.world().table();
  const bool from_retract = ((p_tool.head<2>() - table.centre).cwiseAbs().array() > 0.5 * table.size.array()).any();
  const double via_z = scene_.world().tableTop() + kViaHeight;
  Eigen::Isometry3d X_B_via = X_B_goal;
  X_B_via.translation().z() = std::max(via_z, X_B_goal.translation().z());
  const IkResult ik = arm_->inverse(X_BT().inverse() * (from_retract ? X_B_via : X_B_goal), q_cmd_);
  if (!ik.ok) return "approach pose " + ik.reason;
  if (std::string why = moveJoints(ik.q); !why.empty()) return why;
  return from_retract ? moveLinear(X_B_goal, config_.cartesian_speed) : std::string();
}

void SimulatedPr2::setGripper(double gap, double effort) {
  RobotMultibody& robot = *scene_.world().robot();
  robot.setJointEffortLimit(kLeftFinger, effort);
  robot.setJointEffortLimit(kRightFinger, effort);
  const double start = fingertipGap();
  const double per_finger = std::clamp(0.5 * gap, 0.0, 0.045);
  robot.setJointTargets({{kLeftFinger, per_finger}, {kRightFinger, per_finger}});
  run(std::abs(gap - start) / (2 * config_.gripper_speed) + config_.settle_time_s);
}

ActionReport SimulatedPr2::retract() {
  const double start = clock_s_;
  if ((q_cmd_ - q_retract_).norm() < 1e-6) return ActionReport{};
  // Rise straight up first, so the joint-space move to the retract pose starts above the pile.
  Eigen::Isometry3d X = X_BT() * arm_->forward(q_cmd_);
  const double via_z = scene_.world().tableTop() + kViaHeight;
  if (X.translation().z() < via_z) {
    X.translation().z() = via_z;
    moveLinear(X, config_.cartesian_speed);  // best effort: an unreachable rise still retracts
  }
  moveJoints(q_retract_);
  ActionReport r;
  r.duration_s = clock_s_ - start;
  return r;
}

Frame SimulatedPr2::observe() {
  retract();
  return camera_->capture(noise_rng_);
}

ActionReport SimulatedPr2::push(const PushPlan& plan) {
  const double start = clock_s_;
  const Eigen::Vector3d d = Eigen::Vector3d(plan.direction_B.x(), plan.direction_B.y(), 0).normalized();
  // Closed fingers side by side across the push direction make the pushing face.
  const double yaw = std::atan2(d.y(), d.x()) + M_PI_2;
  setGripper(0.0, kFingerEffortMax);
  std::string why = moveAbove(plan.start_B, yaw, config_.approach_height_m);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = topDownRotation(yaw);
  if (why.empty()) {
    X.translation() = plan.start_B;
    why = moveLinear(X, config_.cartesian_speed, /*guarded=*/true);
    if (why == kContact) why = "the gripper touched something while descending to the push start";
  }
  if (why.empty()) {
    X.translation() = plan.start_B + std::max(0.0, plan.approach_m + plan.length_m - kPadHalfDepth) * d;
    why = moveLinear(X, config_.push_speed);
  }
  {
    // Lift clear from wherever the arm is, even after a failure.
    X = arm_->forward(q_cmd_);
    X = X_BT() * X;
    X.translation() += Eigen::Vector3d(0, 0, config_.approach_height_m);
    const std::string lift = moveLinear(X, config_.cartesian_speed);
    if (why.empty()) why = lift;
  }
  retract();
  if (!why.empty()) return failed("push: " + why, clock_s_ - start);
  ActionReport r;
  r.duration_s = clock_s_ - start;
  return r;
}

GraspReport SimulatedPr2::grasp(const GraspPlan& plan) {
  const double start = clock_s_;
  GraspReport report;
  setGripper(maxGripperOpening(), kFingerEffortMax);
  std::string why = moveAbove(plan.grasp_B, plan.closing_yaw_rad, plan.pregrasp_height_m);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = topDownRotation(plan.closing_yaw_rad);
  if (why.empty()) {
    X.translation() = plan.grasp_B;
    // Not guarded: open fingers brushing the target's sides are normal on the way down
    // (a guarded descent stopped early and closed on nothing in 5-8 of 20 seeds).
    why = moveLinear(X, config_.cartesian_speed);
  }
  if (why.empty()) {
    setGripper(0.0, config_.gripper_effort_n);
    X.translation().z() = scene_.world().tableTop() + config_.lift_height_m;
    why = moveLinear(X, config_.cartesian_speed);
  }
  report.fingertip_gap_m = fingertipGap();
  report.holding = why.empty() && report.fingertip_gap_m > config_.empty_gap_m;
  if (!report.holding) {
    setGripper(maxGripperOpening(), kFingerEffortMax);
    retract();
  }
  report.duration_s = clock_s_ - start;
  if (!why.empty()) {
    report.status = ActionStatus::kFailed;
    report.reason = "grasp: " + why;
  }
  return report;
}

ActionReport SimulatedPr2::place() {
  const double start = clock_s_;
  const auto slots = arrangementSlots();
  std::string why = "no free arrangement slot within reach";
  // Try slots in order; an unreachable slot is skipped for good.
  while (next_slot_ < static_cast<int>(slots.size())) {
    const Eigen::Vector2d slot = slots[static_cast<std::size_t>(next_slot_)];
    const double yaw = 0.0;
    const Eigen::Vector3d p(slot.x(), slot.y(), scene_.world().tableTop() + config_.release_height_m + 0.02);
    why = moveAbove(p, yaw, config_.lift_height_m - 0.02);
    if (!why.empty()) {
      ++next_slot_;
      continue;
    }
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = topDownRotation(yaw);
    X.translation() = p;
    why = moveLinear(X, config_.cartesian_speed);
    ++next_slot_;
    break;
  }
  setGripper(maxGripperOpening(), kFingerEffortMax);
  retract();
  setGripper(0.0, kFingerEffortMax);
  if (!why.empty()) return failed("place: " + why, clock_s_ - start);
  ActionReport r;
  r.duration_s = clock_s_ - start;
  return r;
}

}  // namespace singulate::sim
