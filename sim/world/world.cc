#include "sim/world/world.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
// HullBox instantiates btBoxShape's inline getPlane, whose btVector4 trips GCC's
// maybe-uninitialized check inside Bullet's header.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btAabbUtil2.h>
#include <fmt/format.h>

#include "common/error.h"
#include "sim/geometry/bullet_eigen.h"
#include "sim/world/contact_islands.h"

namespace singulate::sim {
namespace {

// Bullet's default 4 cm collision margin is as large as our items; 1 mm keeps contacts tight.
constexpr double kCollisionMargin = 0.001;
constexpr double kItemLinearDamping = 0.05;   // fraction of velocity lost per second
constexpr double kItemAngularDamping = 0.2;

// How far an item's broadphase box reaches beyond its hull and collision margin. Bullet caches a
// hull's box with the margin of the moment, by default 4 cm: left so, every item's box is 8 cm
// too wide, items near the arm join its always-awake island, and a physics step costs about a
// third more. Padded by the contact-breaking threshold alone (2-3 mm), a grasped item can slip out
// of the fingers in transfer; 5 mm to 1 cm keeps it, at the same cost per step as the threshold.
constexpr double kAabbPadding = 0.005;

// An item's collision shape whose contact-breaking threshold is fixed when it is built. Bullet
// scales that threshold (how far apart two shapes may be and still make or keep a contact) with
// the bounding sphere of the shape's cached box, so tightening the box would halve it and grasped
// items would slip. The threshold is what the grasp tuning rests on and the box is only for the
// broadphase: each item keeps the threshold of its untightened 4 cm box.
template <class Shape>
class ItemShape final : public Shape {
 public:
  using Shape::Shape;
  btScalar getContactBreakingThreshold(btScalar factor) const override { return angular_motion_disc_ * factor; }
  /// Fixes the threshold at what the cached box gives now, before the box is tightened.
  void keepContactBreakingThreshold() { angular_motion_disc_ = Shape::getAngularMotionDisc(); }
  /// Takes the threshold of a shape this one stands in for.
  template <class Other>
  void shareContactBreakingThreshold(const ItemShape<Other>& other) {
    angular_motion_disc_ = other.getContactBreakingThreshold(1.0);
  }

 private:
  btScalar angular_motion_disc_ = 0;
};

// A box standing in for a convex hull that is that box: the same outer faces (the hull's plus
// its margin; a box's margin lies inside its half extents), and the hull's broadphase box and
// inertia, so only the contacts differ. Bullet's box-box test gives a resting face its whole
// contact patch in one step, where GJK between hulls adds one point per pair per step, and costs
// a fraction of it.
class HullBox : public btBoxShape {
 public:
  HullBox(const btConvexHullShape& hull, const btVector3& half_extents)
      : btBoxShape(half_extents + btVector3(hull.getMargin(), hull.getMargin(), hull.getMargin())) {
    setMargin(hull.getMargin());
    btVector3 lo, hi;
    hull.getAabb(btTransform::getIdentity(), lo, hi);
    aabb_half_extents_ = 0.5 * (hi - lo);
    hull.calculateLocalInertia(1.0, unit_mass_inertia_);
  }
  void getAabb(const btTransform& X, btVector3& aabb_min, btVector3& aabb_max) const override {
    btTransformAabb(aabb_half_extents_, 0.0, X, aabb_min, aabb_max);
  }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override { inertia = mass * unit_mass_inertia_; }

 private:
  btVector3 aabb_half_extents_;
  btVector3 unit_mass_inertia_;
};

// Box-box pairs by Bullet's box-box test, except a robot link against a HullBox: the robot's
// contacts with items stay GJK's, as against the hull the box stands in for, because the grasp
// and push tuning rests on them (the box-box test keeps no contact closer than touching, and a
// grasped box slipped out of the fingers in transfer).
class BoxBoxUnlessRobotOnItem final : public btCollisionAlgorithmCreateFunc {
 public:
  explicit BoxBoxUnlessRobotOnItem(btCollisionConfiguration& config)
      : box_box_(config.getCollisionAlgorithmCreateFunc(BOX_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE)),
        gjk_(config.getCollisionAlgorithmCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE)) {}
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* a,
                                                 const btCollisionObjectWrapper* b) override {
    auto robotOnItem = [](const btCollisionObjectWrapper* robot, const btCollisionObjectWrapper* item) {
      return btMultiBodyLinkCollider::upcast(robot->getCollisionObject()) &&
             dynamic_cast<const HullBox*>(item->getCollisionShape());
    };
    return (robotOnItem(a, b) || robotOnItem(b, a) ? gjk_ : box_box_)->CreateCollisionAlgorithm(info, a, b);
  }

 private:
  btCollisionAlgorithmCreateFunc* box_box_;
  btCollisionAlgorithmCreateFunc* gjk_;
};

// The centre and half extents of a hull whose points are all corners of their bounding box
// (with all eight present): a box. False for any other hull.
bool hullIsAxisAlignedBox(const btConvexHullShape& hull, btVector3* centre, btVector3* half_extents) {
  const btVector3* points = hull.getUnscaledPoints();
  const int n = hull.getNumPoints();
  if (n < 8) return false;
  btVector3 lo = points[0], hi = points[0];
  for (int i = 1; i < n; ++i) {
    lo.setMin(points[i]);
    hi.setMax(points[i]);
  }
  const btScalar tolerance = 1e-9 + 1e-7 * (hi - lo).length();
  int corners_seen = 0;  // bit c: corner c (bit k of c set: the maximum along axis k)
  for (int i = 0; i < n; ++i) {
    int corner = 0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(points[i][k] - hi[k]) <= tolerance) {
        corner |= 1 << k;
      } else if (std::abs(points[i][k] - lo[k]) > tolerance) {
        return false;
      }
    }
    corners_seen |= 1 << corner;
  }
  *centre = 0.5 * (lo + hi);
  *half_extents = 0.5 * (hi - lo);
  return corners_seen == 0xFF && (*half_extents)[half_extents->minAxis()] > 0;
}

// Recomputes a hull's cached box, `padding` beyond its collision margin.
void padLocalAabb(btConvexHullShape& hull, btScalar padding) {
  const btScalar margin = hull.getMargin();
  hull.setMargin(margin + padding);
  hull.recalcLocalAabb();
  hull.setMargin(margin);
}

// Adds the points of `parts` to `hull` and sets our margin. The cached AABB is computed before
// the margin is set, so it has Bullet's default 4 cm margin: the old, loose box.
void buildHull(btConvexHullShape& hull, const std::vector<const TriMesh*>& parts) {
  for (const TriMesh* part : parts)
    for (const auto& p : part->positions) hull.addPoint(btVector3(p.x(), p.y(), p.z()), false);
  hull.recalcLocalAabb();
  hull.optimizeConvexHull();
  hull.setMargin(kCollisionMargin);
}

// The collision shape of an item: one convex hull, or a compound of one hull per part, with a
// box kAabbPadding beyond the hull and the contact-breaking threshold of the old 4 cm box.
std::unique_ptr<btCollisionShape> makeHullItemShape(const ItemType& type) {
  if (type.collision == ItemType::Collision::kConvexHull || type.parts.size() == 1) {
    std::vector<const TriMesh*> all;
    for (const auto& p : type.parts) all.push_back(&p);
    auto hull = std::make_unique<ItemShape<btConvexHullShape>>();
    buildHull(*hull, all);
    hull->keepContactBreakingThreshold();
    padLocalAabb(*hull, kAabbPadding);
    return hull;
  }
  auto compound = std::make_unique<ItemShape<btCompoundShape>>();
  for (const auto& part : type.parts) {
    auto hull = std::make_unique<btConvexHullShape>();
    buildHull(*hull, {&part});
    compound->addChildShape(btTransform::getIdentity(), hull.release());
  }
  compound->keepContactBreakingThreshold();
  for (int i = 0; i < compound->getNumChildShapes(); ++i) {
    padLocalAabb(*static_cast<btConvexHullShape*>(compound->getChildShape(i)), kAabbPadding);
    compound->updateChildTransform(i, btTransform::getIdentity());  // refits the child's box in the tree
  }
  return compound;
}

// Friction anchors between items and with the table only: the finger contacts are what the grasp
// and release tuning rests on, and anchored fingers dragged a released item into its neighbour.
// Bullet calls this for every new contact point of an item (CF_CUSTOM_MATERIAL_CALLBACK).
bool unanchorRobotContacts(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) {
  if (btMultiBodyLinkCollider::upcast(a->getCollisionObject()) || btMultiBodyLinkCollider::upcast(b->getCollisionObject()))
    cp.m_contactPointFlags &= ~BT_CONTACT_FLAG_FRICTION_ANCHOR;
  return false;  // the point's friction and restitution are unchanged
}

void deleteShape(btCollisionShape* shape) {
  if (auto* compound = dynamic_cast<btCompoundShape*>(shape)) {
    for (int i = 0; i < compound->getNumChildShapes(); ++i) delete compound->getChildShape(i);
  }
  delete shape;
}

// makeHullItemShape's shape with every hull that is an axis-aligned box made a HullBox (with
// `box_shapes`), in the same place; the hulls' thresholds, broadphase boxes and inertias stay.
std::unique_ptr<btCollisionShape> makeItemShape(const ItemType& type, bool box_shapes) {
  std::unique_ptr<btCollisionShape> hull_shape = makeHullItemShape(type);
  if (!box_shapes) return hull_shape;
  btVector3 centre, half;
  if (auto* hull = dynamic_cast<ItemShape<btConvexHullShape>*>(hull_shape.get())) {
    if (!hullIsAxisAlignedBox(*hull, &centre, &half) || !centre.fuzzyZero()) return hull_shape;
    auto box = std::make_unique<ItemShape<HullBox>>(*hull, half);
    box->shareContactBreakingThreshold(*hull);
    return box;
  }
  auto* hulls = static_cast<ItemShape<btCompoundShape>*>(hull_shape.get());
  std::vector<std::unique_ptr<HullBox>> boxes(static_cast<std::size_t>(hulls->getNumChildShapes()));
  bool any_box = false;
  std::vector<btVector3> centres(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    auto* hull = static_cast<btConvexHullShape*>(hulls->getChildShape(static_cast<int>(i)));
    if (!hullIsAxisAlignedBox(*hull, &centres[i], &half)) continue;
    boxes[i] = std::make_unique<HullBox>(*hull, half);
    any_box = true;
  }
  if (!any_box) return hull_shape;
  // The new compound takes the other hulls over; the old one is deleted without its children.
  auto compound = std::make_unique<ItemShape<btCompoundShape>>();
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    auto* hull = static_cast<btConvexHullShape*>(hulls->getChildShape(static_cast<int>(i)));
    if (boxes[i]) {
      compound->addChildShape(btTransform(btQuaternion::getIdentity(), centres[i]), boxes[i].release());
      delete hull;
    } else {
      compound->addChildShape(btTransform::getIdentity(), hull);
    }
  }
  compound->shareContactBreakingThreshold(*hulls);
  delete hull_shape.release();
  return compound;
}

}  // namespace

struct World::Impl {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  BoxBoxUnlessRobotOnItem box_box{collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  ContactIslandWorld world;

  explicit Impl(bool islands_by_contact)
      : world(&dispatcher, &broadphase, &solver, &collision_config, islands_by_contact) {
    dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE, &box_box);
  }

  std::vector<std::unique_ptr<btCollisionShape>> static_shapes;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  struct Item {
    const ItemType* type;
    btCollisionShape* shape;
    std::unique_ptr<btRigidBody> body;
    Eigen::AlignedBox3d box_M;  ///< the mesh's tight bounding box in its own frame
  };
  std::vector<Item> items;
  btRigidBody* table = nullptr;  ///< the table slab, among static_bodies

  btRigidBody* addStatic(std::unique_ptr<btCollisionShape> shape, const btTransform& X, double friction) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get());
    info.m_startWorldTransform = X;
    info.m_friction = friction;
    info.m_restitution = 0.0;
    auto body = std::make_unique<btRigidBody>(info);
    world.addRigidBody(body.get());
    static_shapes.push_back(std::move(shape));
    static_bodies.push_back(std::move(body));
    return static_bodies.back().get();
  }

  ~Impl() {
    for (auto& item : items) {
      world.removeRigidBody(item.body.get());
      deleteShape(item.shape);
    }
    for (auto& body : static_bodies) world.removeRigidBody(body.get());
  }
};

World::World(const PhysicsConfig& physics, const TableSpec& table)
    : impl_(std::make_unique<Impl>(physics.islands_by_contact)), physics_(physics), table_(table) {
  auto& w = impl_->world;
  w.setGravity(btVector3(0, 0, -physics_.gravity));
  w.getSolverInfo().m_numIterations = physics_.solver_iterations;
  gContactAddedCallback = unanchorRobotContacts;  // process-wide, and the same for every world
  // Floor (lost items land here) and the table slab.
  impl_->addStatic(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0), btTransform::getIdentity(), 0.8);
  auto slab = std::make_unique<btBoxShape>(btVector3(0.5 * table.size.x(), 0.5 * table.size.y(), 0.5 * table.thickness));
  slab->setMargin(kCollisionMargin);
  const btTransform X_B_table(btQuaternion::getIdentity(),
                              btVector3(table.centre.x(), table.centre.y(), table.height - 0.5 * table.thickness));
  impl_->table = impl_->addStatic(std::move(slab), X_B_table, table.friction);
}

World::~World() {
  robot_.reset();  // before the Bullet world it lives in
}

btMultiBodyDynamicsWorld* World::bullet() { return &impl_->world; }

RobotMultibody& World::addRobot(const RobotModel& model, const std::string& source,
                                const std::map<std::string, double>& q0, const std::map<std::string, double>& locked) {
  RobotBuildOptions options;
  options.locked_joints = locked;
  options.motor_kp = physics_.motor_kp;
  options.motor_kd = physics_.motor_kd;
  options.time_step = physics_.time_step;
  robot_ = std::make_unique<RobotMultibody>(model, &impl_->world, Eigen::Isometry3d::Identity(), options, source);
  robot_->resetJoints(q0);
  return *robot_;
}

int World::addItem(const ItemType& type, const Eigen::Isometry3d& X_BM) {
  Impl::Item item;
  item.type = &type;
  item.shape = makeItemShape(type, physics_.box_shapes).release();
  for (const TriMesh& part : type.parts)
    for (const auto& p : part.positions) item.box_M.extend(p.cast<double>());
  btVector3 inertia(0, 0, 0);
  item.shape->calculateLocalInertia(type.mass, inertia);
  // No motion state: poses are read from the body itself, never interpolated.
  btRigidBody::btRigidBodyConstructionInfo info(type.mass, nullptr, item.shape, inertia);
  info.m_startWorldTransform = toBt(X_BM);
  info.m_friction = type.friction;
  info.m_restitution = type.restitution;
  info.m_rollingFriction = type.rolling_friction;
  info.m_spinningFriction = type.rolling_friction;
  // Light damping stands in for air drag and contact losses so piles come to rest.
  info.m_linearDamping = kItemLinearDamping;
  info.m_angularDamping = kItemAngularDamping;
  // Sleep only when at rest (see PhysicsConfig::sleep_linear_speed).
  info.m_linearSleepingThreshold = physics_.sleep_linear_speed;
  info.m_angularSleepingThreshold = physics_.sleep_angular_speed;
  item.body = std::make_unique<btRigidBody>(info);
  // Static friction that holds: without anchors, Bullet's contacts at rest creep sideways, and
  // items leaning on others in an awake pile slid by up to 119 mm in 15 s (see PhysicsConfig).
  if (physics_.friction_anchors)
    item.body->setCollisionFlags(item.body->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR |
                                 btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
  impl_->world.addRigidBody(item.body.get());
  impl_->items.push_back(std::move(item));
  return static_cast<int>(impl_->items.size());
}

void World::step(int steps) {
  for (int i = 0; i < steps; ++i) {
    if (robot_) robot_->compensateGravity(physics_.gravity);
    // Fixed steps only: no sub-stepping or interpolation, so runs are reproducible.
    impl_->world.stepSimulation(physics_.time_step, 0, physics_.time_step);
    time_s_ += physics_.time_step;
    checkForBlowUp();
  }
}

void World::skipSteps(int steps) { time_s_ += steps * physics_.time_step; }

bool World::itemsAtRest(double max_linear_speed, double max_angular_speed, double min_still_s) const {
  const double v2 = max_linear_speed * max_linear_speed, w2 = max_angular_speed * max_angular_speed;
  for (const auto& it : impl_->items) {
    const btRigidBody& body = *it.body;
    if (body.getActivationState() == ISLAND_SLEEPING) continue;
    // Bullet's deactivation time: how long the body has been below the sleeping speeds.
    if (body.getDeactivationTime() < min_still_s) return false;
    if (body.getLinearVelocity().length2() >= v2 || body.getAngularVelocity().length2() >= w2) return false;
  }
  return true;
}

namespace {
// The axis-aligned box around `box` (in frame M) placed at X_BM.
Eigen::AlignedBox3d boxInBase(const Eigen::AlignedBox3d& box_M, const Eigen::Isometry3d& X_BM) {
  const Eigen::Vector3d centre = X_BM * box_M.center();
  const Eigen::Vector3d half = X_BM.linear().cwiseAbs() * (0.5 * box_M.sizes());
  return Eigen::AlignedBox3d(centre - half, centre + half);
}

// Records whether Bullet found two shapes closer than the callback's distance threshold.
struct CloserThan : btCollisionWorld::ContactResultCallback {
  explicit CloserThan(double distance) { m_closestDistanceThreshold = distance; }
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (cp.getDistance() < m_closestDistanceThreshold) found = true;
    return 0;
  }
  bool found = false;
};
}  // namespace

bool World::linksClear(const std::set<std::string>& links, double clearance) const {
  if (!robot_) return true;
  // Boxes first, as a cheap filter; only a link whose box comes within `clearance` of an
  // obstacle's box is measured exactly. World-aligned boxes of tilted forearm and finger
  // links are several centimetres wider than the links, so alone they kept the arm
  // simulated for the first ~5 cm of every rise from the pile.
  struct Obstacle {
    Eigen::AlignedBox3d box;
    btCollisionObject* object;
  };
  std::vector<Obstacle> obstacles;
  obstacles.reserve(impl_->items.size() + 1);
  for (const auto& it : impl_->items) {
    Eigen::AlignedBox3d box = boxInBase(it.box_M, toEigen(it.body->getWorldTransform()));
    obstacles.push_back({Eigen::AlignedBox3d(box.min().array() - (clearance + kCollisionMargin),
                                             box.max().array() + (clearance + kCollisionMargin)),
                         it.body.get()});
  }
  const Eigen::Vector3d table_half(0.5 * table_.size.x(), 0.5 * table_.size.y(), 0.5 * table_.thickness);
  const Eigen::Vector3d table_centre(table_.centre.x(), table_.centre.y(), table_.height - 0.5 * table_.thickness);
  obstacles.push_back({Eigen::AlignedBox3d(table_centre - table_half - Eigen::Vector3d::Constant(clearance),
                                           table_centre + table_half + Eigen::Vector3d::Constant(clearance)),
                       impl_->table});
  for (btCollisionObject* collider : robot_->colliders()) {
    if (!links.empty() && links.count(robot_->linkNameOf(collider)) == 0) continue;
    btVector3 lo, hi;
    collider->getCollisionShape()->getAabb(collider->getWorldTransform(), lo, hi);
    const Eigen::AlignedBox3d link(toEigen(lo), toEigen(hi));
    for (const Obstacle& obstacle : obstacles) {
      if (!link.intersects(obstacle.box)) continue;
      CloserThan closer(clearance);
      impl_->world.contactPairTest(collider, obstacle.object, closer);
      if (closer.found) return false;
    }
  }
  return true;
}

int World::itemCount() const { return static_cast<int>(impl_->items.size()); }

ItemState World::item(int id) const {
  if (id < 1 || id > itemCount()) throw std::out_of_range(fmt::format("no item with id {}", id));
  const auto& it = impl_->items[static_cast<std::size_t>(id - 1)];
  ItemState s;
  s.id = id;
  s.type = it.type->name;
  s.X_BM = toEigen(it.body->getWorldTransform());
  s.v_B = toEigen(it.body->getLinearVelocity());
  s.w_B = toEigen(it.body->getAngularVelocity());
  s.sleeping = it.body->getActivationState() == ISLAND_SLEEPING;
  return s;
}

std::vector<ItemState> World::items() const {
  std::vector<ItemState> out;
  for (int id = 1; id <= itemCount(); ++id) out.push_back(item(id));
  return out;
}

const ItemType& World::itemType(int id) const {
  if (id < 1 || id > itemCount()) throw std::out_of_range(fmt::format("no item with id {}", id));
  return *impl_->items[static_cast<std::size_t>(id - 1)].type;
}

void World::setItemPose(int id, const Eigen::Isometry3d& X_BM) {
  auto& body = *impl_->items.at(static_cast<std::size_t>(id - 1)).body;
  body.setWorldTransform(toBt(X_BM));
  body.activate(true);
}

void World::setItemVelocity(int id, const Eigen::Vector3d& v_B, const Eigen::Vector3d& w_B) {
  auto& body = *impl_->items.at(static_cast<std::size_t>(id - 1)).body;
  body.setLinearVelocity(toBt(v_B));
  body.setAngularVelocity(toBt(w_B));
  body.activate(true);
}

bool World::robotInContact(double min_normal_z, const std::set<std::string>& links) const {
  return !robotContactDescription(min_normal_z, links).empty();
}

std::string World::robotContactDescription(double min_normal_z, const std::set<std::string>& links) const {
  if (!robot_) return {};
  btDispatcher* dispatcher = impl_->world.getDispatcher();
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    const bool a = robot_->owns(m->getBody0()), b = robot_->owns(m->getBody1());
    if (a == b) continue;  // robot-robot or neither
    for (int c = 0; c < m->getNumContacts(); ++c) {
      const btManifoldPoint& point = m->getContactPoint(c);
      if (point.getDistance() > 0.0) continue;
      if (min_normal_z > 0.0 && std::abs(point.m_normalWorldOnB.z()) < min_normal_z) continue;
      const btCollisionObject* link = a ? m->getBody0() : m->getBody1();
      const btCollisionObject* other = a ? m->getBody1() : m->getBody0();
      const std::string link_name = robot_->linkNameOf(link);
      if (!links.empty() && links.count(link_name) == 0) break;  // this manifold's robot body is not watched
      std::string what = "the table or floor";
      for (std::size_t k = 0; k < impl_->items.size(); ++k) {
        if (impl_->items[k].body.get() == other) what = fmt::format("item {} ({})", k + 1, impl_->items[k].type->name);
      }
      return fmt::format("{} touches {}", link_name, what);
    }
  }
  return {};
}

bool World::heldItemSetDown(const std::set<std::string>& holding_links, double min_normal_z,
                            double max_support_speed) const {
  if (!robot_) return false;
  btDispatcher* dispatcher = impl_->world.getDispatcher();
  const auto touching = [](const btPersistentManifold& m, double normal_z, double max_distance) {
    for (int c = 0; c < m.getNumContacts(); ++c) {
      const btManifoldPoint& point = m.getContactPoint(c);
      if (point.getDistance() <= max_distance && std::abs(point.m_normalWorldOnB.z()) >= normal_z) return true;
    }
    return false;
  };
  // A finger holds an item through contacts at or below zero distance; with box shapes, within
  // the collision margin: squeezing a HullBox, the pads' GJK contacts settle 0.1-0.7 mm apart.
  const double holding_distance = physics_.box_shapes ? kCollisionMargin : 0.0;
  std::set<const btCollisionObject*> held;
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    const bool a = robot_->owns(m->getBody0()), b = robot_->owns(m->getBody1());
    if (a == b || !touching(*m, 0.0, holding_distance)) continue;
    const btCollisionObject* link = a ? m->getBody0() : m->getBody1();
    if (holding_links.count(robot_->linkNameOf(link)) == 0) continue;
    held.insert(a ? m->getBody1() : m->getBody0());
  }
  if (held.empty()) return false;
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
    const bool a = held.count(m->getBody0()) > 0, b = held.count(m->getBody1()) > 0;
    if (a == b) continue;  // between two held items, or no held item
    const btCollisionObject* other = a ? m->getBody1() : m->getBody0();
    if (robot_->owns(other)) continue;
    // An item carried along with the held one (a second item lifted with it) is no support.
    const btRigidBody* body = btRigidBody::upcast(other);
    if (body && body->getInvMass() > 0 && body->getLinearVelocity().length() > max_support_speed) continue;
    if (touching(*m, min_normal_z, 0.0)) return true;
  }
  return false;
}

void World::checkForBlowUp() const {
  const double t = time_s_;
  for (std::size_t i = 0; i < impl_->items.size(); ++i) {
    const auto& item = impl_->items[i];
    const btRigidBody& body = *item.body;
    const Eigen::Vector3d p = toEigen(body.getWorldTransform().getOrigin());
    const Eigen::Vector3d v = toEigen(body.getLinearVelocity());
    const Eigen::Vector3d w = toEigen(body.getAngularVelocity());
    const std::string who = fmt::format("item {} ({})", i + 1, item.type->name);
    if (!p.allFinite() || !v.allFinite() || !w.allFinite()) {
      throw SimulationError(fmt::format("t={:.4f} s: {} has a non-finite state", t, who));
    }
    if (v.norm() > physics_.max_linear_speed) {
      throw SimulationError(fmt::format("t={:.4f} s: {} moves at {:.2f} m/s (limit {:.2f})", t, who, v.norm(),
                                        physics_.max_linear_speed));
    }
    if (w.norm() > physics_.max_angular_speed) {
      throw SimulationError(fmt::format("t={:.4f} s: {} spins at {:.1f} rad/s (limit {:.1f})", t, who, w.norm(),
                                        physics_.max_angular_speed));
    }
    if (p.norm() > physics_.workspace_radius || p.z() < -0.05) {
      throw SimulationError(fmt::format("t={:.4f} s: {} left the workcell at ({:.2f}, {:.2f}, {:.2f})", t, who, p.x(),
                                        p.y(), p.z()));
    }
    // Inside the table's footprint (shrunk by the item's size) and in its top: it is going
    // through. Only in the top: an item pushed off the near edge can slide on under the table,
    // between it and the robot's base, and is lost, not a blow-up. One going through cannot
    // cross the top in one step (max_linear_speed 5 m/s: 2 cm a step at 240 Hz, the top and
    // item at least 5 cm).
    const Eigen::Vector2d d = (p.head<2>() - table_.centre).cwiseAbs();
    const Eigen::Vector2d inner = 0.5 * table_.size - Eigen::Vector2d::Constant(item.type->bounding_radius);
    if ((d.array() < inner.array()).all() && p.z() < table_.height - 0.002 &&
        p.z() > table_.height - table_.thickness - item.type->bounding_radius) {
      throw SimulationError(fmt::format("t={:.4f} s: {} is inside the table top at z={:.3f} (top {:.3f})", t, who,
                                        p.z(), table_.height));
    }
  }
  if (robot_) {
    btMultiBody* mb = const_cast<RobotMultibody&>(*robot_).multibody();
    for (int k = 0; k < mb->getNumLinks(); ++k) {
      if (!std::isfinite(mb->getJointPos(k)) || !std::isfinite(mb->getJointVel(k))) {
        throw SimulationError(fmt::format("t={:.4f} s: robot joint of link {} has a non-finite state", t, k));
      }
    }
  }
}

}  // namespace singulate::sim
