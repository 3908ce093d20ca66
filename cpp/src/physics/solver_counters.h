// Bullet's multibody solver and world, unchanged in what they compute, counting the work of each step: how
// many constraint rows the solver sets up, how many iterations it runs, and the time of each stage. These
// figures show where a step's cost goes (scp-bench bench prints them next to the peers' stage times).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "physics/friction_pruning_solver.h"
#include "physics/physics_counters.h"

namespace scp {

class CountingSolver : public FrictionPruningSolver {
public:
    PhysicsCounters* counters = nullptr;

protected:
    btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int body_count, btPersistentManifold** manifolds,
                                          int manifold_count, btTypedConstraint** constraints, int constraint_count,
                                          const btContactSolverInfo& info, btIDebugDraw* debug) override;
    btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int body_count,
                                               btPersistentManifold** manifolds, int manifold_count,
                                               btTypedConstraint** constraints, int constraint_count,
                                               const btContactSolverInfo& info, btIDebugDraw* debug) override;
};

class CountingDynamicsWorld : public btMultiBodyDynamicsWorld {
public:
    using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
    PhysicsCounters* counters = nullptr;

    void performDiscreteCollisionDetection() override;
};

}  // namespace scp
