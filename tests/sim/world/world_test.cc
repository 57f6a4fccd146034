#include "sim/world/world.h"

#include <gtest/gtest.h>

#include <limits>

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

}  // namespace
}  // namespace singulate::sim
