#pragma once
// A robot's kinematic tree read from URDF (through urdfdom) into plain structs:
// links with geometry and inertia, joints with origins, axes and limits. The
// model is read-only once built; world state (joint positions) lives elsewhere.
//
// Frames: each link L has its own URDF frame; a joint's origin is the pose of
// the child link frame in the parent link frame at zero joint position. The
// root link's frame is the robot base frame B.

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace singulate::sim {

struct Geometry {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full extents, metres (box)
  double radius = 0.0;                                 ///< metres (cylinder, sphere)
  double length = 0.0;                                 ///< metres along z (cylinder)
  std::filesystem::path mesh_path;                     ///< resolved path (mesh)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< geometry frame G in link frame L
};

struct VisualGeometry {
  Geometry geometry;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
};

struct Inertial {
  double mass = 0.0;                                       ///< kg
  Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();  ///< inertial frame (origin at the COM) in L
  Eigen::Matrix3d inertia_I = Eigen::Matrix3d::Zero();     ///< rotational inertia about the COM, in I, kg m^2
};

struct LinkSpec {
  std::string name;
  std::optional<Inertial> inertial;
  std::vector<VisualGeometry> visuals;
  std::vector<Geometry> collisions;
  int parent_joint = -1;           ///< index into RobotModel::joints(); -1 for the root
  std::vector<int> child_joints;
};

struct JointSpec {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< child frame in parent frame at q = 0
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();        ///< unit axis in the child (joint) frame
  double lower = 0.0, upper = 0.0;   ///< position limits, rad or m (unbounded for continuous)
  double effort = 0.0;               ///< N m or N
  double velocity = 0.0;             ///< rad/s or m/s
  double damping = 0.0;

  bool movable() const { return type != Type::kFixed; }
  bool hasLimits() const { return type == Type::kRevolute || type == Type::kPrismatic; }
};

class RobotModel {
 public:
  /// Reads and validates a URDF file. Throws InputError naming the file, the
  /// link or joint and what is wrong. Mesh paths resolve relative to the file.
  static RobotModel fromFile(const std::filesystem::path& path);
  /// Same, from URDF text; `source` names it in errors and `base_dir` resolves meshes.
  static RobotModel fromString(const std::string& urdf, const std::string& source,
                               const std::filesystem::path& base_dir = {});

  const std::string& name() const { return name_; }
  const std::vector<LinkSpec>& links() const { return links_; }
  const std::vector<JointSpec>& joints() const { return joints_; }
  int rootLink() const { return root_link_; }
  /// Index of a link or joint by name; throws std::out_of_range with the name.
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  bool hasLink(const std::string& name) const { return link_index_.count(name) > 0; }
  bool hasJoint(const std::string& name) const { return joint_index_.count(name) > 0; }
  int movableJointCount() const;
  /// Names of the links a joint moves: its child link and everything below it.
  /// Throws std::out_of_range for an unknown joint.
  std::set<std::string> linksMovedBy(const std::string& joint_name) const;

  /// Pose of every link frame in the base frame for the given joint positions
  /// (by joint name; joints not named are at 0). (links) poses, metres.
  std::vector<Eigen::Isometry3d> forwardKinematics(const std::map<std::string, double>& q) const;
  /// Pose of one link in the base frame.
  Eigen::Isometry3d linkPose(const std::string& link, const std::map<std::string, double>& q) const;

 private:
  std::string name_;
  std::vector<LinkSpec> links_;
  std::vector<JointSpec> joints_;
  int root_link_ = -1;
  std::vector<int> topological_joints_;  ///< joints ordered parent before child
  std::map<std::string, int> link_index_, joint_index_;
};

/// Pose of a joint's child frame relative to its parent frame at position q.
Eigen::Isometry3d jointTransform(const JointSpec& joint, double q);

}  // namespace singulate::sim
