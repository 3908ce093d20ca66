// A direct multibody solver: each island's constraint rows solved as one mixed linear complementarity problem
// (Bullet's btMultiBodyMLCPConstraintSolver with its Dantzig pivoting solve), in place of a fixed number of
// sequential-impulse iterations. Where the pivoting fails Bullet falls back to sequential impulse for that island
// step (counted: PhysicsCounters::solver_fallbacks).
//
// Two changes to Bullet's MLCP path:
// - Each row touching the robot keeps its own constraint force mixing, as sequential impulse applies it
//   (friction rows: the model's friction_stiffness; normal rows: the global CFM; motors and limits: none). Bullet's
//   MLCP instead adds the global CFM divided by the time step to every row and ignores the rows' own; rows
//   between rigid objects alone (Bullet's separate rigid block) still get that.
// - The Dantzig solve is serialised across threads: Bullet's Dantzig LCP keeps its failure flag in one
//   process-wide variable, so two worlds solving at once on pool threads could clear each other's failure and
//   the results would depend on thread timing.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

namespace scp {

class DirectSolver : public btMultiBodyMLCPConstraintSolver {
public:
    // Bullet's base only keeps the pointer; the member is constructed before any solve.
    DirectSolver() : btMultiBodyMLCPConstraintSolver(&dantzig_) {}

protected:
    void createMLCPFast(const btContactSolverInfo& info) override;
    bool solveMLCP(const btContactSolverInfo& info) override;

private:
    btDantzigSolver dantzig_;
};

}  // namespace scp
