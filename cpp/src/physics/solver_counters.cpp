#include "physics/solver_counters.h"

#include <chrono>

namespace scp {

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
    solver_fallbacks += other.solver_fallbacks;
    unconverged_solves += other.unconverged_solves;
    step_s += other.step_s;
    return *this;
}

void CountingDynamicsWorld::performDiscreteCollisionDetection() {
    const auto started = std::chrono::steady_clock::now();
    btMultiBodyDynamicsWorld::performDiscreteCollisionDetection();
    if (counters) counters->collision_s += seconds_since(started);
}

}  // namespace scp
