#include "sim/robot/arm_kinematics.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "common/error.h"

namespace singulate::sim {
namespace {

KDL::Frame toKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

Eigen::Isometry3d toEigen(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
  X.translation() << F.p.x(), F.p.y(), F.p.z();
  return X;
}

// Continuous joints get a finite range so the limited solver can handle them.
constexpr double kContinuousRange = 2.0 * M_PI;

}  // namespace

struct ArmKinematics::Impl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> ik_vel;
  std::unique_ptr<KDL::ChainJntToJacSolver> jacobian;
  KDL::JntArray q_min, q_max;
  std::vector<bool> continuous;  ///< per joint: no limits; its range is one turn either side of 0

  /// What a step does at a joint limit (see solve).
  enum class Limits {
    kHold,   ///< hold a joint the step pushes further out, and re-solve the step for the others
    kClamp,  ///< KDL's ChainIkSolverPos_NR_JL: take the whole step, then clamp to the limits
  };
  /// Newton-Raphson to `target` from q (in place) within the joint limits; true when it converged.
  /// Adds the iterations it took to `iterations`.
  bool solve(const KDL::Frame& target, KDL::JntArray& q, Limits limits, int& iterations) const;
};

namespace {
// A converging hold-limits solve takes at most ~35 iterations (≤ 10 for 99.9 % of an episode's
// solves); the clamping one converges linearly against a limit and can take hundreds.
constexpr int kMaxIterations = 100;
constexpr int kClampMaxIterations = 500;      // as NR_JL's
constexpr double kTwistTolerance = 1e-6;      // per twist component, m and rad (as NR_JL's)
constexpr double kSingularValueFloor = 1e-5;  // as KDL's ChainIkSolverVel_pinv
// A solve whose error has not fallen by 1 % in this many iterations has stalled and stops.
// Without that, an unreachable pose runs every solve, from every start, to its iteration limit,
// and most of the push planner's reach checks are such rejections. This window still solves every
// pose that running to the limits solves; a longer one changes slightly fewer solutions but costs
// more time.
constexpr int kStallIterations = 20;
constexpr double kStallGain = 0.99;

Eigen::Matrix<double, 6, 1> toEigen(const KDL::Twist& t) {
  Eigen::Matrix<double, 6, 1> v;
  v << t.vel.x(), t.vel.y(), t.vel.z(), t.rot.x(), t.rot.y(), t.rot.z();
  return v;
}
}  // namespace

// Newton-Raphson on KDL's forward kinematics and pseudo-inverse velocity solver, two ways:
// - Limits::kClamp is KDL's ChainIkSolverPos_NR_JL, operation for operation: the full
//   pseudo-inverse step, then clamping. Against a limit the part of the step it clamped away is
//   never made up, and it converges linearly: 0.4-3 ms per 4 mm waypoint instead of ~30 µs, for
//   many of an episode's waypoints (the shoulder lift sits on its lower limit near the robot's
//   side of the pile).
// - Limits::kHold holds a joint on a limit that the step pushes further out, and solves the step
//   again for the others, so the redundant arm still closes the whole pose error. A continuous
//   joint that leaves its ±2 pi range wraps back into (-pi, pi] instead of sticking at the end:
//   that range is ours (so the solver can handle the joint), not the robot's.
// Both stop early once the error has stalled (kStallIterations).
bool ArmKinematics::Impl::solve(const KDL::Frame& target, KDL::JntArray& q, Limits limits, int& iterations) const {
  const unsigned n = q.rows();
  KDL::Frame X;
  KDL::JntArray dq(n);
  KDL::Jacobian J(n);
  std::vector<bool> held(n);
  double best_error = std::numeric_limits<double>::infinity();
  int since_best = 0;
  const int max_iterations = limits == Limits::kHold ? kMaxIterations : kClampMaxIterations;
  for (int iteration = 0; iteration < max_iterations; ++iteration, ++iterations) {
    fk->JntToCart(q, X);
    const KDL::Twist error = KDL::diff(X, target);
    if (KDL::Equal(error, KDL::Twist::Zero(), kTwistTolerance)) return true;
    const double error_norm = toEigen(error).norm();
    if (error_norm < kStallGain * best_error) {
      best_error = error_norm;
      since_best = 0;
    } else if (++since_best == kStallIterations) {
      return false;
    }
    if (ik_vel->CartToJnt(q, error, dq) < KDL::SolverI::E_NOERROR) return false;  // as NR_JL
    bool any_held = false;
    for (unsigned j = 0; j < n && limits == Limits::kHold; ++j) {
      held[j] = !continuous[j] && ((q(j) <= q_min(j) && dq(j) < 0) || (q(j) >= q_max(j) && dq(j) > 0));
      any_held = any_held || held[j];
    }
    if (any_held) {
      jacobian->JntToJac(q, J);
      Eigen::Matrix<double, 6, Eigen::Dynamic> J_free = J.data;
      for (unsigned j = 0; j < n; ++j) {
        if (held[j]) J_free.col(j).setZero();
      }
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J_free, Eigen::ComputeThinU | Eigen::ComputeThinV);
      Eigen::VectorXd sigma_inv = svd.singularValues();
      for (Eigen::Index i = 0; i < sigma_inv.size(); ++i) {
        sigma_inv[i] = sigma_inv[i] < kSingularValueFloor ? 0.0 : 1.0 / sigma_inv[i];
      }
      dq.data = svd.matrixV() * sigma_inv.asDiagonal() * svd.matrixU().transpose() * toEigen(error);
      for (unsigned j = 0; j < n; ++j) {
        if (held[j]) dq(j) = 0.0;  // exactly: the next iteration's test needs it on the limit
      }
    }
    KDL::Add(q, dq, q);
    for (unsigned j = 0; j < n; ++j) {
      if (limits == Limits::kClamp || !continuous[j]) {
        q(j) = std::clamp(q(j), q_min(j), q_max(j));
      } else if (q(j) > q_max(j) || q(j) < q_min(j)) {
        q(j) = std::remainder(q(j), 2 * M_PI);  // a step from a far seed can be several turns
      }
    }
  }
  return false;
}

ArmKinematics::ArmKinematics(const RobotModel& model, const std::string& base_link, const std::string& tip_link)
    : impl_(std::make_unique<Impl>()) {
  if (!model.hasLink(base_link) || !model.hasLink(tip_link)) {
    throw InputError(model.name(), "chain", fmt::format("no link '{}' or '{}'", base_link, tip_link));
  }
  // Walk up from the tip to the base, then build the KDL segments base to tip.
  std::vector<int> joints;
  for (int link = model.linkIndex(tip_link); link != model.linkIndex(base_link);) {
    const int j = model.links()[static_cast<std::size_t>(link)].parent_joint;
    if (j < 0) throw InputError(model.name(), "chain", "'" + tip_link + "' is not below '" + base_link + "'");
    joints.push_back(j);
    link = model.joints()[static_cast<std::size_t>(j)].parent_link;
  }
  std::reverse(joints.begin(), joints.end());
  std::vector<double> lower, upper;
  for (int j : joints) {
    const JointSpec& spec = model.joints()[static_cast<std::size_t>(j)];
    const KDL::Frame X_PJ = toKdl(spec.X_PJ);
    // KDL joints rotate about an axis through the joint origin, both in the parent frame.
    const KDL::Vector axis_P = X_PJ.M * KDL::Vector(spec.axis_J.x(), spec.axis_J.y(), spec.axis_J.z());
    KDL::Joint joint(spec.name, KDL::Joint::None);
    if (spec.type == JointSpec::Type::kRevolute || spec.type == JointSpec::Type::kContinuous) {
      joint = KDL::Joint(spec.name, X_PJ.p, axis_P, KDL::Joint::RotAxis);
    } else if (spec.type == JointSpec::Type::kPrismatic) {
      joint = KDL::Joint(spec.name, X_PJ.p, axis_P, KDL::Joint::TransAxis);
    }
    impl_->chain.addSegment(KDL::Segment(model.links()[static_cast<std::size_t>(spec.child_link)].name, joint, X_PJ));
    if (spec.movable()) {
      joint_names_.push_back(spec.name);
      continuous_.push_back(!spec.hasLimits());
      lower.push_back(spec.hasLimits() ? spec.lower : -kContinuousRange);
      upper.push_back(spec.hasLimits() ? spec.upper : kContinuousRange);
    }
  }
  lower_ = Eigen::Map<Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
  upper_ = Eigen::Map<Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
  impl_->q_min.resize(static_cast<unsigned>(lower.size()));
  impl_->q_max.resize(static_cast<unsigned>(upper.size()));
  for (std::size_t i = 0; i < lower.size(); ++i) {
    impl_->q_min(static_cast<unsigned>(i)) = lower[i];
    impl_->q_max(static_cast<unsigned>(i)) = upper[i];
  }
  impl_->continuous = continuous_;
  impl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(impl_->chain);
  impl_->ik_vel = std::make_unique<KDL::ChainIkSolverVel_pinv>(impl_->chain);
  impl_->jacobian = std::make_unique<KDL::ChainJntToJacSolver>(impl_->chain);
}

ArmKinematics::~ArmKinematics() = default;

std::string whyTopDownPosesUnreachable(const ArmKinematics& arm, const Eigen::Isometry3d& X_TB,
                                       const std::vector<TopDownPose>& poses, double closing_yaw_rad,
                                       Eigen::VectorXd q_seed) {
  for (const TopDownPose& pose : poses) {
    Eigen::Isometry3d X_B = Eigen::Isometry3d::Identity();
    X_B.linear() = topDownToolRotation(closing_yaw_rad);
    X_B.translation() = pose.p_B;
    const IkResult ik = arm.inverse(X_TB * X_B, q_seed);
    if (!ik.ok) {
      return fmt::format("{} at ({:.3f}, {:.3f}, {:.3f}) m: {}", pose.name, pose.p_B.x(), pose.p_B.y(), pose.p_B.z(),
                         ik.reason);
    }
    q_seed = ik.q;
  }
  return {};
}

Eigen::Matrix3d topDownToolRotation(double closing_yaw_rad) {
  const Eigen::Vector3d x(0, 0, -1), y(std::cos(closing_yaw_rad), std::sin(closing_yaw_rad), 0);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return R;
}

Eigen::Isometry3d ArmKinematics::forward(const Eigen::VectorXd& q) const {
  KDL::JntArray jq(static_cast<unsigned>(q.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) jq(static_cast<unsigned>(i)) = q[i];
  KDL::Frame F;
  impl_->fk->JntToCart(jq, F);
  return toEigen(F);
}

IkResult ArmKinematics::inverse(const Eigen::Isometry3d& X_base_tip, const Eigen::VectorXd& q_seed) const {
  IkResult result;
  if (q_seed.size() != dof()) {
    result.reason = fmt::format("seed has {} joints, chain has {}", q_seed.size(), dof());
    return result;
  }
  const KDL::Frame target = toKdl(X_base_tip);
  // Seeds: the caller's, then mid-range and two fixed offsets, so results stay deterministic.
  std::vector<Eigen::VectorXd> seeds = {q_seed.cwiseMax(lower_).cwiseMin(upper_), 0.5 * (lower_ + upper_)};
  seeds.push_back(lower_ + 0.25 * (upper_ - lower_));
  seeds.push_back(lower_ + 0.75 * (upper_ - lower_));
  double best_error = std::numeric_limits<double>::infinity();
  // From each seed, holding limits first; where that fails, clamping from the same seed. Holding
  // a joint on its limit can trap a solve from a far seed that clamping escapes. The early stops
  // lose no pose that running to the limits solves.
  for (const Eigen::VectorXd& seed : seeds) {
    for (const Impl::Limits limits : {Impl::Limits::kHold, Impl::Limits::kClamp}) {
      KDL::JntArray q_out(static_cast<unsigned>(dof()));
      for (int i = 0; i < dof(); ++i) q_out(static_cast<unsigned>(i)) = seed[i];
      if (limits == Impl::Limits::kClamp) ++result.fallbacks;
      impl_->solve(target, q_out, limits, result.iterations);
      Eigen::VectorXd q(dof());
      for (int i = 0; i < dof(); ++i) q[i] = q_out(static_cast<unsigned>(i));
      const Eigen::Isometry3d X = forward(q);
      const double dp = (X.translation() - X_base_tip.translation()).norm();
      const double dr = Eigen::AngleAxisd(X.linear().transpose() * X_base_tip.linear()).angle();
      const bool within = ((q.array() >= lower_.array() - 1e-9) && (q.array() <= upper_.array() + 1e-9)).all();
      if (within && dp < 1e-3 && dr < 1e-2) {
        // A continuous joint takes the turn nearest the caller's seed: a solution from a fixed
        // seed a full turn away spun the forearm 2 pi between two 4 mm waypoints (lifts of 4-8 s).
        for (int i = 0; i < dof(); ++i) {
          if (!continuous_[static_cast<std::size_t>(i)]) continue;
          const double nearest = q_seed[i] + std::remainder(q[i] - q_seed[i], 2.0 * M_PI);
          if (nearest >= lower_[i] && nearest <= upper_[i]) q[i] = nearest;
        }
        result.ok = true;
        result.q = q;
        result.position_error_m = dp;
        result.rotation_error_rad = dr;
        return result;
      }
      if (dp + dr < best_error) {
        best_error = dp + dr;
        result.position_error_m = dp;
        result.rotation_error_rad = dr;
      }
    }
  }
  result.reason = fmt::format("unreachable: best solution misses by {:.1f} mm and {:.2f} rad",
                              1000 * result.position_error_m, result.rotation_error_rad);
  return result;
}

}  // namespace singulate::sim
