// Peer benchmark: the same table-top work in our Bullet world and in MuJoCo 2.2.2, in one process,
// printed as a Markdown report. Not a Google Benchmark: a plain run, like registration_accuracy.
//
// The work: twelve items of the shipped library (paper_a's mix) dropped 5 mm onto the table in a
// fixed layout, three of them stacked on others, and settled for 2 s; then a kinematic box finger
// pushes one box 4 cm at 8 cm/s into its neighbour, and the pile settles for 1 s more. Physics
// steps at 240 Hz. The report gives the CPU time of building each world and of each phase, per
// step and in all (medians over repetitions, the engines interleaved), their ratio, and whether
// the outcomes agree: each item's rest pose after settling and the pushed item's displacement.
//
// Bullet is our World with its scenario defaults (PhysicsConfig, TableSpec). MuJoCo gets the same
// shapes, masses, inertias, friction and damping, read from that World's bodies:
//   - each convex hull an item's collision uses (one, or one per part) is a mesh geom of its
//     points (MuJoCo collides the convex hull of a mesh's vertices), or a box geom where the hull
//     is an axis-aligned box; each grown by Bullet's 1 mm hull margin, which Bullet adds to the
//     hull's surface;
//   - the body's mass and principal inertia are Bullet's (its inertia is the bounding box's), the
//     centre of mass at the mesh origin, as in Bullet;
//   - every geom pair is an explicit contact pair with Bullet's combined friction (the product of
//     the two bodies' coefficients; MuJoCo would take the larger), condim 3;
//   - Bullet's per-second damping fractions become per-dof damping (-ln(1 - d) times the mass or
//     principal inertia);
//   - the table is a plane at the table top (a box table would touch mesh geoms at one point);
//   - the finger, a kinematic box in Bullet, is a 100 kg body on a slide joint whose position and
//     velocity are set every step;
//   - the solver is MuJoCo's default (Newton, pyramidal cone) capped at Bullet's 10 iterations;
//     everything else is MuJoCo's default.
// --variants adds rows for other settings of either engine, to show where the cost goes.
//
//   mujoco_peer_bench [--repetitions N] [--variants] [--mjcf FILE]
#include <mujoco/mujoco.h>
// btBoxShape's inline getPlane trips GCC's maybe-uninitialized check inside Bullet's headers.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <fmt/format.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"
#include "sim/geometry/bullet_eigen.h"
#include "sim/objects/item_type.h"
#include "sim/world/world.h"

namespace singulate::sim {
namespace {

// ---------------------------------------------------------------- the work

constexpr double kDropClearance = 0.005;  // m between an item's underside and its support at the start
constexpr double kSettleTime_s = 2.0;
constexpr double kPushDistance = 0.04;    // m the finger travels
constexpr double kPushSpeed = 0.08;       // m/s
constexpr double kAfterPushTime_s = 1.0;  // the finger holds still while the pile settles
constexpr int kPushedItem = 12;           // 1-based item id
const Eigen::Vector3d kPushDirection_B(-1, 0, 0);
const Eigen::Vector3d kFingerHalfExtents(0.005, 0.01, 0.02);  // m, box frame F aligned with B
constexpr double kFingerFriction = 0.8;                       // the PR2 finger links' friction in our robot model
constexpr double kFingerGap = 0.002;                          // m from the pushed item's margin to the finger's face
constexpr double kFingerLift = 0.005;                         // m between the table top and the finger's underside

const Eigen::Vector2d kPileCentre(0.6, -0.15);  // paper_a's pile centre, base frame, m

/// One item of the layout: its type and its pose at the start (at rest, kDropClearance up).
struct Drop {
  const ItemType* type = nullptr;
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
};

// The twelve items of paper_a in a fixed layout, 5-17 mm apart, three stacked on others.
// Every mesh is symmetric about its z = 0 plane, so half its z extent is its half-height.
std::vector<Drop> pileLayout(ItemLibrary& library, const TableSpec& table) {
  struct Spec {
    const char* type;
    double x, y, yaw_rad;  // centre relative to kPileCentre, m
    int on;                // 1-based id of the item it is stacked on, 0 for the table
  };
  const Spec specs[] = {
      {"box_blocks", -0.080, 0.075, 0.0, 0}, {"box_checker", -0.080, 0.075, 0.35, 1},
      {"can_checker", 0.005, 0.075, 0.0, 0}, {"can_checker", 0.060, 0.075, 0.0, 0},
      {"box_stripes", -0.085, 0.0, 0.0, 0},  {"cube_dots", -0.085, 0.0, 0.5, 5},
      {"toy_cross", 0.0, 0.0, 0.2, 0},       {"toiletry_tube", 0.0, 0.0, 0.6, 7},
      {"toy_ring", 0.080, 0.0, 0.0, 0},      {"toy_l", -0.080, -0.075, 0.0, 0},
      {"cube_dots", -0.010, -0.075, 0.0, 0}, {"box_checker", 0.060, -0.075, 0.0, 0},
  };
  std::vector<Drop> drops;
  std::vector<double> top_z;  // top of each item at the start, m
  for (const Spec& s : specs) {
    Drop d;
    d.type = &library.get(s.type);
    const double half_height = 0.5 * d.type->extents.z();
    const double support_z = s.on == 0 ? table.height : top_z.at(static_cast<std::size_t>(s.on - 1));
    d.X_BM.linear() = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    d.X_BM.translation() =
        Eigen::Vector3d(kPileCentre.x() + s.x, kPileCentre.y() + s.y, support_z + kDropClearance + half_height);
    top_z.push_back(d.X_BM.translation().z() + half_height);
    drops.push_back(d);
  }
  return drops;
}

/// The finger's pose X_BF (box centre) after it has travelled `travelled` metres.
Eigen::Isometry3d fingerPose(const std::vector<Drop>& drops, const TableSpec& table, double item_margin,
                             double travelled) {
  const Drop& pushed = drops.at(kPushedItem - 1);
  const double face_x = pushed.X_BM.translation().x() + 0.5 * pushed.type->extents.x() + item_margin + kFingerGap;
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
  X_BF.translation() = Eigen::Vector3d(face_x + kFingerHalfExtents.x(), pushed.X_BM.translation().y(),
                                       table.height + kFingerLift + kFingerHalfExtents.z()) +
                       travelled * kPushDirection_B;
  return X_BF;
}

int stepsOf(double seconds, double time_step) { return static_cast<int>(std::lround(seconds / time_step)); }

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// True when the points are the eight corners of their bounding box (and nothing else); sets its
/// centre and half extents.
bool isAxisAlignedBox(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* centre, Eigen::Vector3d* half) {
  constexpr double kTolerance = 1e-7;  // m; the meshes are written with 6 decimals
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  std::set<int> corners;
  for (const auto& p : points) {
    int corner = 0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(p[k] - box.max()[k]) < kTolerance)
        corner |= 1 << k;
      else if (std::abs(p[k] - box.min()[k]) >= kTolerance)
        return false;
    }
    corners.insert(corner);
  }
  *centre = box.center();
  *half = 0.5 * box.sizes();
  return corners.size() == 8;
}

// ---------------------------------------------------------------- one run's results

/// CPU seconds of each phase and what the world looked like after it.
struct RunResult {
  double build_s = 0, settle_s = 0, push_s = 0, after_s = 0;  // CPU seconds
  std::vector<Eigen::Isometry3d> settled_X_BM;                // (items) poses after settling, base frame
  std::vector<Eigen::Isometry3d> final_X_BM;                  // (items) poses at the end
  double settled_max_speed = 0;                               // m/s, fastest item after settling
  // Filled on probe runs only (counting costs time): means per step.
  double contacts_settle = 0, contacts_push = 0;                    // contact points
  double constraint_rows_settle = 0, constraint_rows_push = 0;      // MuJoCo's nefc
  double solver_iterations_settle = 0, solver_iterations_push = 0;  // MuJoCo's Newton/PGS iterations
  int asleep_end = -1;                                              // Bullet items asleep at the end
  double total() const { return build_s + settle_s + push_s + after_s; }
};

/// Which engine and settings a run uses.
struct EngineSetup {
  enum class Engine { kBullet, kMujoco };
  Engine engine = Engine::kBullet;
  std::string name;                ///< setting in words, for the report
  PhysicsConfig physics;           ///< Bullet's settings
  double bullet_residual = 0;      ///< Bullet: solver stops below this residual (0: all iterations)
  std::string mjcf;                ///< MuJoCo's model
};

// ---------------------------------------------------------------- Bullet

/// A kinematic box in a World's Bullet world: moved by pose, with the velocity Bullet infers from
/// the pose change over a step, touching everything with kFingerFriction.
class KinematicFinger {
 public:
  KinematicFinger(World& world, const Eigen::Isometry3d& X_BF) : world_(world), shape_(toBtHalf(kFingerHalfExtents)) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, &shape_);
    info.m_startWorldTransform = toBt(X_BF);
    info.m_friction = kFingerFriction;
    info.m_restitution = 0.0;
    body_ = std::make_unique<btRigidBody>(info);
    body_->setCollisionFlags(body_->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body_->setActivationState(DISABLE_DEACTIVATION);
    world_.bullet()->addRigidBody(body_.get());
  }
  ~KinematicFinger() { world_.bullet()->removeRigidBody(body_.get()); }
  KinematicFinger(const KinematicFinger&) = delete;
  KinematicFinger& operator=(const KinematicFinger&) = delete;

  /// Sets the pose the next step ends at.
  void moveTo(const Eigen::Isometry3d& X_BF) { body_->setWorldTransform(toBt(X_BF)); }

 private:
  static btVector3 toBtHalf(const Eigen::Vector3d& h) { return btVector3(h.x(), h.y(), h.z()); }
  World& world_;
  btBoxShape shape_;  // a box's margin lies inside its extents
  std::unique_ptr<btRigidBody> body_;
};

/// The Bullet body of item `id`. World adds the floor and the table first and the items after
/// them in order; the body's mass and pose are checked against the item's.
btRigidBody& itemBody(World& world, int id) {
  btCollisionObjectArray& objects = world.bullet()->getCollisionObjectArray();
  const int index = 1 + id;
  btRigidBody* body = index < objects.size() ? btRigidBody::upcast(objects[index]) : nullptr;
  const double mass = world.itemType(id).mass;
  if (!body || std::abs(body->getInvMass() * mass - 1.0) > 1e-9 ||
      !toEigen(body->getWorldTransform()).isApprox(world.item(id).X_BM, 1e-12)) {
    throw std::logic_error(fmt::format("collision object {} is not item {} ({})", index, id, world.itemType(id).name));
  }
  return *body;
}

int bulletContactPoints(World& world) {
  btDispatcher* dispatcher = world.bullet()->getDispatcher();
  int n = 0;
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i)
    n += dispatcher->getManifoldByIndexInternal(i)->getNumContacts();
  return n;
}

RunResult runBullet(const PhysicsConfig& physics, double residual, const TableSpec& table,
                    const std::vector<Drop>& drops, double item_margin, bool probe) {
  RunResult r;
  const double dt = physics.time_step;
  const int settle_steps = stepsOf(kSettleTime_s, dt), push_steps = stepsOf(kPushDistance / kPushSpeed, dt),
            after_steps = stepsOf(kAfterPushTime_s, dt);

  double t = cpuSeconds();
  World world(physics, table);
  for (const Drop& d : drops) world.addItem(*d.type, d.X_BM);
  world.bullet()->getSolverInfo().m_leastSquaresResidualThreshold = residual;
  KinematicFinger finger(world, fingerPose(drops, table, item_margin, 0.0));
  r.build_s = cpuSeconds() - t;

  // Settle.
  t = cpuSeconds();
  for (int i = 0; i < settle_steps; ++i) {
    world.step();
    if (probe) r.contacts_settle += bulletContactPoints(world);
  }
  r.settle_s = cpuSeconds() - t;
  for (const ItemState& s : world.items()) {
    r.settled_X_BM.push_back(s.X_BM);
    r.settled_max_speed = std::max(r.settled_max_speed, s.v_B.norm());
  }

  // Push: each step ends with the finger one step further along.
  t = cpuSeconds();
  for (int i = 0; i < push_steps; ++i) {
    finger.moveTo(fingerPose(drops, table, item_margin, kPushSpeed * dt * (i + 1)));
    world.step();
    if (probe) r.contacts_push += bulletContactPoints(world);
  }
  r.push_s = cpuSeconds() - t;

  // Settle with the finger still.
  t = cpuSeconds();
  world.step(after_steps);
  r.after_s = cpuSeconds() - t;
  for (const ItemState& s : world.items()) r.final_X_BM.push_back(s.X_BM);

  if (probe) {
    r.contacts_settle /= settle_steps;
    r.contacts_push /= push_steps;
    r.asleep_end = 0;
    for (const ItemState& s : world.items()) r.asleep_end += s.sleeping;
  }
  return r;
}

// ---------------------------------------------------------------- the same items for MuJoCo

/// An item as Bullet simulates it, in the terms MuJoCo needs.
struct PeerItem {
  std::string type;
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();  ///< start pose, base frame
  double mass = 0;                                         ///< kg
  Eigen::Vector3d inertia_M = Eigen::Vector3d::Zero();     ///< principal moments about the origin of M, kg m^2
  double friction = 0, rolling_friction = 0;               ///< Bullet's coefficients (rolling: metres)
  double linear_damping = 0, angular_damping = 0;          ///< fraction of velocity lost per second
  double margin = 0;                                       ///< m Bullet adds to each hull's surface
  std::vector<std::vector<Eigen::Vector3d>> hulls_M;       ///< point sets of the convex hulls, frame M, m
};

// Reads each item's physical model from a World built with `drops`.
std::vector<PeerItem> peerItems(const PhysicsConfig& physics, const TableSpec& table, const std::vector<Drop>& drops) {
  World world(physics, table);
  for (const Drop& d : drops) world.addItem(*d.type, d.X_BM);
  std::vector<PeerItem> items;
  for (int id = 1; id <= world.itemCount(); ++id) {
    const btRigidBody& body = itemBody(world, id);
    const ItemType& type = world.itemType(id);
    PeerItem p;
    p.type = type.name;
    p.X_BM = world.item(id).X_BM;
    p.mass = 1.0 / body.getInvMass();
    p.inertia_M = toEigen(body.getLocalInertia());
    p.friction = body.getFriction();
    p.rolling_friction = body.getRollingFriction();
    p.linear_damping = body.getLinearDamping();
    p.angular_damping = body.getAngularDamping();
    const btCollisionShape* shape = body.getCollisionShape();
    const auto* compound = dynamic_cast<const btCompoundShape*>(shape);
    p.margin = compound ? compound->getChildShape(0)->getMargin() : shape->getMargin();
    // The hulls as World builds them: one of every part's points, or one per part.
    const auto points = [](const TriMesh& part, std::vector<Eigen::Vector3d>* out) {
      for (const auto& v : part.positions) out->push_back(v.cast<double>());
    };
    if (type.collision == ItemType::Collision::kConvexHull || type.parts.size() == 1) {
      p.hulls_M.emplace_back();
      for (const TriMesh& part : type.parts) points(part, &p.hulls_M.back());
    } else {
      for (const TriMesh& part : type.parts) points(part, &p.hulls_M.emplace_back());
    }
    items.push_back(std::move(p));
  }
  return items;
}

/// MuJoCo settings beyond the shared physical model.
struct MujocoOptions {
  std::string solver = "Newton";
  int iterations = 10;
  std::string cone = "pyramidal";
  int condim = 3;                ///< 3: sliding friction; 6: also torsional and rolling, at Bullet's values
  bool multiccd = false;         ///< several contacts per convex pair (MuJoCo's mjENBL_MULTICCD)
  bool boxes_as_meshes = false;  ///< box-shaped hulls as mesh geoms, not box geoms
  bool explicit_pairs = true;    ///< product friction on explicit pairs; else MuJoCo's own pairs and max rule
};

std::string numbers(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += fmt::format("{}{:.9g}", i ? " " : "", v[i]);
  return s;
}

// The MJCF of the work: table plane, items, finger on its slide joint, and the contact pairs.
std::string mjcf(const std::vector<PeerItem>& items, const PhysicsConfig& physics, const TableSpec& table,
                 const Eigen::Isometry3d& X_BF0, const MujocoOptions& o) {
  struct Geom {
    std::string name;
    int body;  // 0 table, 1.. items, -1 finger
    double friction, rolling_friction;
  };
  std::vector<Geom> geoms;
  std::string assets, bodies;
  geoms.push_back({"table", 0, table.friction, 0.0});
  for (std::size_t i = 0; i < items.size(); ++i) {
    const PeerItem& it = items[i];
    const int id = static_cast<int>(i) + 1;
    const Eigen::Quaterniond q(it.X_BM.linear());
    const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
    const Eigen::Vector3d p = it.X_BM.translation();
    bodies += fmt::format("    <body name=\"item{}\" pos=\"{}\" quat=\"{}\">\n      <freejoint/>\n", id,
                          numbers(p.data(), 3), numbers(quat, 4));
    bodies += fmt::format("      <inertial pos=\"0 0 0\" mass=\"{:.9g}\" diaginertia=\"{}\"/>\n", it.mass,
                          numbers(it.inertia_M.data(), 3));
    for (std::size_t k = 0; k < it.hulls_M.size(); ++k) {
      const std::string name = fmt::format("item{}_{}", id, k);
      const std::string friction =
          o.explicit_pairs ? "" : fmt::format(" friction=\"{:.9g} 0.005 0.0001\"", it.friction);
      Eigen::Vector3d centre, half;
      if (!o.boxes_as_meshes && isAxisAlignedBox(it.hulls_M[k], &centre, &half)) {
        const Eigen::Vector3d size = half.array() + it.margin;
        bodies += fmt::format("      <geom name=\"{}\" type=\"box\" pos=\"{}\" size=\"{}\"{}/>\n", name,
                              numbers(centre.data(), 3), numbers(size.data(), 3), friction);
      } else {
        // Grown by the margin along each axis of the hull's bounding box: exact for boxes and
        // upright prisms, within a fraction of the margin for the ring's wedges.
        Eigen::AlignedBox3d box;
        for (const auto& v : it.hulls_M[k]) box.extend(v);
        const Eigen::Array3d scale = (0.5 * box.sizes().array() + it.margin) / (0.5 * box.sizes().array());
        std::string vertices;
        std::set<std::array<double, 3>> seen;
        for (const auto& v : it.hulls_M[k]) {
          const Eigen::Vector3d g = box.center() + ((v - box.center()).array() * scale).matrix();
          if (!seen.insert({g.x(), g.y(), g.z()}).second) continue;
          if (!vertices.empty()) vertices += ' ';
          vertices += numbers(g.data(), 3);
        }
        assets += fmt::format("    <mesh name=\"{}\" vertex=\"{}\"/>\n", name, vertices);
        bodies += fmt::format("      <geom name=\"{}\" type=\"mesh\" mesh=\"{}\"{}/>\n", name, name, friction);
      }
      geoms.push_back({name, id, it.friction, it.rolling_friction});
    }
    bodies += "    </body>\n";
  }
  geoms.push_back({"finger", -1, kFingerFriction, 0.0});
  const Eigen::Vector3d pf = X_BF0.translation();
  const Eigen::Vector3d axis = kPushDirection_B;
  bodies += fmt::format(
      "    <body name=\"finger\" pos=\"{}\">\n      <joint name=\"finger\" type=\"slide\" axis=\"{}\"/>\n"
      "      <inertial pos=\"0 0 0\" mass=\"100\" diaginertia=\"1 1 1\"/>\n"
      "      <geom name=\"finger\" type=\"box\" size=\"{}\" friction=\"{:.9g} 0.005 0.0001\"/>\n    </body>\n",
      numbers(pf.data(), 3), numbers(axis.data(), 3), numbers(kFingerHalfExtents.data(), 3), kFingerFriction);

  // Bullet's combinations: friction the product, rolling and spinning r_a mu_b + r_b mu_a.
  std::string pairs;
  if (o.explicit_pairs) {
    for (std::size_t a = 0; a < geoms.size(); ++a) {
      for (std::size_t b = a + 1; b < geoms.size(); ++b) {
        const Geom &ga = geoms[a], &gb = geoms[b];
        if (ga.body == gb.body) continue;
        if (ga.body <= 0 && gb.body <= 0) continue;  // the table and the finger never meet
        const double mu = ga.friction * gb.friction;
        const double roll = ga.rolling_friction * gb.friction + gb.rolling_friction * ga.friction;
        pairs += fmt::format(
            "    <pair geom1=\"{}\" geom2=\"{}\" condim=\"{}\" friction=\"{:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\"/>\n",
            ga.name, gb.name, o.condim, mu, mu, roll, roll, roll);
      }
    }
  }

  const Eigen::Vector3d table_top(table.centre.x(), table.centre.y(), table.height);
  std::string xml;
  xml += "<mujoco model=\"singulate_peer\">\n  <compiler angle=\"radian\"/>\n";
  xml += fmt::format(
      "  <option timestep=\"{:.17g}\" gravity=\"0 0 {:.9g}\" solver=\"{}\" iterations=\"{}\" cone=\"{}\" "
      "collision=\"{}\">\n    <flag multiccd=\"{}\"/>\n  </option>\n",
      physics.time_step, -physics.gravity, o.solver, o.iterations, o.cone, o.explicit_pairs ? "predefined" : "all",
      o.multiccd ? "enable" : "disable");
  // Room for the largest variant (condim 6: ~90 contacts of 10 rows each); mjData holds an
  // njmax x njmax matrix, so a larger bound costs memory and build time.
  xml += "  <size njmax=\"1200\" nconmax=\"250\"/>\n";
  xml += "  <asset>\n" + assets + "  </asset>\n  <worldbody>\n";
  xml += fmt::format("    <geom name=\"table\" type=\"plane\" pos=\"{}\" size=\"{:.9g} {:.9g} 0.01\"{}/>\n",
                     numbers(table_top.data(), 3), 0.5 * table.size.x(), 0.5 * table.size.y(),
                     o.explicit_pairs ? "" : fmt::format(" friction=\"{:.9g} 0.005 0.0001\"", table.friction));
  xml += bodies + "  </worldbody>\n";
  if (o.explicit_pairs) xml += "  <contact>\n" + pairs + "  </contact>\n";
  if (!o.explicit_pairs) {
    // MuJoCo's own pairs would include the finger and the table; they never meet here.
    xml += "  <contact>\n    <exclude body1=\"world\" body2=\"finger\"/>\n  </contact>\n";
  }
  xml += "</mujoco>\n";
  return xml;
}

// ---------------------------------------------------------------- MuJoCo

std::vector<std::string>& mujocoWarnings() {
  static std::vector<std::string> warnings;
  return warnings;
}
void recordMujocoWarning(const char* message) { mujocoWarnings().emplace_back(message); }

/// Compiles an MJCF string through MuJoCo's virtual file system. Throws on a compile error.
mjModel* loadMjcf(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of fixed-size name tables
  mj_defaultVFS(vfs.get());
  const char* file = "singulate_peer.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot make a VFS file for the model");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo cannot compile the model: ") + error);
  return m;
}

Eigen::Isometry3d freeJointPose(const mjModel* m, const mjData* d, int body) {
  const mjtNum* q = d->qpos + m->jnt_qposadr[m->body_jntadr[body]];  // x y z qw qx qy qz
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  X.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return X;
}

RunResult runMujoco(const std::string& xml, const std::vector<PeerItem>& items, bool probe) {
  RunResult r;
  double t = cpuSeconds();
  mjModel* m = loadMjcf(xml);
  mjData* d = mj_makeData(m);
  // Bullet's damping, v *= (1 - c)^dt, as the force -(-ln(1 - c)) m v per dof; a free joint's
  // angular dofs are in the body frame, whose axes are the principal axes here.
  std::vector<int> bodies;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int body = mj_name2id(m, mjOBJ_BODY, fmt::format("item{}", i + 1).c_str());
    const int dof = m->jnt_dofadr[m->body_jntadr[body]];
    for (int k = 0; k < 3; ++k) {
      m->dof_damping[dof + k] = -std::log(1.0 - items[i].linear_damping) * items[i].mass;
      m->dof_damping[dof + 3 + k] = -std::log(1.0 - items[i].angular_damping) * items[i].inertia_M[k];
    }
    bodies.push_back(body);
  }
  const int finger = mj_name2id(m, mjOBJ_JOINT, "finger");
  const int fq = m->jnt_qposadr[finger], fv = m->jnt_dofadr[finger];
  r.build_s = cpuSeconds() - t;

  const double dt = m->opt.timestep;
  const int settle_steps = stepsOf(kSettleTime_s, dt), push_steps = stepsOf(kPushDistance / kPushSpeed, dt),
            after_steps = stepsOf(kAfterPushTime_s, dt);

  // Settle.
  t = cpuSeconds();
  for (int i = 0; i < settle_steps; ++i) {
    mj_step(m, d);
    if (probe) {
      r.contacts_settle += d->ncon;
      r.constraint_rows_settle += d->nefc;
      r.solver_iterations_settle += d->solver_iter;
    }
  }
  r.settle_s = cpuSeconds() - t;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    r.settled_X_BM.push_back(freeJointPose(m, d, bodies[i]));
    const mjtNum* v = d->qvel + m->jnt_dofadr[m->body_jntadr[bodies[i]]];
    r.settled_max_speed = std::max(r.settled_max_speed, Eigen::Vector3d(v[0], v[1], v[2]).norm());
  }

  // Push: each step starts with the finger on its path, moving at the push speed.
  t = cpuSeconds();
  for (int i = 0; i < push_steps; ++i) {
    d->qpos[fq] = kPushSpeed * dt * i;
    d->qvel[fv] = kPushSpeed;
    mj_step(m, d);
    if (probe) {
      r.contacts_push += d->ncon;
      r.constraint_rows_push += d->nefc;
      r.solver_iterations_push += d->solver_iter;
    }
  }
  r.push_s = cpuSeconds() - t;

  // Settle with the finger still.
  t = cpuSeconds();
  for (int i = 0; i < after_steps; ++i) {
    d->qpos[fq] = kPushDistance;
    d->qvel[fv] = 0.0;
    mj_step(m, d);
  }
  r.after_s = cpuSeconds() - t;
  for (int body : bodies) r.final_X_BM.push_back(freeJointPose(m, d, body));

  std::string problems;
  for (int w = 0; w < mjNWARNING; ++w)
    if (d->warning[w].number > 0) problems += fmt::format(" warning {} x{}", w, d->warning[w].number);
  mj_deleteData(d);
  mj_deleteModel(m);
  if (!problems.empty() || !mujocoWarnings().empty())
    throw SimulationError("MuJoCo warned:" + problems + (mujocoWarnings().empty() ? "" : " " + mujocoWarnings()[0]));
  if (probe) {
    r.contacts_settle /= settle_steps;
    r.contacts_push /= push_steps;
    r.constraint_rows_settle /= settle_steps;
    r.solver_iterations_settle /= settle_steps;
    r.constraint_rows_push /= push_steps;
    r.solver_iterations_push /= push_steps;
  }
  return r;
}

// ---------------------------------------------------------------- report

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double rotationDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

/// A setup's probe run and the medians of its timed runs.
struct Measured {
  EngineSetup setup;
  RunResult probe;
  std::vector<RunResult> timed;
  bool repeatable = true;  // every timed run ended where the probe did
  double med(const std::function<double(const RunResult&)>& f) const {
    std::vector<double> v;
    for (const RunResult& r : timed) v.push_back(f(r));
    return median(v);
  }
};

RunResult runSetup(const EngineSetup& s, const TableSpec& table, const std::vector<Drop>& drops,
                   const std::vector<PeerItem>& items, bool probe) {
  if (s.engine == EngineSetup::Engine::kBullet)
    return runBullet(s.physics, s.bullet_residual, table, drops, items.front().margin, probe);
  return runMujoco(s.mjcf, items, probe);
}

struct Agreement {
  double median_mm = 0, max_mm = 0, median_deg = 0, max_deg = 0;
};
Agreement restAgreement(const RunResult& a, const RunResult& b) {
  std::vector<double> mm, deg;
  for (std::size_t i = 0; i < a.settled_X_BM.size(); ++i) {
    mm.push_back(1000 * (a.settled_X_BM[i].translation() - b.settled_X_BM[i].translation()).norm());
    deg.push_back(rotationDeg(a.settled_X_BM[i], b.settled_X_BM[i]));
  }
  return {median(mm), *std::max_element(mm.begin(), mm.end()), median(deg), *std::max_element(deg.begin(), deg.end())};
}

Eigen::Vector3d pushDisplacement(const RunResult& r, int id) {
  const auto i = static_cast<std::size_t>(id - 1);
  return r.final_X_BM[i].translation() - r.settled_X_BM[i].translation();
}

int run(int argc, char** argv) {
  CLI::App app{"The same table-top work in our Bullet world and in MuJoCo 2.2.2: CPU time and outcomes (Markdown)"};
  int repetitions = 5;
  bool variants = false;
  std::string mjcf_file;
  app.add_option("--repetitions", repetitions, "timed runs per setup (medians reported), 1-100")
      ->check(CLI::Range(1, 100));
  app.add_flag("--variants", variants, "also run other settings of either engine");
  app.add_option("--mjcf", mjcf_file, "write the default MuJoCo model to this file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; a bad flag or value exits 2 after CLI11 has named it.
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (mj_version() != mjVERSION_HEADER)
    throw std::runtime_error(
        fmt::format("MuJoCo library {} does not match its header {}", mj_version(), mjVERSION_HEADER));
  mju_user_warning = recordMujocoWarning;

  const PhysicsConfig physics;
  const TableSpec table;
  const std::vector<Drop> drops = pileLayout(ItemLibrary::shipped(), table);
  const std::vector<PeerItem> items = peerItems(physics, table, drops);
  const Eigen::Isometry3d X_BF0 = fingerPose(drops, table, items.front().margin, 0.0);

  // The setups: each engine's default first, then the variants.
  std::vector<EngineSetup> setups;
  const auto bullet = [&](const std::string& name, const std::function<void(EngineSetup&)>& change) {
    EngineSetup s;
    s.engine = EngineSetup::Engine::kBullet;
    s.name = name;
    change(s);
    setups.push_back(s);
  };
  const auto mujoco = [&](const std::string& name, const std::function<void(MujocoOptions&)>& change) {
    EngineSetup s;
    s.engine = EngineSetup::Engine::kMujoco;
    s.name = name;
    MujocoOptions o;
    change(o);
    s.mjcf = mjcf(items, physics, table, X_BF0, o);
    setups.push_back(s);
  };
  bullet("our World, scenario defaults", [](EngineSetup&) {});
  mujoco("Newton, 10 iterations, condim 3", [](MujocoOptions&) {});
  if (variants) {
    bullet("5 solver iterations", [](EngineSetup& s) { s.physics.solver_iterations = 5; });
    bullet("20 solver iterations", [](EngineSetup& s) { s.physics.solver_iterations = 20; });
    bullet("no sleeping", [](EngineSetup& s) { s.physics.sleep_linear_speed = s.physics.sleep_angular_speed = 0; });
    bullet("no friction anchors", [](EngineSetup& s) { s.physics.friction_anchors = false; });
    bullet("islands by broadphase overlap", [](EngineSetup& s) { s.physics.islands_by_contact = false; });
    bullet("box shapes for box hulls (box_shapes: true)", [](EngineSetup& s) { s.physics.box_shapes = true; });
    bullet("box shapes, 5 solver iterations", [](EngineSetup& s) {
      s.physics.box_shapes = true;
      s.physics.solver_iterations = 5;
    });
    bullet("solver stops below residual 1e-4", [](EngineSetup& s) { s.bullet_residual = 1e-4; });
    mujoco("Newton, 100 iterations (MuJoCo's default)", [](MujocoOptions& o) { o.iterations = 100; });
    mujoco("PGS, 10 iterations", [](MujocoOptions& o) { o.solver = "PGS"; });
    mujoco("elliptic cone", [](MujocoOptions& o) { o.cone = "elliptic"; });
    mujoco("condim 6 (torsional and rolling friction as Bullet's)", [](MujocoOptions& o) { o.condim = 6; });
    mujoco("multiccd (several contacts per convex pair)", [](MujocoOptions& o) { o.multiccd = true; });
    mujoco("boxes as meshes", [](MujocoOptions& o) { o.boxes_as_meshes = true; });
    mujoco("MuJoCo's own pairs, max friction rule", [](MujocoOptions& o) { o.explicit_pairs = false; });
  }
  if (!mjcf_file.empty()) std::ofstream(mjcf_file) << setups[1].mjcf;

  // A probe run of each (outcomes and counts, untimed), then the timed runs round-robin, so
  // that the machine's load drifts over every setup alike.
  std::vector<Measured> measured;
  for (const EngineSetup& s : setups) measured.push_back({s, runSetup(s, table, drops, items, true), {}, true});
  for (int rep = 0; rep < repetitions; ++rep) {
    for (Measured& m : measured) {
      m.timed.push_back(runSetup(m.setup, table, drops, items, false));
      for (std::size_t i = 0; i < items.size(); ++i)
        m.repeatable = m.repeatable && m.timed.back().final_X_BM[i].isApprox(m.probe.final_X_BM[i], 1e-12);
    }
  }
  const Measured& b = measured[0];
  const Measured& mj = measured[1];

  const int settle_steps = stepsOf(kSettleTime_s, physics.time_step);
  const int push_steps = stepsOf(kPushDistance / kPushSpeed, physics.time_step);
  const int after_steps = stepsOf(kAfterPushTime_s, physics.time_step);
  const int all_steps = settle_steps + push_steps + after_steps;
  std::printf("# Bullet (our World) against MuJoCo %s on the same work\n\n", mj_versionString());
  std::printf(
      "%zu items (paper_a's mix, three stacked on others) dropped %.0f mm and settled %.1f s; a %.0fx%.0fx%.0f mm box "
      "finger "
      "pushes item %d (%s) %.0f mm at %.0f mm/s, then %.1f s more. %.0f Hz. CPU time of this process, medians "
      "of %d runs per engine, interleaved.\n\n",
      items.size(), 1000 * kDropClearance, kSettleTime_s, 2000 * kFingerHalfExtents.x(), 2000 * kFingerHalfExtents.y(),
      2000 * kFingerHalfExtents.z(), kPushedItem, items[kPushedItem - 1].type.c_str(), 1000 * kPushDistance,
      1000 * kPushSpeed, kAfterPushTime_s, 1.0 / physics.time_step, repetitions);

  std::printf(
      "## CPU time\n\n| phase | steps | Bullet ms | MuJoCo ms | Bullet µs/step | MuJoCo µs/step | Bullet/MuJoCo |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const auto row = [&](const char* phase, int steps, bool per_step, const std::function<double(const RunResult&)>& f) {
    const double tb = b.med(f), tm = mj.med(f);
    const std::string per_b = per_step ? fmt::format("{:.1f}", 1e6 * tb / steps) : "-";
    const std::string per_m = per_step ? fmt::format("{:.1f}", 1e6 * tm / steps) : "-";
    std::printf("| %s | %d | %.2f | %.2f | %s | %s | %.2f |\n", phase, steps, 1e3 * tb, 1e3 * tm, per_b.c_str(),
                per_m.c_str(), tb / tm);
  };
  row("build the world", 0, false, [](const RunResult& r) { return r.build_s; });
  row("settle", settle_steps, true, [](const RunResult& r) { return r.settle_s; });
  row("push", push_steps, true, [](const RunResult& r) { return r.push_s; });
  row("settle after the push", after_steps, true, [](const RunResult& r) { return r.after_s; });
  row("all steps", all_steps, true, [](const RunResult& r) { return r.settle_s + r.push_s + r.after_s; });
  row("whole task (build + steps)", all_steps, false, [](const RunResult& r) { return r.total(); });
  std::printf("\nRepeatable (every timed run ends bit-for-bit where the probe run did): Bullet %s, MuJoCo %s.\n",
              b.repeatable ? "yes" : "no", mj.repeatable ? "yes" : "no");
  std::printf(
      "Per step on average: Bullet %.1f contact points settling, %.1f pushing, %d of %zu items asleep at the end; "
      "MuJoCo %.1f contacts settling, %.1f pushing, in %.0f and %.0f constraint rows solved in %.2f and %.2f "
      "iterations (Bullet: %d sweeps every step).\n\n",
      b.probe.contacts_settle, b.probe.contacts_push, b.probe.asleep_end, items.size(), mj.probe.contacts_settle,
      mj.probe.contacts_push, mj.probe.constraint_rows_settle, mj.probe.constraint_rows_push,
      mj.probe.solver_iterations_settle, mj.probe.solver_iterations_push, physics.solver_iterations);

  std::printf(
      "## Outcomes\n\nRest poses after settling, and how far each item moved from its start in each engine:\n\n");
  std::printf(
      "| item | type | Bullet moved mm / deg | MuJoCo moved mm / deg | Bullet - MuJoCo mm | deg "
      "|\n|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Eigen::Isometry3d &X0 = items[i].X_BM, &Xb = b.probe.settled_X_BM[i], &Xm = mj.probe.settled_X_BM[i];
    std::printf("| %zu | %s | %.2f / %.2f | %.2f / %.2f | %.2f | %.2f |\n", i + 1, items[i].type.c_str(),
                1000 * (Xb.translation() - X0.translation()).norm(), rotationDeg(X0, Xb),
                1000 * (Xm.translation() - X0.translation()).norm(), rotationDeg(X0, Xm),
                1000 * (Xb.translation() - Xm.translation()).norm(), rotationDeg(Xb, Xm));
  }
  const Agreement rest = restAgreement(b.probe, mj.probe);
  std::printf(
      "\nRest-pose difference: median %.2f mm / %.2f deg, max %.2f mm / %.2f deg. Fastest item after "
      "settling: Bullet %.4f m/s, MuJoCo %.4f m/s.\n\n",
      rest.median_mm, rest.median_deg, rest.max_mm, rest.max_deg, b.probe.settled_max_speed,
      mj.probe.settled_max_speed);
  std::printf("Displacement by the push (settled to final pose), items moved more than 1 mm in either engine:\n\n");
  std::printf(
      "| item | type | Bullet dx, dy, dz mm | MuJoCo dx, dy, dz mm | Bullet mm / deg | MuJoCo mm / deg | difference mm "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int id = 1; id <= static_cast<int>(items.size()); ++id) {
    const Eigen::Vector3d db = 1000 * pushDisplacement(b.probe, id), dm = 1000 * pushDisplacement(mj.probe, id);
    if (db.norm() < 1 && dm.norm() < 1) continue;
    const auto i = static_cast<std::size_t>(id - 1);
    std::printf("| %d%s | %s | %.1f, %.1f, %.1f | %.1f, %.1f, %.1f | %.1f / %.1f | %.1f / %.1f | %.1f |\n", id,
                id == kPushedItem ? " (pushed)" : "", items[i].type.c_str(), db.x(), db.y(), db.z(), dm.x(), dm.y(),
                dm.z(), db.norm(), rotationDeg(b.probe.settled_X_BM[i], b.probe.final_X_BM[i]), dm.norm(),
                rotationDeg(mj.probe.settled_X_BM[i], mj.probe.final_X_BM[i]), (db - dm).norm());
  }

  if (variants) {
    std::printf(
        "\n## Variants\n\nBullet/MuJoCo: the whole task's CPU of the Bullet setup over the MuJoCo one, a variant "
        "against the other engine's default. Rest poses: median / max difference from the other engine's "
        "default.\n\n");
    std::printf(
        "| engine | setting | settle µs/step | push µs/step | after µs/step | whole task ms | Bullet/MuJoCo | "
        "contacts/step pushing | pushed item moved mm | rest poses mm | deg |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Measured& m : measured) {
      const bool is_bullet = m.setup.engine == EngineSetup::Engine::kBullet;
      const Measured& other = is_bullet ? mj : b;
      const double total = m.med([](const RunResult& r) { return r.total(); });
      const double other_total = other.med([](const RunResult& r) { return r.total(); });
      const Agreement a = restAgreement(m.probe, other.probe);
      std::printf("| %s | %s%s | %.1f | %.1f | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f / %.2f | %.2f / %.2f |\n",
                  is_bullet ? "Bullet" : "MuJoCo", m.setup.name.c_str(), m.repeatable ? "" : " (not repeatable)",
                  1e6 * m.med([](const RunResult& r) { return r.settle_s; }) / settle_steps,
                  1e6 * m.med([](const RunResult& r) { return r.push_s; }) / push_steps,
                  1e6 * m.med([](const RunResult& r) { return r.after_s; }) / after_steps, 1e3 * total,
                  is_bullet ? total / other_total : other_total / total, m.probe.contacts_push,
                  1000 * pushDisplacement(m.probe, kPushedItem).norm(), a.median_mm, a.max_mm, a.median_deg, a.max_deg);
    }
  }
  return 0;
}

}  // namespace
}  // namespace singulate::sim

int main(int argc, char** argv) {
  try {
    return singulate::sim::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_peer_bench: %s\n", e.what());
    return 1;
  }
}
