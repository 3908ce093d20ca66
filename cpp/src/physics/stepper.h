// How a world's bodies move in one physics step: one implementation per solver, chosen once when the world is made
// (make_stepper). Sequential impulse and the direct solver are Bullet's own step with the constraint solver the
// world's dynamics were made with (make_constraint_solver, configured by configure_constraint_solver); the
// generalized solver is its own (generalized_stepper.h). World::Impl keeps the state and what every solver shares:
// the drives, the contacts and their log, sleeping.
#pragma once

#include <memory>

#include "physics/world.h"

class btMultiBodyConstraintSolver;
struct btContactSolverInfo;

namespace scp {

struct ModelOptions;
struct PhysicsCounters;

class Stepper {
public:
    virtual ~Stepper() = default;
    virtual void step(double dt) = 0;
};

// The constraint solver a world's Bullet dynamics are made with: the direct solver's pivoting for
// SCP_SOLVER_DIRECT, sequential impulse otherwise (the generalized solver keeps Bullet's dynamics for collision
// detection and islands only); each counts its work into counters.
std::unique_ptr<btMultiBodyConstraintSolver> make_constraint_solver(const ModelOptions& options,
                                                                    PhysicsCounters& counters);
// The Bullet solver settings the model options ask for.
void configure_constraint_solver(btContactSolverInfo& info, const ModelOptions& options);
// The stepper of the world's solver; made once the world's bodies are built.
std::unique_ptr<Stepper> make_stepper(World::Impl& world);

}  // namespace scp
