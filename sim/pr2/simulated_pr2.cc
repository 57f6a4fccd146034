#include "sim/pr2/simulated_pr2.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

namespace singulate::sim {
namespace {

constexpr const char* kArmBase = kPr2ArmBaseLink;
constexpr const char* kTool = kPr2ToolLink;
constexpr const char* kLeftFinger = "r_gripper_l_finger_joint";
constexpr const char* kRightFinger = "r_gripper_r_finger_joint";
constexpr const char* kReachCentreLink = "r_shoulder_pan_link";
constexpr double kFingerEffortMax = 1000.0;  // URDF effort of the finger joints, N
// The closed fingers' pushing face leads the tool frame by half the pad depth (URDF finger box z / 2).
constexpr double kPadHalfDepth = 0.01;
// A held item is set down at a support whose normal is within ~45 deg of vertical.
constexpr double kSetDownMinNormalZ = 0.7;
// A support slower than this fraction of the descent speed is at rest, not an item carried
// down along with the held one.
constexpr double kSetDownSupportSpeedFraction = 0.25;

// Closed fingers side by side across the push direction make the pushing face.
double pushYaw(const Eigen::Vector3d& direction_B) { return std::atan2(direction_B.y(), direction_B.x()) + M_PI_2; }

// Where the tool ends a push: the pad's face travels approach + length from the start.
Eigen::Vector3d pushEnd(const PushPlan& plan, const Eigen::Vector3d& d) {
  return plan.start_B + std::max(0.0, plan.approach_m + plan.length_m - kPadHalfDepth) * d;
}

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
  arm_links_ = scene_.robotModel().linksMovedBy(arm_->jointNames().front());
  finger_links_ = {"r_gripper_l_finger_link", "r_gripper_r_finger_link"};
  for (int i = 0; i < n; ++i) {
    const auto it = config_.retract_joints.find(arm_->jointNames()[static_cast<std::size_t>(i)]);
    if (it != config_.retract_joints.end()) q_retract_[i] = it->second;
  }
  // The episode starts with the arm in the retract pose, beside the table. Getting
  // there from the scenario's tuck once the pile is built can sweep the folded forearm
  // through the near edge of the pile, so the arm is put there directly, as if it had
  // moved before the items were placed.
  scene_.world().robot()->resetJoints(armJointMap(q_retract_));
  q_cmd_ = q_retract_;
  scene_.world().step(static_cast<int>(std::ceil(config_.settle_time_s / scene_.world().physics().time_step)));
  arm_at_command_ = true;  // put there, then held there by the motors
}

SimulatedPr2::~SimulatedPr2() = default;

Eigen::Isometry3d SimulatedPr2::X_BT() const { return scene_.world().robot()->linkPose(kArmBase); }

Eigen::Isometry3d SimulatedPr2::toolPose() const { return scene_.world().robot()->linkPose(kTool); }

double SimulatedPr2::fingertipGap() const {
  const RobotMultibody& robot = *scene_.world().robot();
  return robot.jointPosition(kLeftFinger) + robot.jointPosition(kRightFinger);
}

Eigen::Matrix3d SimulatedPr2::topDownRotation(double closing_yaw_rad) { return topDownToolRotation(closing_yaw_rad); }

std::vector<Eigen::Vector2d> SimulatedPr2::arrangementSlots() const {
  std::vector<Eigen::Vector2d> slots;
  for (int r = 0; r < config_.arrangement_rows; ++r)
    for (int c = 0; c < config_.arrangement_columns; ++c)
      slots.push_back(config_.arrangement_origin_B + config_.arrangement_spacing_m * Eigen::Vector2d(c, -r));
  return slots;
}

namespace {
// Transfer heights tried in order, as fractions of transfer_height_m: lower where the arm
// cannot reach the full height (far over the pile). One list for every rise and transfer.
constexpr double kTransferHeightFractions[] = {1.0, 0.75, 0.5};
}  // namespace

bool SimulatedPr2::canMoveKinematically() const {
  const World& world = scene_.world();
  return config_.kinematic_free_moves &&
         world.itemsAtRest(config_.kinematic_rest_speed, config_.kinematic_rest_angular_speed,
                           config_.kinematic_rest_time_s) &&
         world.linksClear(arm_links_, config_.kinematic_clearance_m);
}

void SimulatedPr2::moveKinematically() {
  scene_.world().robot()->resetJoints(armJointMap(q_cmd_));
  skipSteps(1);
  arm_at_command_ = true;
}

void SimulatedPr2::skipSteps(int steps) {
  scene_.world().skipSteps(steps);
  clock_s_ += steps * scene_.world().physics().time_step;
  kinematic_steps_ += steps;
}

void SimulatedPr2::settle() {
  // An arm that moved kinematically is already at rest on its target: nothing to converge.
  if (arm_at_command_ && canMoveKinematically()) {
    const int steps = static_cast<int>(std::lround(config_.settle_time_s / scene_.world().physics().time_step));
    skipSteps(std::max(1, steps));
    return;
  }
  run(config_.settle_time_s);
}

void SimulatedPr2::run(double seconds) {
  const double dt = scene_.world().physics().time_step;
  const int steps = std::max(1, static_cast<int>(std::lround(seconds / dt)));
  try {
    scene_.world().step(steps);
    simulated_steps_ += steps;
    // "descending to the push start (try 2)" counts with the first try.
    simulated_steps_by_phase_[phase_.substr(0, phase_.find(" (try"))] += steps;
    arm_at_command_ = false;
  } catch (const SimulationError& e) {
    // Say what the robot was doing: most blow-ups start at the gripper.
    throw SimulationError(fmt::format("{} (while the robot was {})", e.what(), phase_));
  }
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
  interpolateTo(q_target, static_cast<int>(std::ceil(duration / dt)), Guard::kNone);
  settle();
  return {};
}

std::map<std::string, double> SimulatedPr2::armJointMap(const Eigen::VectorXd& q) const {
  std::map<std::string, double> named;
  for (int i = 0; i < arm_->dof(); ++i) named[arm_->jointNames()[static_cast<std::size_t>(i)]] = q[i];
  return named;
}

void SimulatedPr2::commandArm(const Eigen::VectorXd& q) {
  q_cmd_ = q;
  scene_.world().robot()->setJointTargets(armJointMap(q_cmd_));
}

bool SimulatedPr2::interpolateTo(const Eigen::VectorXd& q_target, int steps, Guard guard) {
  const double dt = scene_.world().physics().time_step;
  const Eigen::VectorXd q_start = q_cmd_;
  const Eigen::VectorXd dq = q_target - q_start;
  bool logged = false;
  for (int s = 1; s <= steps; ++s) {
    commandArm(q_start + dq * (static_cast<double>(s) / steps));
    // Also guarded moves: clear of everything, there is no contact for the guard to find.
    if (canMoveKinematically()) {
      moveKinematically();
      continue;
    }
    run(dt);
    if (!logged && spdlog::should_log(spdlog::level::debug)) {
      if (const std::string c = scene_.world().robotContactDescription(0.0, arm_links_); !c.empty()) {
        const Eigen::Vector3d p = toolPose().translation();
        spdlog::debug("while {}: {} (tool at {:.3f} {:.3f} {:.3f}, step {}/{})", phase_, c, p.x(), p.y(), p.z(), s,
                      steps);
        logged = true;
      }
    }
    if (guard == Guard::kSetDown) {
      if (!scene_.world().heldItemSetDown(finger_links_, kSetDownMinNormalZ,
                                          kSetDownSupportSpeedFraction * config_.cartesian_speed))
        continue;
      last_contact_ = "the held item rests on something";
      commandArm(measuredArmJoints());
      run(config_.settle_time_s);
      return false;
    }
    // A contact normal within ~35 deg of vertical is pressing down, not brushing a side.
    const double min_normal_z = guard == Guard::kPressing ? 0.8 : 0.0;
    if (guard != Guard::kNone && scene_.world().robotInContact(min_normal_z, arm_links_)) {
      last_contact_ = scene_.world().robotContactDescription(min_normal_z, arm_links_);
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

std::string SimulatedPr2::moveLinear(const Eigen::Isometry3d& X_B_goal, double speed, Guard guard) {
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
    if (!interpolateTo(q_next, std::max(1, static_cast<int>(std::ceil(duration / dt))), guard)) return kContact;
  }
  settle();
  return {};
}

bool SimulatedPr2::riseAsHighAsReachable() {
  for (double fraction : kTransferHeightFractions) {
    if (riseTo(scene_.world().tableTop() + fraction * config_.transfer_height_m).empty()) return true;
  }
  return false;
}

std::string SimulatedPr2::riseTo(double z) {
  Eigen::Isometry3d X = X_BT() * arm_->forward(q_cmd_);
  if (X.translation().z() >= z) return {};
  X.translation().z() = z;
  return moveLinear(X, config_.cartesian_speed);
}

bool SimulatedPr2::handOverTable() const {
  const Eigen::Vector3d p_tool = (X_BT() * arm_->forward(q_cmd_)).translation();
  const TableSpec& table = scene_.world().table();
  return ((p_tool.head<2>() - table.centre).cwiseAbs().array() <= 0.5 * table.size.array()).all();
}

std::string SimulatedPr2::moveAbove(const Eigen::Vector3d& p_B, double yaw, double height) {
  Eigen::Isometry3d X_B_goal = Eigen::Isometry3d::Identity();
  X_B_goal.linear() = topDownRotation(yaw);
  X_B_goal.translation() = p_B + Eigen::Vector3d(0, 0, height);
  // Transfer height: the configured one, or lower where the top-down pose over a far goal
  // is out of reach up there (common for far goals at 20 cm).
  double transfer_z = std::max(scene_.world().tableTop() + config_.transfer_height_m, X_B_goal.translation().z());
  IkResult over;  // the arm's solution above the goal, kept for the joint-space fallback below
  for (double fraction : kTransferHeightFractions) {
    const double z =
        std::max(scene_.world().tableTop() + fraction * config_.transfer_height_m, X_B_goal.translation().z());
    Eigen::Isometry3d X_B_over = X_B_goal;
    X_B_over.translation().z() = z;
    over = arm_->inverse(X_BT().inverse() * X_B_over, q_cmd_);
    // IK depends on its seed: the planners' reach checks solve from the retract pose, so a
    // pose they passed is tried from there too before a lower height.
    if (!over.ok) over = arm_->inverse(X_BT().inverse() * X_B_over, q_retract_);
    if (over.ok) {
      transfer_z = z;
      break;
    }
  }
  if (handOverTable()) {
    // Already over the table (after a grasp, or a failed move): rise, then travel at transfer
    // height; lower where the arm cannot rise that high from here (far over the pile).
    std::string why;
    for (double fraction : kTransferHeightFractions) {
      const double z =
          std::max(scene_.world().tableTop() + fraction * config_.transfer_height_m, X_B_goal.translation().z());
      if (z > transfer_z + 1e-9) continue;
      why = riseTo(z);
      if (why.empty()) {
        if (z < transfer_z) over.ok = false;  // solved for another height
        transfer_z = z;
        break;
      }
    }
    if (!why.empty()) return "rising: " + why;
  } else {
    // From the retract side: joint space only to the staging point beside the pile, high up.
    Eigen::Isometry3d X_B_staging = X_B_goal;
    X_B_staging.translation() = Eigen::Vector3d(config_.staging_B.x(), config_.staging_B.y(), transfer_z);
    const IkResult ik = arm_->inverse(X_BT().inverse() * X_B_staging, q_cmd_);
    if (!ik.ok) return "staging pose " + ik.reason;
    if (std::string why = moveJoints(ik.q); !why.empty()) return why;
  }
  Eigen::Isometry3d X_B_over = X_B_goal;
  X_B_over.translation().z() = transfer_z;
  if (std::string why = moveLinear(X_B_over, config_.transfer_speed); !why.empty()) {
    // The straight line leaves the arm's reach (an IK branch change near the goal): both
    // ends are high above the pile, so a joint-space move between them stays clear.
    // IK is seed-dependent: from the staging pose it can miss a goal that the solution found
    // from the retract pose reaches.
    IkResult ik = arm_->inverse(X_BT().inverse() * X_B_over, q_cmd_);
    if (!ik.ok && over.ok) ik = over;
    if (!ik.ok) return "transfer: " + why;
    if (why = moveJoints(ik.q); !why.empty()) return "transfer: " + why;
  }
  return moveLinear(X_B_goal, config_.cartesian_speed);
}

void SimulatedPr2::setFingerEffort(double effort) {
  RobotMultibody& robot = *scene_.world().robot();
  robot.setJointEffortLimit(kLeftFinger, effort);
  robot.setJointEffortLimit(kRightFinger, effort);
}

void SimulatedPr2::setGripper(double gap, double effort) {
  RobotMultibody& robot = *scene_.world().robot();
  setFingerEffort(effort);
  // Ramp each finger's target from where that finger is at gripper_speed. A step target moved
  // the fingers within one physics step (~2 m/s) and a finger opening beside a placed item
  // threw it off the table. Each from its own position: an item held off the hand's axis
  // holds the fingers apart unequally, and a common start snapped the outer finger inward
  // at full effort, shoving a released item sideways or flinging a round one away.
  const double start_l = robot.jointPosition(kLeftFinger), start_r = robot.jointPosition(kRightFinger);
  const double goal = std::clamp(0.5 * gap, 0.0, 0.045);
  const double dt = scene_.world().physics().time_step;
  const double travel = std::max(std::abs(goal - start_l), std::abs(goal - start_r));
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / (config_.gripper_speed * dt))));
  for (int s = 1; s <= steps; ++s) {
    const double a = static_cast<double>(s) / steps;
    const double q_l = start_l + (goal - start_l) * a, q_r = start_r + (goal - start_r) * a;
    // Clear of everything with nothing moving (in the retract pose, say), the fingers have
    // nothing to touch: they move as commanded without a physics step, like the arm.
    if (canMoveKinematically()) {
      robot.resetJoints({{kLeftFinger, q_l}, {kRightFinger, q_r}});
      skipSteps(1);
      continue;
    }
    robot.setJointTargets({{kLeftFinger, q_l}, {kRightFinger, q_r}});
    run(dt);
  }
  settle();
}

ActionReport SimulatedPr2::retract() {
  const double start = clock_s_;
  phase_ = "retracting the arm";
  if ((q_cmd_ - q_retract_).norm() < 1e-6) return ActionReport{};
  if (handOverTable()) {
    // The reverse of moveAbove: rise, travel to the staging point, then joint space.
    // Best effort: an unreachable leg still ends in the retract pose. Rise as high as the
    // arm reaches, and travel to the staging point only from above the items: after a rise
    // that failed at the pile, the straight line 3 cm above the table swept the pile into
    // the arrangement area.
    if (riseAsHighAsReachable()) {
      Eigen::Isometry3d X = X_BT() * arm_->forward(q_cmd_);
      X.translation().head<2>() = config_.staging_B;
      moveLinear(X, config_.transfer_speed);
    }
  }
  moveJoints(q_retract_);
  ActionReport r;
  r.duration_s = clock_s_ - start;
  return r;
}

ActionReport SimulatedPr2::moveArmJoints(const Eigen::VectorXd& q_arm) {
  if (q_arm.size() != arm_->dof()) {
    throw std::invalid_argument(
        fmt::format("moveArmJoints: {} joint values for a {}-joint arm", q_arm.size(), arm_->dof()));
  }
  const double start = clock_s_;
  phase_ = "moving the arm in joint space";
  moveJoints(q_arm);
  ActionReport r;
  r.duration_s = clock_s_ - start;
  return r;
}

Frame SimulatedPr2::observe() {
  retract();
  return camera_->capture(noise_rng_);
}

std::string SimulatedPr2::whyUnreachable(const PushPlan& plan) const {
  const Eigen::Vector3d d = Eigen::Vector3d(plan.direction_B.x(), plan.direction_B.y(), 0).normalized();
  const Eigen::Vector3d above = plan.start_B + Eigen::Vector3d(0, 0, config_.approach_height_m);
  return whyTopDownPosesUnreachable(
      *arm_, X_BT().inverse(),
      {{"above the push start", above}, {"push start", plan.start_B}, {"push end", pushEnd(plan, d)}}, pushYaw(d),
      q_retract_);
}

std::string SimulatedPr2::whyUnreachable(const GraspPlan& plan) const {
  const Eigen::Vector3d above = plan.grasp_B + Eigen::Vector3d(0, 0, plan.pregrasp_height_m);
  return whyTopDownPosesUnreachable(*arm_, X_BT().inverse(), {{"pre-grasp pose", above}, {"grasp", plan.grasp_B}},
                                    plan.closing_yaw_rad, q_retract_);
}

TableReach SimulatedPr2::tableReach() const {
  if (table_reach_) return *table_reach_;
  constexpr double kProbeHeightM = 0.03;  // tool height above the table, a typical grasp's
  constexpr double kResolutionM = 0.01;   // each edge is bisected to this
  constexpr double kMinRadiusM = 0.2, kMaxRadiusM = 1.2;
  const Eigen::Vector2d centre = scene_.world().robot()->linkPose(kReachCentreLink).translation().head<2>();
  const double z = scene_.world().tableTop() + kProbeHeightM;
  auto reachable = [&](double bearing, double radius) {
    const Eigen::Vector2d p = centre + radius * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    for (double yaw : {bearing, bearing + M_PI_2}) {
      GraspPlan probe;
      probe.grasp_B = Eigen::Vector3d(p.x(), p.y(), z);
      probe.closing_yaw_rad = yaw;
      if (!whyUnreachable(probe).empty()) return false;
    }
    return true;
  };
  // Bisects between a reachable radius `in` and an unreachable one `out`.
  auto edge = [&](double bearing, double in, double out) {
    while (std::abs(out - in) > kResolutionM) {
      const double mid = 0.5 * (in + out);
      (reachable(bearing, mid) ? in : out) = mid;
    }
    return in;
  };
  TableReach reach;
  reach.centre_B = centre;
  for (int deg = -60; deg <= 90; deg += 30) {
    const double bearing = deg * M_PI / 180.0;
    // A reachable radius to bisect from, searched outward from mid-range then inward.
    double seed = -1.0;
    for (double r : {0.6, 0.65, 0.55, 0.7, 0.5, 0.45, 0.75, 0.4}) {
      if (reachable(bearing, r)) {
        seed = r;
        break;
      }
    }
    if (seed < 0) continue;  // nothing reachable at this bearing
    reach.bearing_rad.push_back(bearing);
    reach.inner_m.push_back(reachable(bearing, kMinRadiusM) ? kMinRadiusM : edge(bearing, seed, kMinRadiusM));
    reach.outer_m.push_back(reachable(bearing, kMaxRadiusM) ? kMaxRadiusM : edge(bearing, seed, kMaxRadiusM));
  }
  table_reach_ = reach;
  return reach;
}

ActionReport SimulatedPr2::push(const PushPlan& plan) {
  const double start = clock_s_;
  const Eigen::Vector3d d = Eigen::Vector3d(plan.direction_B.x(), plan.direction_B.y(), 0).normalized();
  const double yaw = pushYaw(d);
  phase_ = "closing the gripper for a push";
  setGripper(0.0, kFingerEffortMax);
  phase_ = "moving above the push start";
  std::string why = moveAbove(plan.start_B, yaw, config_.approach_height_m);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = topDownRotation(yaw);
  // Guarded descent; on contact rise, back off along -d and try again.
  double backoff = 0.0;
  for (int attempt = 0; why.empty(); ++attempt) {
    X.translation() = plan.start_B - backoff * d;
    phase_ = fmt::format("descending to the push start (try {})", attempt + 1);
    why = moveLinear(X, config_.cartesian_speed, Guard::kAnyContact);
    if (why != kContact) break;
    const std::string touched = last_contact_;
    X.translation().z() += config_.approach_height_m;
    moveLinear(X, config_.cartesian_speed);  // best effort: the retry's own moves check reachability
    if (attempt == config_.push_descent_retries) {
      why = fmt::format("descending to the push start ({} tries, up to {:.1f} cm behind the plan's start), {}",
                        attempt + 1, 100 * backoff, touched);
      break;
    }
    backoff += config_.push_retry_backoff_m;
    X.translation() = plan.start_B - backoff * d + Eigen::Vector3d(0, 0, config_.approach_height_m);
    why = moveLinear(X, config_.cartesian_speed);
  }
  if (why.empty()) {
    X.translation() = pushEnd(plan, d);
    phase_ = "pushing";
    why = moveLinear(X, config_.push_speed);
  }
  {
    // Lift clear from wherever the arm is, even after a failure.
    phase_ = "lifting after a push";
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

double SimulatedPr2::graspOpening(const GraspPlan& plan) const {
  if (plan.opening_m > 0) return std::min(maxGripperOpening(), plan.opening_m);
  if (plan.unit_width_m > 0) return std::min(maxGripperOpening(), plan.unit_width_m + config_.grasp_opening_margin_m);
  return maxGripperOpening();
}

GraspReport SimulatedPr2::grasp(const GraspPlan& plan) {
  const double start = clock_s_;
  GraspReport report;
  grasp_landings_.clear();
  phase_ = "opening the gripper for a grasp";
  // Open only as wide as the unit needs: fully open, the fingers land on the
  // neighbours of a small unit in a pile, the commonest cause of an empty grasp.
  const double opening = graspOpening(plan);
  setGripper(opening, kFingerEffortMax);
  phase_ = "moving above the grasp";
  std::string why = moveAbove(plan.grasp_B, plan.closing_yaw_rad, plan.pregrasp_height_m);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = topDownRotation(plan.closing_yaw_rad);
  if (why.empty()) {
    X.translation() = plan.grasp_B;
    phase_ = "descending to grasp";
    // Guarded only against pressing down: open fingers brushing the target's sides are
    // normal on the way down (stopping at any contact would often close on nothing), but
    // a fingertip landing on top of an item drives thin items into the table until the
    // physics blows up. Landed on something, the hand closes where it is.
    // A finger that lands on top of the item means the grasp is centred a little off it
    // (the camera sees only the near sides): rise and shift towards that finger, so it
    // comes down beyond the item's edge.
    const Eigen::Vector3d closing_B = X.linear().col(1);  // from the r towards the l finger
    for (int attempt = 0; attempt < config_.grasp_descent_retries; ++attempt) {
      why = moveLinear(X, config_.cartesian_speed, Guard::kPressing);
      if (why != kContact) break;
      spdlog::debug("grasp descent stopped: {}", last_contact_);
      grasp_landings_.push_back(last_contact_);
      const bool left = last_contact_.find("_l_finger") != std::string::npos;
      const bool right = last_contact_.find("_r_finger") != std::string::npos;
      if (left == right) break;  // the palm, or both: shifting will not help
      // The last descent closes where it stopped: rising and shifting after it would close
      // 3 cm higher, over nothing.
      if (attempt + 1 == config_.grasp_descent_retries) break;
      Eigen::Isometry3d X_up = X_BT() * arm_->forward(q_cmd_);
      X_up.translation().z() += config_.grasp_retry_rise_m;
      moveLinear(X_up, config_.cartesian_speed);
      X.translation() += (left ? 1.0 : -1.0) * config_.grasp_retry_shift_m * closing_B;
      X_up.translation().head<2>() = X.translation().head<2>();
      moveLinear(X_up, config_.cartesian_speed);
    }
    // Still landed on something: close where the hand is rather than press on.
    if (why == kContact) why.clear();
  }
  if (why.empty()) {
    phase_ = "closing the gripper on the target";
    setGripper(0.0, config_.gripper_effort_n);
    held_tool_height_m_ = toolPose().translation().z() - scene_.world().tableTop();
    held_centroid_T_ =
        plan.unit_centroid_B ? Eigen::Vector3d(toolPose().inverse() * *plan.unit_centroid_B) : Eigen::Vector3d::Zero();
    // The report's gap is after the lift: this tells closing on nothing from a slip.
    spdlog::debug("gripper closed: fingertip gap {:.4f} m before lifting", fingertipGap());
    phase_ = "lifting the grasp";
    X.translation().z() = scene_.world().tableTop() + config_.lift_height_m;
    why = moveLinear(X, config_.cartesian_speed);
  }
  report.fingertip_gap_m = fingertipGap();
  report.holding = why.empty() && report.fingertip_gap_m > config_.empty_gap_m;
  if (!report.holding) {
    phase_ = "opening the empty gripper";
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

int SimulatedPr2::nextSlot() const {
  if (next_slot_ < static_cast<int>(arrangementSlots().size())) return next_slot_;
  return set_aside_slots_.empty() ? -1 : set_aside_slots_.front();
}

PlaceReport SimulatedPr2::place() {
  const double start = clock_s_;
  phase_ = "placing in the arrangement area";
  const auto slots = arrangementSlots();
  std::string why = fmt::format("all {} arrangement slots are used or out of reach", slots.size());
  // Try the free slots in order; one the arm cannot reach is skipped for good. A motion that
  // fails on the way (rising from the pile, say) keeps the slot for the next item: it once
  // used up all 12 slots on one item, and every later item was dropped beside the table.
  bool retried_high_set_down = false;
  // Uses up slot `index`: the next unused one, or the first set-aside one.
  auto use = [&](int index) {
    if (index == next_slot_) {
      ++next_slot_;
    } else {
      set_aside_slots_.erase(set_aside_slots_.begin());
    }
  };
  int set_aside_now = -1;  // a slot this item set aside is not tried again for it
  for (int index = nextSlot(); index >= 0; index = nextSlot()) {
    if (index == set_aside_now) {
      // Risen from a high set-down with no other slot left: released over that slot (below),
      // which is then used.
      use(index);
      break;
    }
    const bool fresh = index == next_slot_;
    const double yaw = 0.0;
    // The hand goes where the held unit's seen centroid lands on the slot, so a long item
    // held near one end lies in its slot, not across the next one, the table's edge or the
    // camera's workspace. The shift is at most half the spacing, for a unit of several items.
    Eigen::Vector2d shift = (topDownRotation(yaw) * held_centroid_T_).head<2>();
    if (shift.norm() > 0.5 * config_.arrangement_spacing_m) shift *= 0.5 * config_.arrangement_spacing_m / shift.norm();
    const Eigen::Vector2d slot = slots[static_cast<std::size_t>(index)] - shift;
    // The hand comes down over the slot until the held item rests on the table, as a wrist
    // feels the load leave the fingers, and opens there. Released above the table, an item
    // picked from on top of another fell the height of that one, tipped and rolled or slid
    // out of the slot; released below it, it was pressed into the table and shot out.
    // The descent ends at set_down_lowest_tool_height_m whatever it felt.
    const Eigen::Vector3d p_lowest(slot.x(), slot.y(),
                                   scene_.world().tableTop() + config_.set_down_lowest_tool_height_m);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = topDownRotation(yaw);
    X.translation() = p_lowest;
    // Check the lowest pose before moving, so an unreachable slot costs no motion.
    if (!arm_->inverse(X_BT().inverse() * X, q_retract_).ok) {
      use(index);
      continue;
    }
    // Above the slot with the held item's bottom approach_height_m over the table, as picked.
    why = moveAbove(p_lowest, yaw,
                    held_tool_height_m_ + config_.approach_height_m - config_.set_down_lowest_tool_height_m);
    if (!why.empty()) break;  // on the way there: the slot stays free
    if (fingertipGap() <= config_.empty_gap_m) {
      // The item slipped out on the way (back onto the table): nothing to place, and the
      // slot stays free for the next one. Used up, such slots left later items no place.
      retract();
      PlaceReport r;
      r.delivered = false;
      r.duration_s = clock_s_ - start;
      return r;
    }
    use(index);  // reached above it with something in hand: used, whatever the descent does
    why = moveLinear(X, config_.cartesian_speed, Guard::kSetDown);
    if (why == kContact) why.clear();  // set down
    // Set down well above the height it was picked from, the item rests on something in the
    // slot (an item placed beside it that overhangs), not on the table: released there it
    // falls off that. Rise and try the next slot, once; a second such slot keeps the item.
    // A fresh slot so left is set aside for a second try once the others are used.
    const double tool_height = toolPose().translation().z() - scene_.world().tableTop();
    if (why.empty() && !retried_high_set_down && tool_height > held_tool_height_m_ + config_.set_down_max_rise_m) {
      spdlog::debug("place: set down {:.3f} m above the table, picked at {:.3f} m: trying the next slot", tool_height,
                    held_tool_height_m_);
      retried_high_set_down = true;
      if (fresh) {
        set_aside_slots_.push_back(index);
        set_aside_now = index;
      }
      riseTo(scene_.world().tableTop() + held_tool_height_m_ + config_.approach_height_m);
      continue;
    }
    break;
  }
  if (!why.empty()) {
    // Never release over the table: the item would fall back into the pile and be
    // counted again. Take it out of the workcell beside the table instead.
    spdlog::debug("place: {}; taking the item off beside the table", why);
    phase_ = "taking an item that could not be placed off the table";
    const TableSpec& table = scene_.world().table();
    // 12 cm beyond the table's near edge, level with the staging point; never in a straight
    // line low over the table (it would sweep the pile and the arrangement area).
    const bool high = riseAsHighAsReachable();
    Eigen::Isometry3d X = X_BT() * arm_->forward(q_cmd_);
    X.translation().head<2>() = Eigen::Vector2d(table.centre.x() - 0.5 * table.size.x() - 0.12, config_.staging_B.y());
    // Far out over the pile the arm may not rise to the transfer height where it is, but it
    // can on the way in. Level at 12 cm, the held item can be dragged through the pile and a
    // finger can press an item into the table.
    Eigen::Isometry3d X_rising = X;
    X_rising.translation().z() = std::max(X.translation().z(), scene_.world().tableTop() + config_.transfer_height_m);
    const bool away =
        high && (moveLinear(X_rising, config_.transfer_speed).empty() || moveLinear(X, config_.transfer_speed).empty());
    if (!away) retract();
    const bool delivered = fingertipGap() > config_.empty_gap_m;
    setGripper(maxGripperOpening(), kFingerEffortMax);
    retract();
    setGripper(0.0, kFingerEffortMax);
    PlaceReport r;
    static_cast<ActionReport&>(r) =
        failed("place: " + why + "; the item was released beside the table", clock_s_ - start);
    r.delivered = delivered;
    return r;
  }
  // The fingers closed on nothing: the item slipped out on the way (back onto the table).
  PlaceReport r;
  r.delivered = fingertipGap() > config_.empty_gap_m;
  phase_ = "releasing in a slot";
  if (release_observer_) release_observer_();
  // Ease the grip before opening: an item set down on a corner, still tilted in the hand,
  // settles flat on the table between loose fingers instead of falling over as they open
  // and being dragged by a finger as the hand rises.
  setFingerEffort(config_.release_ease_effort_n);
  run(config_.release_ease_time_s);
  setGripper(std::min(maxGripperOpening(), fingertipGap() + config_.release_opening_margin_m), kFingerEffortMax);
  retract();
  setGripper(0.0, kFingerEffortMax);
  r.duration_s = clock_s_ - start;
  return r;
}

}  // namespace singulate::sim
