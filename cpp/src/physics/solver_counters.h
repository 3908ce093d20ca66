// Bullet's multibody solvers and world, unchanged in what they compute, counting the work of each step: how
// many constraint rows the solver sets up, how many iterations it runs (and, for the direct solver, how often it
// fell back to iterations), and the time of each stage. These figures show where a step's cost goes (scp-bench
// bench prints them next to the peers' stage times).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <chrono>

#include "physics/direct_solver.h"
#include "physics/friction_pruning_solver.h"
#include "physics/physics_counters.h"

namespace scp {

// Seconds of wall time since start: the stage timings of PhysicsCounters.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <class Solver>
class Counting : public Solver {
public:
    PhysicsCounters* counters = nullptr;

protected:
    using Clock = std::chrono::steady_clock;

    btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int body_count, btPersistentManifold** manifolds,
                                          int manifold_count, btTypedConstraint** constraints, int constraint_count,
                                          const btContactSolverInfo& info, btIDebugDraw* debug) override {
        const auto started = Clock::now();
        const btScalar result = Solver::solveGroupCacheFriendlySetup(bodies, body_count, manifolds, manifold_count,
                                                                     constraints, constraint_count, info, debug);
        if (counters) counters->setup_s += seconds_since(started);
        return result;
    }

    btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int body_count,
                                               btPersistentManifold** manifolds, int manifold_count,
                                               btTypedConstraint** constraints, int constraint_count,
                                               const btContactSolverInfo& info, btIDebugDraw* debug) override {
        const auto started = Clock::now();
        // The direct solver runs iterations only when it falls back; a stale count must not be added.
        this->m_analyticsData.m_numIterationsUsed = 0;
        const int64_t fallbacks_before = fallbacks_of(*this);
        const btScalar result = Solver::solveGroupCacheFriendlyIterations(
            bodies, body_count, manifolds, manifold_count, constraints, constraint_count, info, debug);
        if (!counters) return result;
        counters->iterate_s += seconds_since(started);
        ++counters->island_solves;
        counters->iterations += this->m_analyticsData.m_numIterationsUsed;
        counters->solver_fallbacks += fallbacks_of(*this) - fallbacks_before;
        // Rows of the multibody solver and of the rigid-body solver it extends (object-object contacts).
        counters->contact_rows += this->m_multiBodyNormalContactConstraints.size() +
                                  this->m_tmpSolverContactConstraintPool.size();
        counters->friction_rows += this->m_multiBodyFrictionContactConstraints.size() +
                                   this->m_multiBodyTorsionalFrictionContactConstraints.size() +
                                   this->m_multiBodySpinningFrictionContactConstraints.size() +
                                   this->m_tmpSolverContactFrictionConstraintPool.size() +
                                   this->m_tmpSolverContactRollingFrictionConstraintPool.size();
        counters->joint_rows += this->m_multiBodyNonContactConstraints.size() +
                                this->m_tmpSolverNonContactConstraintPool.size();
        return result;
    }

private:
    static int64_t fallbacks_of(const btMultiBodyConstraintSolver&) { return 0; }
    static int64_t fallbacks_of(const btMultiBodyMLCPConstraintSolver& solver) { return solver.getNumFallbacks(); }
};

using SequentialImpulseSolver = Counting<FrictionPruning<btMultiBodyConstraintSolver>>;
using CountingDirectSolver = Counting<FrictionPruning<DirectSolver>>;

class CountingDynamicsWorld : public btMultiBodyDynamicsWorld {
public:
    using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
    PhysicsCounters* counters = nullptr;

    void performDiscreteCollisionDetection() override;

    // The parts of a step the generalized solver takes from Bullet: building the islands and putting those
    // that stay still to sleep (and waking those touched), then the sleep timers after the step.
    void update_islands() {
        calculateSimulationIslands();
        getSimulationIslandManager()->buildIslands(getDispatcher(), this);
    }
    void update_sleeping(double dt) { updateActivationState(dt); }
};

}  // namespace scp
