#include "sim/world/world.h"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "common/error.h"

namespace singulate::sim {
namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

class WorldTest : public ::testing::Test {
 protected:
  WorldTest() : world_(PhysicsConfig{}, TableSpec{}) {}
  const ItemType& box() { return ItemLibrary::shipped().get("box_checker"); }
  World world_;
};

// A hull of the mesh points as our items' shapes were first built: its box cached with Bullet's
// default 4 cm margin, then a 1 mm margin set.
std::unique_ptr<btConvexHullShape> looseHull(const TriMesh& part) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& p : part.positions) hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
  hull->recalcLocalAabb();
  hull->optimizeConvexHull();
  hull->setMargin(0.001);
  return hull;
}

TEST(WorldItemShape, TheBoxIsTightAndTheContactThresholdIsTheLooseBoxs) {
  // One convex hull (box_checker) and a compound of one hull per part (toy_l).
  for (const char* name : {"box_checker", "toy_l"}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(ItemLibrary::shipped().get(name).collision == ItemType::Collision::kConvexHull,
              ItemLibrary::shipped().get(name).parts.size() == 1);
    World world(PhysicsConfig{}, TableSpec{});
    const ItemType& type = ItemLibrary::shipped().get(name);
    world.addItem(type, at(0.7, -0.1, 0.85));
    const btCollisionShape* shape = nullptr;
    const btCollisionObjectArray& objects = world.bullet()->getCollisionObjectArray();
    for (int i = 0; i < objects.size(); ++i) {
      const btRigidBody* body = btRigidBody::upcast(objects[i]);
      if (body != nullptr && body->getInvMass() > 0) shape = body->getCollisionShape();
    }
    ASSERT_NE(shape, nullptr);
    btVector3 lo, hi;
    shape->getAabb(btTransform::getIdentity(), lo, hi);
    for (int axis = 0; axis < 3; ++axis) {
      // The mesh's box, plus the 1 mm margin twice and the 5 mm padding, each side; the box
      // cached with Bullet's 4 cm default margin would be 41 mm a side wider than the mesh.
      EXPECT_GE(hi[axis] - lo[axis], type.extents[axis]);
      EXPECT_LE(hi[axis] - lo[axis], type.extents[axis] + 2 * 0.007 + 1e-9) << "axis " << axis;
    }
    // The contact-breaking threshold of the same shape with its loose, 4 cm-margin box.
    double loose_threshold = 0;
    if (type.parts.size() == 1) {
      loose_threshold = looseHull(type.parts[0])->getContactBreakingThreshold(gContactBreakingThreshold);
    } else {
      btCompoundShape compound;
      std::vector<std::unique_ptr<btConvexHullShape>> parts;
      for (const TriMesh& part : type.parts) {
        parts.push_back(looseHull(part));
        compound.addChildShape(btTransform::getIdentity(), parts.back().get());
      }
      loose_threshold = compound.getContactBreakingThreshold(gContactBreakingThreshold);
    }
    EXPECT_GT(loose_threshold, 0.002);
    EXPECT_NEAR(shape->getContactBreakingThreshold(gContactBreakingThreshold), loose_threshold, 1e-12);
  }
}

// The dynamic body of the only item in `world`.
const btRigidBody& onlyItem(World& world) {
  const btCollisionObjectArray& objects = world.bullet()->getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i) {
    const btRigidBody* body = btRigidBody::upcast(objects[i]);
    if (body != nullptr && body->getInvMass() > 0) return *body;
  }
  throw std::logic_error("no item");
}

// The shape types of a collision shape, or of each child of a compound.
std::vector<int> shapeTypes(const btCollisionShape& shape) {
  if (const auto* compound = dynamic_cast<const btCompoundShape*>(&shape)) {
    std::vector<int> types;
    for (int i = 0; i < compound->getNumChildShapes(); ++i) types.push_back(compound->getChildShape(i)->getShapeType());
    return types;
  }
  return {shape.getShapeType()};
}

TEST(WorldItemShape, BoxHullsBecomeBoxesWithTheHullsInertiaBroadphaseBoxAndThreshold) {
  struct Case {
    const char* type;
    int with_boxes;  ///< the shape type of the item, or of each of its parts, with box_shapes
  };
  for (const Case& c : {Case{"box_checker", BOX_SHAPE_PROXYTYPE}, Case{"toy_l", BOX_SHAPE_PROXYTYPE},
                        Case{"can_checker", CONVEX_HULL_SHAPE_PROXYTYPE}}) {
    SCOPED_TRACE(c.type);
    const ItemType& type = ItemLibrary::shipped().get(c.type);
    PhysicsConfig with_boxes;
    with_boxes.box_shapes = true;
    World boxes(with_boxes, TableSpec{}), hulls(PhysicsConfig{}, TableSpec{});
    boxes.addItem(type, at(0.7, -0.1, 0.85));
    hulls.addItem(type, at(0.7, -0.1, 0.85));
    const btRigidBody &a = onlyItem(boxes), &b = onlyItem(hulls);
    for (int t : shapeTypes(*a.getCollisionShape())) EXPECT_EQ(t, c.with_boxes);
    for (int t : shapeTypes(*b.getCollisionShape())) EXPECT_EQ(t, CONVEX_HULL_SHAPE_PROXYTYPE);
    EXPECT_EQ(shapeTypes(*a.getCollisionShape()).size(), type.parts.size() > 1 ? type.parts.size() : 1u);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(a.getLocalInertia()[k], b.getLocalInertia()[k]) << k;
    btVector3 lo_a, hi_a, lo_b, hi_b;
    a.getCollisionShape()->getAabb(a.getWorldTransform(), lo_a, hi_a);
    b.getCollisionShape()->getAabb(b.getWorldTransform(), lo_b, hi_b);
    EXPECT_LT((lo_a - lo_b).length() + (hi_a - hi_b).length(), 1e-12);
    EXPECT_DOUBLE_EQ(a.getCollisionShape()->getContactBreakingThreshold(gContactBreakingThreshold),
                     b.getCollisionShape()->getContactBreakingThreshold(gContactBreakingThreshold));
  }
}

TEST(WorldItemShape, ABoxOnTheTableTouchesWithItsWholeFaceAtOnce) {
  // A box set 0.2 mm into the table top: Bullet's box-box test gives the face's four corners
  // in the first step; GJK between hulls finds one point per step.
  auto contactsAfterOneStep = [](bool box_shapes) {
    PhysicsConfig physics;
    physics.box_shapes = box_shapes;
    World world(physics, TableSpec{});
    const ItemType& type = ItemLibrary::shipped().get("box_checker");
    world.addItem(type, at(0.7, -0.1, world.tableTop() + 0.5 * type.extents.z() + 0.001 - 0.0002));
    world.step();
    int points = 0;
    btDispatcher* dispatcher = world.bullet()->getDispatcher();
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i)
      points += dispatcher->getManifoldByIndexInternal(i)->getNumContacts();
    return points;
  };
  EXPECT_EQ(contactsAfterOneStep(true), 4);
  EXPECT_LT(contactsAfterOneStep(false), 4);  // the test can tell
}

TEST_F(WorldTest, AnItemFallsOntoTheTableAndRests) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 0.85));
  world_.step(480);
  const ItemState s = world_.item(id);
  // The box is 3 cm tall lying flat: its centre rests 1.5 cm above the top (1 mm margin).
  EXPECT_NEAR(s.X_BM.translation().z(), world_.tableTop() + 0.015, 0.002);
  EXPECT_LT(s.v_B.norm(), 0.01);
  EXPECT_NEAR(world_.time(), 2.0, 1e-9);
}

TEST_F(WorldTest, BlowUpFiresOnANonFiniteVelocity) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 0.8));
  world_.setItemVelocity(id, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), Eigen::Vector3d::Zero());
  try {
    world_.step();
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos);
  }
}

TEST_F(WorldTest, BlowUpFiresOnAnItemPushedThroughTheTable) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 0.8));
  world_.step(10);
  world_.setItemPose(id, at(0.7, -0.1, world_.tableTop() - 0.03));
  try {
    world_.step();
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("table"), std::string::npos);
  }
}

TEST_F(WorldTest, AnItemUnderTheTableIsNotABlowUp) {
  // Pushed off the near edge, an item can slide on under the table top: lost, not through it.
  const int id = world_.addItem(box(), at(0.7, -0.1, world_.tableTop() - 0.3));
  EXPECT_NO_THROW(world_.step(24));
  EXPECT_LT(world_.item(id).X_BM.translation().z(), world_.tableTop() - 0.3);
}

TEST_F(WorldTest, BlowUpFiresOnARunawaySpeed) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 1.2));
  world_.setItemVelocity(id, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d::Zero());
  EXPECT_THROW(world_.step(), SimulationError);
}

TEST_F(WorldTest, AnItemOffTheTableLandsOnTheFloorWithoutABlowUp) {
  const int id = world_.addItem(box(), at(1.5, -0.1, 0.3));
  EXPECT_NO_THROW(world_.step(480));
  EXPECT_NEAR(world_.item(id).X_BM.translation().z(), 0.015, 0.003);
}

TEST_F(WorldTest, AnItemSlidingSlowlyStaysAwake) {
  // Bullet's default sleeping speed (0.8 m/s) freezes an item still sliding at 0.2 m/s after
  // 2 s; the item must keep its motion.
  PhysicsConfig physics;
  physics.gravity = 0.0;
  World world(physics, TableSpec{});
  const int id = world.addItem(box(), at(0.5, -0.1, 1.2));
  world.setItemVelocity(id, Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d::Zero());
  world.step(3 * 240);
  const ItemState s = world.item(id);
  EXPECT_FALSE(s.sleeping);
  EXPECT_GT(s.X_BM.translation().x() - 0.5, 0.5);  // 0.56 m after 3 s with 5 %/s damping
}

TEST_F(WorldTest, ASettledItemIsAtRestAndAKickedOneIsNot) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 0.9));
  EXPECT_TRUE(world_.itemsAtRest(0.01, 0.1, 0.0));   // added with no velocity, in the air...
  EXPECT_FALSE(world_.itemsAtRest(0.01, 0.1, 0.2));  // ...but not still for any time
  world_.step(12);
  EXPECT_FALSE(world_.itemsAtRest(0.01, 0.1, 0.0));  // falling
  world_.step(480);
  EXPECT_TRUE(world_.itemsAtRest(0.01, 0.1, 0.2));
  world_.setItemVelocity(id, Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_FALSE(world_.itemsAtRest(0.01, 0.1, 0.0));
  EXPECT_TRUE(world_.itemsAtRest(0.03, 0.1, 0.0));
  EXPECT_FALSE(world_.itemsAtRest(0.03, 0.1, 0.2));  // a kick wakes it: its still time starts again
  world_.setItemVelocity(id, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.2));
  EXPECT_FALSE(world_.itemsAtRest(0.01, 0.1, 0.0));
}

TEST_F(WorldTest, SkippedStepsAdvanceTheClockAndMoveNothing) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 0.9));  // in the air: stepping would drop it
  world_.skipSteps(240);
  EXPECT_NEAR(world_.time(), 1.0, 1e-9);
  EXPECT_NEAR(world_.item(id).X_BM.translation().z(), 0.9, 1e-12);
}

TEST_F(WorldTest, AnItemAtRestFallsAsleep) {
  const int id = world_.addItem(box(), at(0.7, -0.1, 0.8));
  world_.step(5 * 240);
  EXPECT_TRUE(world_.item(id).sleeping);
}

// Two boxes 3 cm apart: their broadphase boxes, which Bullet's tree pads by 5 cm, overlap, but
// the boxes do not touch. Sliding one must not wake the other, and pushing one into the other must.
class ContactIslands : public ::testing::TestWithParam<bool> {};

TEST_P(ContactIslands, AnItemWakesOnlyWhenTouched) {
  const bool islands_by_contact = GetParam();
  PhysicsConfig physics;
  physics.islands_by_contact = islands_by_contact;
  World world(physics, TableSpec{});
  const ItemType& box = ItemLibrary::shipped().get("box_checker");  // 6 x 4 x 3 cm
  const int a = world.addItem(box, at(0.60, -0.1, 0.77));
  const int b = world.addItem(box, at(0.69, -0.1, 0.77));
  world.step(5 * 240);
  ASSERT_TRUE(world.item(a).sleeping && world.item(b).sleeping);

  world.setItemVelocity(a, Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d::Zero());  // away from b
  world.step(24);
  EXPECT_FALSE(world.item(a).sleeping);
  EXPECT_EQ(world.item(b).sleeping, islands_by_contact);

  world.step(5 * 240);
  ASSERT_TRUE(world.item(a).sleeping && world.item(b).sleeping);
  const double x_b = world.item(b).X_BM.translation().x();
  world.setItemVelocity(a, Eigen::Vector3d(1.0, 0, 0), Eigen::Vector3d::Zero());  // into b
  world.step(120);
  EXPECT_GT(world.item(b).X_BM.translation().x() - x_b, 0.005);
}

INSTANTIATE_TEST_SUITE_P(ByContactAndByBroadphase, ContactIslands, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "ByContact" : "ByBroadphase"; });

}  // namespace
}  // namespace singulate::sim
