// What a world's physics steps cost: constraint rows, solver iterations and time per stage (filled by
// physics/solver_counters.h, which keeps Bullet out of this header).
#pragma once

#include <cstdint>

namespace scp {

struct PhysicsCounters {
    int64_t steps = 0;
    int64_t island_solves = 0;   // one per awake island with constraints, per step
    int64_t iterations = 0;      // solver iterations, summed over island solves
    int64_t contact_rows = 0;    // normal contact rows, summed over island solves
    int64_t friction_rows = 0;   // friction rows (two per contact point with friction)
    int64_t joint_rows = 0;      // motor and joint-limit rows
    double collision_s = 0.0;    // broadphase and narrowphase
    double setup_s = 0.0;        // solver setup: Jacobians, effective masses, warm start
    double iterate_s = 0.0;      // solver iterations
    int64_t solver_fallbacks = 0;  // direct solver: island solves that fell back to sequential impulse
    int64_t unconverged_solves = 0;  // generalized solver: Newton solves stopped at their step limit
    double step_s = 0.0;         // whole physics steps (collision, solver, integration, the engine's own work)

    PhysicsCounters& operator+=(const PhysicsCounters& other);
};

}  // namespace scp
