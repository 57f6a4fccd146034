#include "sim/world/contact_islands.h"

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

namespace singulate::sim {

void ContactIslandManager::updateActivationState(btCollisionWorld* world, btDispatcher* dispatcher) {
  // Tags as Bullet numbers them (STATIC_SIMULATION_ISLAND_OPTIMIZATION, which Debian's build
  // defines): static and kinematic bodies get none, storeIslandActivationState relies on that.
  int index = 0;
  btCollisionObjectArray& objects = world->getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i) {
    btCollisionObject* object = objects[i];
    if (!object->isStaticOrKinematicObject()) object->setIslandTag(index++);
    object->setCompanionId(-1);
    object->setHitFraction(1.0);
  }
  initUnionFind(index);
  for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
    if (manifold->getNumContacts() == 0) continue;
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    if (a->mergesSimulationIslands() && b->mergesSimulationIslands())
      getUnionFind().unite(a->getIslandTag(), b->getIslandTag());
  }
}

ContactIslandWorld::ContactIslandWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                                       btMultiBodyConstraintSolver* solver, btCollisionConfiguration* config,
                                       bool islands_by_contact)
    : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, config) {
  if (!islands_by_contact) return;
  // Replace the manager the base built (with btAlignedAlloc and placement new, which it frees
  // only while it owns it).
  m_islandManager->~btSimulationIslandManager();
  btAlignedFree(m_islandManager);
  m_islandManager = &contact_islands_;
  m_ownsIslandManager = false;
}

}  // namespace singulate::sim
