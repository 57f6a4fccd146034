#include "sim/robot/robot_multibody.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include "common/error.h"
#include "sim/geometry/bullet_eigen.h"
#include "sim/geometry/mesh.h"

namespace singulate::sim {

struct RobotMultibody::Body {
  int root_link = -1;                 ///< URDF link whose frame is the body frame Lb
  int parent_body = -1;
  int joint = -1;                     ///< movable joint that moves this body (-1 for the base)
  double mass = 0.0;
  Eigen::Isometry3d X_Lb_I = Eigen::Isometry3d::Identity();  ///< principal inertial frame in Lb
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d::Zero();
  std::vector<int> links;             ///< URDF links merged into this body
};

namespace {

std::unique_ptr<btCollisionShape> makeShape(const Geometry& g) {
  switch (g.type) {
    case Geometry::Type::kBox:
      return std::make_unique<btBoxShape>(toBt(Eigen::Vector3d(0.5 * g.box_size)));
    case Geometry::Type::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, 0.5 * g.length));
    case Geometry::Type::kSphere:
      return std::make_unique<btSphereShape>(g.radius);
    case Geometry::Type::kMesh: {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const TriMesh& part : loadMeshFile(g.mesh_path)) {
        for (const auto& p : part.positions) {
          hull->addPoint(btVector3(p.x() * g.mesh_scale.x(), p.y() * g.mesh_scale.y(), p.z() * g.mesh_scale.z()), false);
        }
      }
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      return hull;
    }
  }
  return nullptr;
}

// Inertia of a set of (mass, X_frame_I, inertia_I) about their joint COM, in the frame.
void combineInertia(const std::vector<std::tuple<double, Eigen::Isometry3d, Eigen::Matrix3d>>& parts, double* mass,
                    Eigen::Vector3d* com, Eigen::Matrix3d* inertia) {
  *mass = 0.0;
  *com = Eigen::Vector3d::Zero();
  for (const auto& [m, X, I] : parts) {
    *mass += m;
    *com += m * X.translation();
  }
  if (*mass > 0) *com /= *mass;
  *inertia = Eigen::Matrix3d::Zero();
  for (const auto& [m, X, I] : parts) {
    const Eigen::Matrix3d R = X.linear();
    const Eigen::Vector3d d = X.translation() - *com;
    // Rotate into the frame, then shift to the combined COM (parallel-axis theorem).
    *inertia += R * I * R.transpose() + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
}

}  // namespace

RobotMultibody::RobotMultibody(const RobotModel& model, btMultiBodyDynamicsWorld* world,
                               const Eigen::Isometry3d& X_WB, const RobotBuildOptions& options,
                               const std::string& source)
    : model_(model), world_(world), options_(options) {
  const auto& links = model_.links();
  const auto& joints = model_.joints();

  // 1. Group links into bodies: a fixed joint keeps the child in its parent's body.
  link_body_.assign(links.size(), -1);
  std::vector<Eigen::Isometry3d> X_Lb_L(links.size(), Eigen::Isometry3d::Identity());
  bodies_.push_back(Body{});
  bodies_[0].root_link = model_.rootLink();
  link_body_[static_cast<std::size_t>(model_.rootLink())] = 0;
  bodies_[0].links.push_back(model_.rootLink());
  for (std::size_t j = 0; j < joints.size(); ++j) {  // joints are in parent-before-child order
    const JointSpec& joint = joints[j];
    const auto parent = static_cast<std::size_t>(joint.parent_link);
    const auto child = static_cast<std::size_t>(joint.child_link);
    const auto locked = options_.locked_joints.find(joint.name);
    if (joint.movable() && locked == options_.locked_joints.end()) {
      Body body;
      body.root_link = joint.child_link;
      body.parent_body = link_body_[parent];
      body.joint = static_cast<int>(j);
      link_body_[child] = static_cast<int>(bodies_.size());
      bodies_.push_back(body);
    } else {
      link_body_[child] = link_body_[parent];
      // A locked joint is a fixed joint at its locked position.
      const double q = locked == options_.locked_joints.end() ? 0.0 : locked->second;
      if (locked != options_.locked_joints.end()) locked_[joint.name] = q;
      X_Lb_L[child] = X_Lb_L[parent] * jointTransform(joint, q);
    }
    bodies_[static_cast<std::size_t>(link_body_[child])].links.push_back(joint.child_link);
  }

  // 2. Mass properties per body, diagonalised into a principal inertial frame.
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    Body& body = bodies_[b];
    std::vector<std::tuple<double, Eigen::Isometry3d, Eigen::Matrix3d>> parts;
    for (int l : body.links) {
      const auto& inertial = links[static_cast<std::size_t>(l)].inertial;
      if (inertial && inertial->mass > 0) {
        parts.emplace_back(inertial->mass, X_Lb_L[static_cast<std::size_t>(l)] * inertial->X_LI, inertial->inertia_I);
      }
    }
    Eigen::Vector3d com;
    Eigen::Matrix3d inertia;
    combineInertia(parts, &body.mass, &com, &inertia);
    if (b > 0 && body.mass <= 0) {
      throw InputError(source, "link '" + links[static_cast<std::size_t>(body.root_link)].name + "'",
                       "moves with joint '" + joints[static_cast<std::size_t>(body.joint)].name +
                           "' but has no mass (add an <inertial> with positive mass)");
    }
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d diagonal = Eigen::Vector3d::Zero();
    if (body.mass > 0) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
      R = eig.eigenvectors();
      if (R.determinant() < 0) R.col(2) = -R.col(2);
      diagonal = eig.eigenvalues();
    }
    body.X_Lb_I.linear() = R;
    body.X_Lb_I.translation() = com;
    body.inertia_diagonal = diagonal;
  }
  X_BodyI_L_.resize(links.size());
  for (std::size_t l = 0; l < links.size(); ++l) {
    X_BodyI_L_[l] = bodies_[static_cast<std::size_t>(link_body_[l])].X_Lb_I.inverse() * X_Lb_L[l];
  }

  // 3. The multibody: the base is fixed; its body frame is the base's inertial frame.
  const int num_links = static_cast<int>(bodies_.size()) - 1;
  multibody_ = new btMultiBody(num_links, bodies_[0].mass, toBt(bodies_[0].inertia_diagonal), true, false);
  const Eigen::Isometry3d X_W_I0 = X_WB * bodies_[0].X_Lb_I;
  multibody_->setBaseWorldTransform(toBt(X_W_I0));
  multibody_->setHasSelfCollision(options_.self_collision);
  for (int k = 0; k < num_links; ++k) {
    const Body& body = bodies_[static_cast<std::size_t>(k + 1)];
    const Body& parent = bodies_[static_cast<std::size_t>(body.parent_body)];
    const JointSpec& joint = joints[static_cast<std::size_t>(body.joint)];
    const Eigen::Isometry3d X_Lp_P = X_Lb_L[static_cast<std::size_t>(joint.parent_link)];
    const Eigen::Isometry3d X_Ip_J = parent.X_Lb_I.inverse() * X_Lp_P * joint.X_PJ;  // joint frame, q = 0
    const Eigen::Isometry3d X_Ic_J = body.X_Lb_I.inverse();                            // child body frame is J
    const Eigen::Quaterniond R_Ic_Ip(X_Ic_J.linear() * X_Ip_J.linear().transpose());
    const Eigen::Vector3d axis_Ic = X_Ic_J.linear() * joint.axis_J;
    const Eigen::Vector3d p_IpJ_Ip = X_Ip_J.translation();
    const Eigen::Vector3d p_JIc_Ic = -X_Ic_J.translation();
    const int parent_index = body.parent_body - 1;
    if (joint.type == JointSpec::Type::kPrismatic) {
      multibody_->setupPrismatic(k, body.mass, toBt(body.inertia_diagonal), parent_index, toBt(R_Ic_Ip), toBt(axis_Ic),
                                 toBt(p_IpJ_Ip), toBt(p_JIc_Ic), true);
    } else {
      multibody_->setupRevolute(k, body.mass, toBt(body.inertia_diagonal), parent_index, toBt(R_Ic_Ip), toBt(axis_Ic),
                                toBt(p_IpJ_Ip), toBt(p_JIc_Ic), true);
    }
    multibody_->getLink(k).m_jointDamping = joint.damping;
    joint_to_mb_link_[joint.name] = k;
  }
  multibody_->finalizeMultiDof();
  multibody_->setLinearDamping(0.0);
  multibody_->setAngularDamping(0.0);
  multibody_->setUseGyroTerm(true);
  world_->addMultiBody(multibody_);

  // 4. Colliders: one compound per body that has collision geometry.
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_p;
  multibody_->forwardKinematics(scratch_q, scratch_p);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    auto compound = std::make_unique<btCompoundShape>();
    for (int l : bodies_[b].links) {
      for (const Geometry& g : links[static_cast<std::size_t>(l)].collisions) {
        auto shape = makeShape(g);
        compound->addChildShape(toBt(X_BodyI_L_[static_cast<std::size_t>(l)] * g.X_LG), shape.get());
        shapes_.push_back(std::move(shape));
      }
    }
    if (compound->getNumChildShapes() == 0) continue;
    const int link_index = static_cast<int>(b) - 1;
    auto* collider = new btMultiBodyLinkCollider(multibody_, link_index);
    collider->setCollisionShape(compound.get());
    collider->setFriction(0.8);
    collider->setRestitution(0.0);
    if (link_index < 0) {
      collider->setWorldTransform(multibody_->getBaseWorldTransform());
      // The base is fixed: static, it joins no island (with the unused joints locked it holds
      // the torso, head and left arm, and its box covers the pile).
      collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      multibody_->setBaseCollider(collider);
    } else {
      collider->setWorldTransform(multibody_->getLink(link_index).m_cachedWorldTransform);
      multibody_->getLink(link_index).m_collider = collider;
    }
    world_->addCollisionObject(collider, options_.collision_group, options_.collision_mask);
    colliders_.push_back(collider);
    shapes_.push_back(std::move(compound));
  }

  // 5. Motors hold every movable joint; limit constraints keep revolute/prismatic joints in range.
  motors_.assign(static_cast<std::size_t>(num_links), nullptr);
  joint_effort_.assign(static_cast<std::size_t>(num_links), 0.0);
  for (int k = 0; k < num_links; ++k) {
    const JointSpec& joint = joints[static_cast<std::size_t>(bodies_[static_cast<std::size_t>(k + 1)].joint)];
    joint_effort_[static_cast<std::size_t>(k)] = joint.effort;
    auto* motor = new btMultiBodyJointMotor(multibody_, k, 0.0, joint.effort * options_.time_step);
    motor->setPositionTarget(0.0, options_.motor_kp);
    motor->setVelocityTarget(0.0, options_.motor_kd);
    world_->addMultiBodyConstraint(motor);
    motors_[static_cast<std::size_t>(k)] = motor;
    constraints_.push_back(motor);
    if (joint.hasLimits()) {
      auto* limit = new btMultiBodyJointLimitConstraint(multibody_, k, joint.lower, joint.upper);
      world_->addMultiBodyConstraint(limit);
      constraints_.push_back(limit);
    }
  }
}

RobotMultibody::~RobotMultibody() {
  for (void* c : constraints_) {
    auto* constraint = static_cast<btMultiBodyConstraint*>(c);
    world_->removeMultiBodyConstraint(constraint);
    delete constraint;
  }
  for (btCollisionObject* c : colliders_) {
    world_->removeCollisionObject(c);
    delete c;
  }
  world_->removeMultiBody(multibody_);
  delete multibody_;
}

int RobotMultibody::movableIndex(const std::string& joint) const {
  auto it = joint_to_mb_link_.find(joint);
  if (it == joint_to_mb_link_.end()) {
    throw std::out_of_range("robot '" + model_.name() + "' has no movable joint '" + joint + "'");
  }
  return it->second;
}

void RobotMultibody::resetJoints(const std::map<std::string, double>& q) {
  for (const auto& [name, value] : q) {
    if (locked_.count(name)) continue;  // fixed at build time
    const int k = movableIndex(name);
    multibody_->setJointPos(k, value);
    multibody_->setJointVel(k, 0.0);
    motors_[static_cast<std::size_t>(k)]->setPositionTarget(value, options_.motor_kp);
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_p;
  multibody_->forwardKinematics(scratch_q, scratch_p);
  multibody_->updateCollisionObjectWorldTransforms(scratch_q, scratch_p);
}

void RobotMultibody::setJointTargets(const std::map<std::string, double>& q) {
  for (const auto& [name, value] : q) {
    if (locked_.count(name)) throw std::invalid_argument("joint '" + name + "' is locked");
    motors_[static_cast<std::size_t>(movableIndex(name))]->setPositionTarget(value, options_.motor_kp);
  }
}

double RobotMultibody::jointPosition(const std::string& joint) const {
  if (auto it = locked_.find(joint); it != locked_.end()) return it->second;
  return multibody_->getJointPos(movableIndex(joint));
}

void RobotMultibody::setJointEffortLimit(const std::string& joint, double effort) {
  const int k = movableIndex(joint);
  motors_[static_cast<std::size_t>(k)]->setMaxAppliedImpulse(effort * options_.time_step);
}

void RobotMultibody::compensateGravity(double gravity) {
  for (int k = 0; k < multibody_->getNumLinks(); ++k) {
    multibody_->addLinkForce(k, btVector3(0, 0, multibody_->getLinkMass(k) * gravity));
  }
}

std::vector<Eigen::Isometry3d> RobotMultibody::linkPoses() const {
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_p;
  multibody_->forwardKinematics(scratch_q, scratch_p);
  std::vector<Eigen::Isometry3d> X_WL(model_.links().size());
  for (std::size_t l = 0; l < X_WL.size(); ++l) {
    const int b = link_body_[l];
    const btTransform X_W_I =
        b == 0 ? multibody_->getBaseWorldTransform() : multibody_->getLink(b - 1).m_cachedWorldTransform;
    X_WL[l] = toEigen(X_W_I) * X_BodyI_L_[l];
  }
  return X_WL;
}

Eigen::Isometry3d RobotMultibody::linkPose(const std::string& link) const {
  return linkPoses()[static_cast<std::size_t>(model_.linkIndex(link))];
}

bool RobotMultibody::owns(const btCollisionObject* object) const {
  return std::find(colliders_.begin(), colliders_.end(), object) != colliders_.end();
}

std::string RobotMultibody::linkNameOf(const btCollisionObject* object) const {
  const auto* collider = btMultiBodyLinkCollider::upcast(object);
  if (collider == nullptr || !owns(object)) return {};
  const Body& body = bodies_[static_cast<std::size_t>(collider->m_link + 1)];
  return model_.links()[static_cast<std::size_t>(body.root_link)].name;
}

}  // namespace singulate::sim
