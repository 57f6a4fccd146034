#include "sim/robot/robot_model.h"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include "common/error.h"
#include "common/file_io.h"

namespace singulate::sim {
namespace {

// Captures urdfdom's console messages so they can go into our error instead of stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> messages;
  std::vector<std::string> errors;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

bool finitePose(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
         std::isfinite(p.rotation.w);
}

Geometry convertGeometry(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const std::string& source,
                         const std::filesystem::path& base_dir, const std::string& where) {
  if (!g) throw InputError(source, where, "has no geometry");
  if (!finitePose(origin)) throw InputError(source, where, "has a non-finite origin");
  Geometry out;
  out.X_LG = toIsometry(origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      out.type = Geometry::Type::kBox;
      out.box_size = {b.dim.x, b.dim.y, b.dim.z};
      if (!(out.box_size.minCoeff() > 0) || !out.box_size.allFinite()) {
        throw InputError(source, where, fmt::format("box size must be positive, got {} {} {}", b.dim.x, b.dim.y, b.dim.z));
      }
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out.type = Geometry::Type::kCylinder;
      out.radius = c.radius;
      out.length = c.length;
      if (!(c.radius > 0 && c.length > 0 && std::isfinite(c.radius) && std::isfinite(c.length))) {
        throw InputError(source, where, fmt::format("cylinder radius and length must be positive, got {} and {}",
                                                    c.radius, c.length));
      }
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(*g);
      out.type = Geometry::Type::kSphere;
      out.radius = s.radius;
      if (!(s.radius > 0 && std::isfinite(s.radius))) {
        throw InputError(source, where, fmt::format("sphere radius must be positive, got {}", s.radius));
      }
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      out.type = Geometry::Type::kMesh;
      std::string file = m.filename;
      if (file.rfind("file://", 0) == 0) file = file.substr(7);
      if (file.rfind("package://", 0) == 0) {
        throw InputError(source, where, "package:// mesh URIs need ROS; use a path relative to the URDF: " + m.filename);
      }
      out.mesh_path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : base_dir / file;
      out.mesh_scale = {m.scale.x, m.scale.y, m.scale.z};
      if (!std::filesystem::exists(out.mesh_path)) {
        throw InputError(source, where, "mesh file not found: " + out.mesh_path.string());
      }
      if (!(out.mesh_scale.minCoeff() > 0) || !out.mesh_scale.allFinite()) {
        throw InputError(source, where, "mesh scale must be positive");
      }
      break;
    }
  }
  return out;
}

}  // namespace

RobotModel RobotModel::fromFile(const std::filesystem::path& path) {
  return fromString(readInputFile(path, "URDF file"), path.string(), path.parent_path());
}

RobotModel RobotModel::fromString(const std::string& urdf_text, const std::string& source,
                                  const std::filesystem::path& base_dir) {
  // urdfdom reports through a process-wide console handler: capture it under a lock.
  static std::mutex console_mutex;
  urdf::ModelInterfaceSharedPtr parsed;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(console_mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(urdf_text);
    } catch (const std::exception& e) {
      handler.messages.push_back(e.what());
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
    // urdfdom logs an element it cannot parse (a size of "nan", a bad number) as an error
    // and drops it, returning a model without that link's geometry: refuse such a file.
    if (parsed && !handler.errors.empty()) {
      throw InputError(source, "", "cannot parse URDF: " + handler.errors.front());
    }
  }
  if (!parsed) {
    std::string why = messages.empty() ? std::string("not a valid URDF document") : messages.back();
    throw InputError(source, "", "cannot parse URDF: " + why);
  }

  RobotModel model;
  model.name_ = parsed->getName();
  // Links in a deterministic order: depth-first from the root, children in URDF joint order.
  std::vector<urdf::LinkConstSharedPtr> order;
  std::vector<urdf::LinkConstSharedPtr> stack{parsed->getRoot()};
  while (!stack.empty()) {
    auto link = stack.back();
    stack.pop_back();
    order.push_back(link);
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it) stack.push_back(*it);
  }
  for (const auto& l : order) {
    LinkSpec spec;
    spec.name = l->name;
    const std::string where = "link '" + l->name + "'";
    if (l->inertial) {
      const auto& in = *l->inertial;
      if (!std::isfinite(in.mass) || in.mass < 0) {
        throw InputError(source, where, fmt::format("mass must be finite and non-negative, got {}", in.mass));
      }
      Inertial inertial;
      inertial.mass = in.mass;
      inertial.X_LI = toIsometry(in.origin);
      inertial.inertia_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!inertial.inertia_I.allFinite()) throw InputError(source, where, "inertia has non-finite entries");
      if (in.mass > 0) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertial.inertia_I);
        if (eig.eigenvalues().minCoeff() <= 0) {
          throw InputError(source, where, "inertia matrix must be positive definite");
        }
      }
      spec.inertial = inertial;
    }
    for (std::size_t i = 0; i < l->visual_array.size(); ++i) {
      const auto& v = l->visual_array[i];
      VisualGeometry vis;
      vis.geometry = convertGeometry(v->geometry, v->origin, source, base_dir, where + " visual " + std::to_string(i));
      if (v->material) {
        vis.rgba = {v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a};
        // Materials may be defined once at robot level and referenced by name.
        if (auto named = parsed->getMaterial(v->material_name); named && vis.rgba == Eigen::Vector4d(0, 0, 0, 0)) {
          vis.rgba = {named->color.r, named->color.g, named->color.b, named->color.a};
        }
      }
      spec.visuals.push_back(vis);
    }
    for (std::size_t i = 0; i < l->collision_array.size(); ++i) {
      const auto& c = l->collision_array[i];
      spec.collisions.push_back(
          convertGeometry(c->geometry, c->origin, source, base_dir, where + " collision " + std::to_string(i)));
    }
    model.link_index_[spec.name] = static_cast<int>(model.links_.size());
    model.links_.push_back(std::move(spec));
  }
  model.root_link_ = 0;

  // Joints in link order, so a joint's parent always comes before it.
  for (const auto& l : order) {
    const auto& j = l->parent_joint;
    if (!j) continue;
    const std::string where = "joint '" + j->name + "'";
    JointSpec spec;
    spec.name = j->name;
    spec.parent_link = model.linkIndex(j->parent_link_name);
    spec.child_link = model.linkIndex(j->child_link_name);
    if (!finitePose(j->parent_to_joint_origin_transform)) throw InputError(source, where, "has a non-finite origin");
    spec.X_PJ = toIsometry(j->parent_to_joint_origin_transform);
    switch (j->type) {
      case urdf::Joint::FIXED: spec.type = JointSpec::Type::kFixed; break;
      case urdf::Joint::REVOLUTE: spec.type = JointSpec::Type::kRevolute; break;
      case urdf::Joint::CONTINUOUS: spec.type = JointSpec::Type::kContinuous; break;
      case urdf::Joint::PRISMATIC: spec.type = JointSpec::Type::kPrismatic; break;
      default: throw InputError(source, where, "unsupported joint type (use fixed, revolute, continuous or prismatic)");
    }
    if (spec.movable()) {
      spec.axis_J = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      if (!spec.axis_J.allFinite() || spec.axis_J.norm() < 1e-9) throw InputError(source, where, "axis must be non-zero");
      spec.axis_J.normalize();
      if (!j->limits && spec.type != JointSpec::Type::kContinuous) throw InputError(source, where, "needs a <limit> element");
      if (j->limits) {
        spec.effort = j->limits->effort;
        spec.velocity = j->limits->velocity;
        // A joint move lasts |dq| / velocity: the velocity's lower end bounds its physics steps.
        if (!(spec.effort > 0 && spec.effort <= 1e5) || !(spec.velocity >= 1e-3 && spec.velocity <= 100)) {
          throw InputError(source, where,
                           fmt::format("effort must be in (0, 1e5] and velocity in [0.001, 100], got {} and {}",
                                       spec.effort, spec.velocity));
        }
        if (spec.hasLimits()) {
          spec.lower = j->limits->lower;
          spec.upper = j->limits->upper;
          if (!(std::abs(spec.lower) <= 100 && std::abs(spec.upper) <= 100)) {
            throw InputError(source, where,
                             fmt::format("limits must be in [-100, 100], got {} and {}", spec.lower, spec.upper));
          }
          if (!(spec.lower <= spec.upper)) {
            throw InputError(source, where, fmt::format("lower limit {} exceeds upper limit {}", spec.lower, spec.upper));
          }
        }
      }
      if (j->dynamics) {
        spec.damping = j->dynamics->damping;
        if (!(spec.damping >= 0 && spec.damping <= 1e3)) {
          throw InputError(source, where, fmt::format("damping must be in [0, 1000], got {}", spec.damping));
        }
      }
    }
    const int index = static_cast<int>(model.joints_.size());
    model.joint_index_[spec.name] = index;
    model.links_[spec.child_link].parent_joint = index;
    model.links_[spec.parent_link].child_joints.push_back(index);
    model.topological_joints_.push_back(index);
    model.joints_.push_back(std::move(spec));
  }
  return model;
}

int RobotModel::linkIndex(const std::string& name) const {
  auto it = link_index_.find(name);
  if (it == link_index_.end()) throw std::out_of_range("robot '" + name_ + "' has no link '" + name + "'");
  return it->second;
}

int RobotModel::jointIndex(const std::string& name) const {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end()) throw std::out_of_range("robot '" + name_ + "' has no joint '" + name + "'");
  return it->second;
}

int RobotModel::movableJointCount() const {
  int n = 0;
  for (const auto& j : joints_) n += j.movable() ? 1 : 0;
  return n;
}

std::set<std::string> RobotModel::linksMovedBy(const std::string& joint_name) const {
  std::set<std::string> moved;
  std::vector<int> open = {joints_[static_cast<std::size_t>(jointIndex(joint_name))].child_link};
  while (!open.empty()) {
    const LinkSpec& link = links_[static_cast<std::size_t>(open.back())];
    open.pop_back();
    moved.insert(link.name);
    for (int j : link.child_joints) open.push_back(joints_[static_cast<std::size_t>(j)].child_link);
  }
  return moved;
}

Eigen::Isometry3d jointTransform(const JointSpec& joint, double q) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (joint.type == JointSpec::Type::kRevolute || joint.type == JointSpec::Type::kContinuous) {
    motion.linear() = Eigen::AngleAxisd(q, joint.axis_J).toRotationMatrix();
  } else if (joint.type == JointSpec::Type::kPrismatic) {
    motion.translation() = q * joint.axis_J;
  }
  return joint.X_PJ * motion;
}

std::vector<Eigen::Isometry3d> RobotModel::forwardKinematics(const std::map<std::string, double>& q) const {
  std::vector<Eigen::Isometry3d> X_BL(links_.size(), Eigen::Isometry3d::Identity());
  for (int j : topological_joints_) {
    const JointSpec& joint = joints_[static_cast<std::size_t>(j)];
    auto it = q.find(joint.name);
    const double value = it == q.end() ? 0.0 : it->second;
    X_BL[static_cast<std::size_t>(joint.child_link)] =
        X_BL[static_cast<std::size_t>(joint.parent_link)] * jointTransform(joint, value);
  }
  return X_BL;
}

Eigen::Isometry3d RobotModel::linkPose(const std::string& link, const std::map<std::string, double>& q) const {
  return forwardKinematics(q)[static_cast<std::size_t>(linkIndex(link))];
}

}  // namespace singulate::sim
