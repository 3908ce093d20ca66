#include "physics/stepper.h"

#include "model/row_constants.h"
#include "physics/generalized_stepper.h"
#include "physics/world_impl.h"

namespace scp {

namespace {

// Bullet's split-impulse turn error reduction, 0.1 at 1/240 s, as a time constant (9 steps of 1/240 s).
constexpr double kSplitImpulseTurnTimeConstant = 9.0 / 240.0;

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
    // Every row's per-step constants from the model's physical ones at this step (model/row_constants.h): the
    // error reduction of contacts (erp2), of joint limits (erp2, and erp past the split-impulse depth) and of
    // friction anchors, and the mixing of friction and contact rows. Two wheels on one rigid axle are
    // statically indeterminate sideways: without friction compliance the solver may settle on any split, and a
    // pair of opposite wheel forces it picks can use up one wheel's friction (scp_model_options.friction_stiffness).
    const double dt = options.physics_dt, time_constant = options.constraint_time_constant;
    info.m_erp = info.m_erp2 = info.m_frictionERP = error_reduction(dt, time_constant);
    info.m_frictionCFM = constraint_mixing(options.friction_stiffness, dt, time_constant);
    info.m_globalCfm = constraint_mixing(options.contact_stiffness, dt, time_constant);
    // A rigid object pushed deeper than the split-impulse depth (4 cm) is moved out without gaining velocity,
    // and its rotation by this fraction per step (Bullet's 0.1 at 1/240 s).
    info.m_splitImpulseTurnErp = error_reduction(dt, kSplitImpulseTurnTimeConstant);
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
