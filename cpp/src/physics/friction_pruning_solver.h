// Bullet's multibody solver without the friction rows of frictionless contacts (Fetch's casters on the floor:
// 8 of a held robot's 16 friction rows). Such a row's cone has radius zero, so its impulse stays zero and it
// changes no velocity; Bullet still sets it up (one articulated-body pass) and visits it in every iteration.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <vector>

namespace scp {

class FrictionPruningSolver : public btMultiBodyConstraintSolver {
protected:
    void convertContacts(btPersistentManifold** manifolds, int manifold_count, const btContactSolverInfo& info) override;

private:
    std::vector<int> kept_pair_;  // per normal row: its friction pair after pruning; reused, not reallocated
};

}  // namespace scp
