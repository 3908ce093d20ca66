#include "physics/solver_counters.h"

#include <chrono>

namespace scp {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

PhysicsCounters& PhysicsCounters::operator+=(const PhysicsCounters& other) {
    steps += other.steps;
    island_solves += other.island_solves;
    iterations += other.iterations;
    contact_rows += other.contact_rows;
    friction_rows += other.friction_rows;
    joint_rows += other.joint_rows;
    collision_s += other.collision_s;
    setup_s += other.setup_s;
    iterate_s += other.iterate_s;
    step_s += other.step_s;
    return *this;
}

btScalar CountingSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int body_count,
                                                      btPersistentManifold** manifolds, int manifold_count,
                                                      btTypedConstraint** constraints, int constraint_count,
                                                      const btContactSolverInfo& info, btIDebugDraw* debug) {
    const auto started = Clock::now();
    const btScalar result = FrictionPruningSolver::solveGroupCacheFriendlySetup(
        bodies, body_count, manifolds, manifold_count, constraints, constraint_count, info, debug);
    if (counters) counters->setup_s += seconds_since(started);
    return result;
}

btScalar CountingSolver::solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int body_count,
                                                           btPersistentManifold** manifolds, int manifold_count,
                                                           btTypedConstraint** constraints, int constraint_count,
                                                           const btContactSolverInfo& info, btIDebugDraw* debug) {
    const auto started = Clock::now();
    const btScalar result = FrictionPruningSolver::solveGroupCacheFriendlyIterations(
        bodies, body_count, manifolds, manifold_count, constraints, constraint_count, info, debug);
    if (!counters) return result;
    counters->iterate_s += seconds_since(started);
    ++counters->island_solves;
    counters->iterations += m_analyticsData.m_numIterationsUsed;
    // Rows of the multibody solver and of the rigid-body solver it extends (object-object contacts).
    counters->contact_rows += m_multiBodyNormalContactConstraints.size() + m_tmpSolverContactConstraintPool.size();
    counters->friction_rows += m_multiBodyFrictionContactConstraints.size() +
                               m_multiBodyTorsionalFrictionContactConstraints.size() +
                               m_multiBodySpinningFrictionContactConstraints.size() +
                               m_tmpSolverContactFrictionConstraintPool.size() +
                               m_tmpSolverContactRollingFrictionConstraintPool.size();
    counters->joint_rows += m_multiBodyNonContactConstraints.size() + m_tmpSolverNonContactConstraintPool.size();
    return result;
}

void CountingDynamicsWorld::performDiscreteCollisionDetection() {
    const auto started = Clock::now();
    btMultiBodyDynamicsWorld::performDiscreteCollisionDetection();
    if (counters) counters->collision_s += seconds_since(started);
}

}  // namespace scp
