#pragma once
// Simulation islands joined by contact, not by broadphase overlap.
//
// Bullet joins two bodies into one island (solved together, asleep only together) as soon as their
// broadphase boxes overlap, and the dynamic tree pads every box by 5 cm. The PR2's motor-held arm
// never sleeps, so every item within ~10 cm of an arm link would stay awake with it, items 5 cm
// apart in a pile would wake together, and a settled pile beside the arm would never fall asleep.
// Here bodies share an island only while a contact manifold between them holds a point, which is
// what the solver couples anyway.

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

namespace singulate::sim {

class ContactIslandManager final : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher* dispatcher) override;
};

/// A multibody world whose islands are joined by contact (ContactIslandManager) when
/// `islands_by_contact`, and by Bullet's broadphase overlap otherwise.
class ContactIslandWorld final : public btMultiBodyDynamicsWorld {
 public:
  ContactIslandWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btMultiBodyConstraintSolver* solver,
                     btCollisionConfiguration* config, bool islands_by_contact);

 private:
  ContactIslandManager contact_islands_;
};

}  // namespace singulate::sim
