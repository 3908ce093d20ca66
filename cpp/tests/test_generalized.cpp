// The generalized-coordinate solver: its dynamics agree with Bullet's articulated-body pass, and a world stepped
// with it falls, rests, swings, drives and replays as physics and the default solver say it should.
#include <Eigen/Cholesky>

#include <cmath>
#include <random>

#include "physics/tree_dynamics.h"
#include "physics/world_impl.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

ModelOptions generalized() {
    ModelOptions options;
    options.solver = SCP_SOLVER_GENERALIZED;
    return options;
}

// Bullet's own forward dynamics (the articulated-body algorithm) for the multibody's current velocities and
// the forces added to it: the generalized acceleration, from the velocity change over a tiny step.
Eigen::VectorXd bullet_acceleration(btMultiBody& body, const Eigen::VectorXd& velocity) {
    const int n = body.getNumDofs() + (body.hasFixedBase() ? 0 : 6);
    const int offset = body.hasFixedBase() ? 0 : 6;
    auto set_velocity = [&](const Eigen::VectorXd& v) {
        if (offset) {
            body.setBaseOmega(btVector3(v[0], v[1], v[2]));
            body.setBaseVel(btVector3(v[3], v[4], v[5]));
        }
        for (int k = 0; k < body.getNumLinks(); ++k) body.setJointVel(k, v[offset + body.getLink(k).m_dofOffset]);
    };
    set_velocity(velocity);
    btAlignedObjectArray<btScalar> scratch_r;
    btAlignedObjectArray<btVector3> scratch_v;
    btAlignedObjectArray<btMatrix3x3> scratch_m;
    const double dt = 1e-6;
    body.computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, scratch_r, scratch_v, scratch_m, false, false, false);
    Eigen::VectorXd after(n);
    if (offset) {
        after.head<3>() = to_eigen(body.getBaseOmega());
        after.segment<3>(3) = to_eigen(body.getBaseVel());
    }
    for (int k = 0; k < body.getNumLinks(); ++k) after[offset + body.getLink(k).m_dofOffset] = body.getJointVel(k);
    set_velocity(velocity);
    return (after - velocity) / dt;
}

// A random configuration of the robot (base pose and joints), so the mass matrix is not the zero pose's.
void scramble(World& world, uint64_t seed) {
    btMultiBody& body = *world.internals().multibody;
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> angle(-1.0, 1.0);
    btTransform base = body.getBaseWorldTransform();
    base.setRotation(btQuaternion(btVector3(angle(random), angle(random), 1.0).normalized(), angle(random)));
    base.setOrigin(btVector3(angle(random), angle(random), 0.5 + angle(random)));
    body.setBaseWorldTransform(base);
    for (int k = 0; k < body.getNumLinks(); ++k)
        body.setJointPos(k, body.getLink(k).m_jointType == btMultibodyLink::ePrismatic ? 0.1 * angle(random)
                                                                                        : angle(random));
}

void expect_mass_matrix_inverts_bullets_dynamics(const std::string& robot) {
    auto model = make_model(asset("robots/" + robot + ".urdf"), "", generalized());
    World world(model);
    scramble(world, 11);
    btMultiBody& body = *world.internals().multibody;
    TreeDynamics tree(body);
    tree.update(body, Eigen::Vector3d::Zero());
    const Eigen::MatrixXd& mass = tree.mass_matrix();
    const int n = tree.dofs();
    ASSERT_EQ(n, body.getNumDofs() + 6);
    EXPECT_LT((mass - mass.transpose()).norm(), 1e-12 * mass.norm());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    // Column by column: a unit generalized force (torque about the base's centre of mass, force on it, one joint
    // torque) makes Bullet accelerate by M^-1 e_i; M times that acceleration must give e_i back.
    for (int i = 0; i < n; ++i) {
        body.clearForcesAndTorques();
        if (i < 3) body.addBaseTorque(to_bt(Eigen::Vector3d::Unit(i)));
        else if (i < 6) body.addBaseForce(to_bt(Eigen::Vector3d::Unit(i - 3)));
        for (int k = 0; k < body.getNumLinks(); ++k)
            if (tree.dof_of_link(k) == i) body.addJointTorque(k, 1.0);
        const Eigen::VectorXd acceleration = bullet_acceleration(body, zero);
        const Eigen::VectorXd force = mass * acceleration;
        EXPECT_LT((force - Eigen::VectorXd::Unit(n, i)).norm(), 1e-6) << robot << " column " << i;
    }
    // Bias forces: with velocities, gravity (as Bullet's world adds it, a force on every body) and Bullet's
    // damping, M qdd + bias = 0 for the acceleration Bullet finds.
    Eigen::VectorXd velocity(n);
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> speed(-1.0, 1.0);
    for (int i = 0; i < n; ++i) velocity[i] = speed(random);
    const Eigen::Vector3d gravity(0, 0, -9.81);
    body.clearForcesAndTorques();
    body.addBaseForce(to_bt(Eigen::Vector3d(body.getBaseMass() * gravity)));
    for (int k = 0; k < body.getNumLinks(); ++k) body.addLinkForce(k, to_bt(Eigen::Vector3d(body.getLinkMass(k) * gravity)));
    const Eigen::VectorXd acceleration = bullet_acceleration(body, velocity);
    for (int k = 0; k < body.getNumLinks(); ++k) body.setJointVel(k, velocity[tree.dof_of_link(k)]);
    body.setBaseOmega(to_bt(Eigen::Vector3d(velocity.head<3>())));
    body.setBaseVel(to_bt(Eigen::Vector3d(velocity.segment<3>(3))));
    tree.update(body, gravity);
    const Eigen::VectorXd residual = mass * acceleration + tree.bias();
    EXPECT_LT(residual.norm(), 1e-4 * (1.0 + tree.bias().norm())) << robot << " bias " << residual.transpose();
}

// A 10 m floor and one box (its mass, position and size as JSON arrays) far from the robot at the origin.
std::string floor_and_box(double mass, const std::string& position, const std::string& size) {
    return R"({"schema": "scpcore-scene/1", "name": "box", "rooms": [{"name": "room", "min": [-5, -5], "max": [5, 5]}],
  "elements": [
    {"name": "floor", "category": "floor", "pos": [0, 0, 0], "parts": [{"shape": "box", "size": [10, 10, 0.1], "offset": [0, 0, -0.05]}]},
    {"name": "box", "category": "object", "mass": )" + std::to_string(mass) + R"(, "pos": )" + position +
           R"(, "parts": [{"shape": "box", "size": )" + size + "}]}]}";
}


}  // namespace

TEST(Generalized, MassMatrixInvertsBulletsForwardDynamicsOnFetch) { expect_mass_matrix_inverts_bullets_dynamics("fetch"); }

TEST(Generalized, MassMatrixInvertsBulletsForwardDynamicsOnJackRabbot) {
    expect_mass_matrix_inverts_bullets_dynamics("jackrabbot");
}

TEST(Generalized, AnObjectInTheAirFallsAsSemiImplicitEulerSays) {
    TempFile scene(".json", floor_and_box(0.5, "[3, 3, 4]", "[0.1, 0.1, 0.1]"));
    auto model = make_model(asset("robots/fetch.urdf"), scene.path(), generalized());
    World world(model);
    const int box = body(*model, "box");
    const double z0 = world.body_pose(box).translation().z();
    const std::vector<double> hold(model->dof_joints.size(), 0.0);
    world.step(hold.data(), hold.size());  // 24 steps of 1/240 s: 0.1 s, far from the floor
    const int n = model->options.steps_per_action;
    const double dt = model->options.physics_dt;
    const double expected = z0 - model->options.gravity * dt * dt * n * (n + 1) / 2.0;
    EXPECT_NEAR(world.body_pose(box).translation().z(), expected, 1e-9);
    EXPECT_NEAR(world.body_velocity(box).first.z(), -model->options.gravity * dt * n, 1e-9);
}

TEST(Generalized, ABoxOnTheFloorRestsAtItsHeightWithoutSliding) {
    TempFile scene(".json", floor_and_box(2.0, "[3, 3, 0.1005]", "[0.3, 0.2, 0.2]"));
    auto model = make_model(asset("robots/fetch.urdf"), scene.path(), generalized());
    World world(model);
    const int box = body(*model, "box");
    const Eigen::Vector3d start = world.body_pose(box).translation();
    const std::vector<double> hold(model->dof_joints.size(), 0.0);
    for (int i = 0; i < 20; ++i) world.step(hold.data(), hold.size());
    const Eigen::Isometry3d end = world.body_pose(box);
    EXPECT_NEAR(end.translation().z(), 0.1, 1e-3);  // its half height, to the penetration the contacts allow
    EXPECT_LT((end.translation() - start).head<2>().norm(), 1e-5);
    EXPECT_LT(std::fabs(end.linear()(2, 2) - 1.0), 1e-6);  // not tipped
    EXPECT_LT(world.body_velocity(box).first.norm(), 1e-3);
}

TEST(Generalized, APendulumKeepsTheEnergyItsOwnEquationsOfMotionKeep) {
    TempFile urdf(".urdf", kPendulumUrdf);
    ModelOptions options = generalized();
    options.camera_link = "bob";
    options.self_collision = false;
    auto model = make_model(urdf.path(), "", options);
    World world(model);
    btMultiBody& body = *world.internals().multibody;
    const double q0 = 0.5;
    body.setJointPos(0, q0);
    world.internals().refresh_robot_kinematics();
    // The equation of motion of this pendulum with Bullet's multibody damping (k = 0.04 on the bob's velocity
    // and angular velocity, each times 1 + its magnitude), integrated finely with RK4.
    const double m = 1.0, l = 0.5, g = model->options.gravity, inertia = 0.01, k = body.getLinearDamping();
    const double pivot_inertia = inertia + m * l * l;
    auto acceleration = [&](double q, double w) {
        const double drag = k * (1.0 + std::fabs(l * w)) * m * l * l * w + k * (1.0 + std::fabs(w)) * inertia * w;
        return (-m * g * l * std::sin(q) - drag) / pivot_inertia;
    };
    auto energy = [&](double q, double w) { return 0.5 * pivot_inertia * w * w + m * g * l * (1.0 - std::cos(q)); };
    double q = q0, w = 0.0;
    const double h = 1e-4;
    for (int i = 0; i < 100000; ++i) {  // 10 s
        const double k1q = w, k1w = acceleration(q, w);
        const double k2q = w + 0.5 * h * k1w, k2w = acceleration(q + 0.5 * h * k1q, w + 0.5 * h * k1w);
        const double k3q = w + 0.5 * h * k2w, k3w = acceleration(q + 0.5 * h * k2q, w + 0.5 * h * k2w);
        const double k4q = w + h * k3w, k4w = acceleration(q + h * k3q, w + h * k3w);
        q += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
        w += h / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w);
    }
    const double expected = energy(q, w);
    std::vector<double> none(model->dof_joints.size(), 0.0);
    for (int i = 0; i < 100; ++i) world.step(none.data(), none.size());  // 10 s
    ASSERT_NEAR(world.time(), 10.0, 1e-9);
    const double simulated = energy(body.getJointPos(0), body.getJointVel(0));
    EXPECT_LT(expected, 0.8 * energy(q0, 0.0));  // the damping matters here
    EXPECT_NEAR(simulated / expected, 1.0, 0.01);
}

TEST(Generalized, TheTorsoStopsAtItsLimitAndAHeldArmStaysPut) {
    auto model = make_model(asset("robots/fetch.urdf"), "", generalized());
    World world(model);
    const int torso = dof(*model, "torso_lift_joint");
    play(world, torso, 1.0, 40);  // 4 s at up to 0.1 m/s: far past the 0.386 m limit
    std::vector<double> q(model->dof_joints.size());
    world.joint_positions(q.data());
    const RobotJoint& joint = model->robot.joints[model->dof_joints[torso]];
    EXPECT_NEAR(q[torso], joint.upper, 2e-3);
    const std::vector<double> held = q;
    play(world, torso, 0.0, 30);  // 3 s held: gravity on the arm, motors against it
    world.joint_positions(q.data());
    for (size_t d = 0; d < q.size(); ++d) {
        const std::string& name = model->robot.joints[model->dof_joints[d]].name;
        if (name.find("wheel") != std::string::npos) continue;
        EXPECT_NEAR(q[d], held[d], 2e-3) << name;
    }
}

TEST(Generalized, WheelsDriveTheBaseAsUnderTheDefaultSolverWithAndWithoutFrictionCompliance) {
    // A curve (right wheel at full speed, left at half) for 1 s: under the default solver with its friction
    // compliance, and under the generalized one with and without it. Without compliance sequential impulse may
    // let the two wheels fight over the split of friction; the generalized problem is strictly convex, so its
    // split is unique either way (the same path twice), though not the same as with compliance: the rigid
    // wheels slip less sideways (measured 4.7 cm apart after 0.7 m).
    auto drive = [](ModelOptions options) {
        auto model = make_model(asset("robots/fetch.urdf"), "", options);
        World world(model);
        std::vector<double> actions(model->dof_joints.size(), 0.0);
        actions[dof(*model, "r_wheel_joint")] = 1.0;
        actions[dof(*model, "l_wheel_joint")] = 0.5;
        const Eigen::Isometry3d start = world.body_pose(1);
        for (int i = 0; i < 10; ++i) world.step(actions.data(), actions.size());
        return Eigen::Vector3d(start.inverse() * world.body_pose(1).translation());
    };
    const Eigen::Vector3d reference = drive(ModelOptions());
    ModelOptions compliant = generalized();
    ModelOptions rigid = generalized();
    rigid.friction_stiffness = SCP_STIFFNESS_RIGID;
    const Eigen::Vector3d with_compliance = drive(compliant), without = drive(rigid);
    for (const Eigen::Vector3d& moved : {with_compliance, without}) {
        EXPECT_GT(moved.x(), 0.5);
        EXPECT_GT(moved.y(), 0.1) << "the curve turns left";
    }
    // The same path as the default's to within 2 cm over about 0.7 m (the solvers' friction cones differ).
    EXPECT_LT((with_compliance - reference).norm(), 0.02) << reference.transpose() << " / " << with_compliance.transpose();
    EXPECT_EQ(drive(rigid), without);
}

TEST(Generalized, ArmPushingABoxReplaysBitForBitInTheSameAndInASecondWorld) {
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path(), generalized());
    World world(model), second(model);
    const std::vector<uint8_t> start = state_of(world);
    const int box = body(*model, "box");
    const Eigen::Vector3d before = world.body_pose(box).translation();
    world.clear_contact_log();
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    EXPECT_GT((world.body_pose(box).translation() - before).norm(), 0.03);
    bool touched = false;
    for (const ContactRecord& record : world.contact_log())
        touched = touched || (record.body_b == box && record.max_impulse > 0.0);
    EXPECT_TRUE(touched) << "the contact log names the arm on the box, with its impulse";
    const std::vector<uint8_t> end = state_of(world);
    world.set_state(start.data(), start.size());
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    EXPECT_EQ(state_of(world), end);
    second.set_state(start.data(), start.size());
    play(second, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    EXPECT_EQ(state_of(second), end);
}

TEST(Generalized, ObjectsSleepWhenStillAndTheCountersCountNewtonSteps) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), generalized());
    World world(model);
    world.sample_start(3, SamplerOptions());
    world.reset_physics_counters();
    const std::vector<double> hold(model->dof_joints.size(), 0.0);
    for (int i = 0; i < 30; ++i) world.step(hold.data(), hold.size());  // Bullet's 2 s to fall asleep, and more
    int awake = 0;
    for (const auto& object : world.internals().objects) awake += object->isActive();
    EXPECT_EQ(awake, 0) << "resting objects fall asleep";
    world.reset_physics_counters();
    for (int i = 0; i < 10; ++i) world.step(hold.data(), hold.size());
    const PhysicsCounters counters = world.physics_counters();
    EXPECT_EQ(counters.steps, 10 * model->options.steps_per_action);
    EXPECT_EQ(counters.island_solves, counters.steps);  // the robot's island alone
    EXPECT_GE(counters.iterations, counters.island_solves);
    EXPECT_LE(counters.iterations, 5 * counters.island_solves) << "a held robot needs a few Newton steps";
    EXPECT_GT(counters.contact_rows, 0);
    EXPECT_EQ(counters.solver_fallbacks, 0);
}
