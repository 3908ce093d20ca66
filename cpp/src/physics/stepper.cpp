#include "physics/stepper.h"

#include "physics/generalized_stepper.h"
#include "physics/world_impl.h"

namespace scp {

namespace {

// Sequential impulse and the direct solver: Bullet's own step, with the constraint solver the dynamics were made
// with.
class BulletStepper final : public Stepper {
public:
    explicit BulletStepper(btMultiBodyDynamicsWorld& dynamics) : dynamics_(dynamics) {}
    void step(double dt) override {
        dynamics_.stepSimulation(dt, 0, dt);  // maxSubSteps = 0: exactly one fixed step, no accumulator
    }

private:
    btMultiBodyDynamicsWorld& dynamics_;
};

}  // namespace

std::unique_ptr<btMultiBodyConstraintSolver> make_constraint_solver(const ModelOptions& options,
                                                                    PhysicsCounters& counters) {
    if (options.solver == SCP_SOLVER_DIRECT) {
        auto direct = std::make_unique<CountingDirectSolver>();
        direct->counters = &counters;
        return direct;
    }
    auto iterative = std::make_unique<SequentialImpulseSolver>();
    iterative->counters = &counters;
    return iterative;
}

void configure_constraint_solver(btContactSolverInfo& info, const ModelOptions& options) {
    info.m_numIterations = options.solver_iterations;
    info.m_leastSquaresResidualThreshold = options.solver_residual;
    // Two wheels on one rigid axle are statically indeterminate sideways: without compliance the solver may
    // settle on any split, and a pair of opposite wheel forces it picks can use up one wheel's friction (see
    // scp_model_options.friction_cfm).
    info.m_frictionCFM = options.friction_cfm;
    info.m_globalCfm = options.contact_cfm;
    info.m_numNonContactInnerIterations = options.solver_motor_sweeps;
    info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;  // randomised order would make replays diverge
    // Bullet's multibody world bounds the robot contacts' two friction impulses jointly by a circle unless told
    // otherwise; the rigid-body contacts always get a box.
    if (options.friction_shape == SCP_FRICTION_BOX) info.m_solverMode |= SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
    // Bullet batches islands of fewer than 128 rows into one solve. Sequential impulse is cheap per row, but a
    // pivoting solve costs about the cube of its rows: a settle with every scene object awake (500 rows in one
    // batch) took 20 ms a step. The direct solver takes each island on its own.
    if (options.solver == SCP_SOLVER_DIRECT) info.m_minimumSolverBatchSize = 1;
    // Motors, limits and robot contacts start each step from the last step's impulses; the caches that hold
    // them are cleared at every restore (canonicalize_caches), so both branches of an experiment start alike.
    if (options.solver_warm_start > 0.0) {
        info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
        info.m_articulatedWarmstartingFactor = options.solver_warm_start;
    }
}

std::unique_ptr<Stepper> make_stepper(World::Impl& world) {
    if (world.model->options.solver == SCP_SOLVER_GENERALIZED) return std::make_unique<GeneralizedStepper>(world);
    return std::make_unique<BulletStepper>(*world.dynamics);
}

}  // namespace scp
