// Bullet's multibody solvers without the friction rows of frictionless contacts (Fetch's casters on the floor:
// 8 of a held robot's 16 friction rows). Such a row's cone has radius zero, so its impulse stays zero and it
// changes no velocity; Bullet still sets it up (one articulated-body pass) and visits it in every iteration.
// A template over the solver, since the sequential-impulse and the direct solver derive from Bullet's multibody
// solver separately.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <vector>

namespace scp {

// Drops the friction pairs of frictionless contacts but one, which every frictionless normal row then points at.
void prune_frictionless_pairs(btMultiBodyConstraintArray& normals, btMultiBodyConstraintArray& frictions,
                              const btContactSolverInfo& info, std::vector<int>& kept_pair);

template <class Solver>
class FrictionPruning : public Solver {
protected:
    void convertContacts(btPersistentManifold** manifolds, int manifold_count, const btContactSolverInfo& info) override {
        Solver::convertContacts(manifolds, manifold_count, info);
        prune_frictionless_pairs(this->m_multiBodyNormalContactConstraints, this->m_multiBodyFrictionContactConstraints,
                                 info, kept_pair_);
    }

private:
    std::vector<int> kept_pair_;  // per normal row: its friction pair after pruning; reused, not reallocated
};

}  // namespace scp
