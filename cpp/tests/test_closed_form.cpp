// Closed-form cases (issue 50): what physics says, not what another setting of the engine says. Each case runs
// under every solver at the default step (1/240 s, 50 iterations) and at a converged setting (1/3840 s, 1000
// iterations without early exit), and must land within 1 % at the converged setting and within its stated error
// at the default step. The errors stated are a little above those measured when the cases were written
// (docs/physics.md, "Closed-form cases"), so that a change that makes one worse fails.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "physics/world_impl.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Setting {
    const char* name;
    int substeps;  // physics steps per 1/240 s
    int iterations;
    bool converged;
};
const Setting kDefault{"1/240 s", 1, 50, false};
const Setting kConverged{"1/3840 s, converged", 16, 1000, true};

const scp_solver_kind kSolvers[] = {SCP_SOLVER_SEQUENTIAL_IMPULSE, SCP_SOLVER_DIRECT, SCP_SOLVER_GENERALIZED};
const char* solver_name(scp_solver_kind solver) {
    return solver == SCP_SOLVER_SEQUENTIAL_IMPULSE ? "sequential impulse"
                                                   : solver == SCP_SOLVER_DIRECT ? "direct" : "generalized";
}

// One action lasts 1/240 s whatever the step, so that each case samples at the same times.
ModelOptions options_for(scp_solver_kind solver, const Setting& setting) {
    ModelOptions options;
    options.solver = solver;
    options.physics_dt = 1.0 / (240.0 * setting.substeps);
    options.steps_per_action = setting.substeps;
    options.solver_iterations = setting.iterations;
    if (setting.substeps > 1) options.solver_residual = 0.0;  // every iteration, no early exit
    return options;
}


// The pendulum's period from 0.05 rad, over five periods (upward zero crossings, interpolated between samples).
double pendulum_period(scp_solver_kind solver, const Setting& setting) {
    TempFile urdf(".urdf", kPendulumUrdf);
    ModelOptions options = options_for(solver, setting);
    options.camera_link = "bob";
    options.self_collision = 0;
    auto model = make_model(urdf.path(), "", options);
    World world(model);
    btMultiBody& body = *world.internals().multibody;
    body.setJointPos(0, 0.05);
    world.internals().refresh_robot_kinematics();
    const std::vector<double> none(model->dof_joints.size(), 0.0);
    std::vector<double> crossings;
    double previous = body.getJointPos(0), time = 0.0;
    while (crossings.size() < 6 && time < 20.0) {
        world.step(none.data(), none.size());
        const double now = world.time(), q = body.getJointPos(0);
        if (previous < 0.0 && q >= 0.0) crossings.push_back(time + (now - time) * (-previous) / (q - previous));
        previous = q;
        time = now;
    }
    EXPECT_EQ(crossings.size(), 6u);
    return (crossings.back() - crossings.front()) / 5.0;
}

std::string ramp_scene(double degrees, double box_friction, double uphill_m) {
    const double theta = degrees * kPi / 180.0;
    const double nx = std::sin(theta), nz = std::cos(theta);   // the ramp's normal
    const double tx = std::cos(theta), tz = -std::sin(theta);  // down the ramp
    const double lift = 0.05 + 0.1 + 1e-4;                       // the ramp's half thickness, the box's half size
    const double x = -uphill_m * tx + lift * nx, z = 1.5 - uphill_m * tz + lift * nz;
    char text[2048];
    std::snprintf(text, sizeof text, R"({"schema": "scpcore-scene/1", "name": "ramp",
  "elements": [
    {"name": "floor", "category": "floor", "pos": [0, 0, 0], "parts": [{"shape": "box", "size": [12, 12, 0.1], "offset": [0, 0, -0.05]}]},
    {"name": "ramp", "category": "furniture", "pos": [0, 4, 1.5], "friction": 1.0,
     "parts": [{"shape": "box", "size": [4, 1, 0.1], "rpy_deg": [0, %.17g, 0]}]},
    {"name": "box", "category": "object", "mass": 1.0, "friction": %.17g, "pos": [%.17g, 4, %.17g],
     "parts": [{"shape": "box", "size": [0.2, 0.2, 0.2], "rpy_deg": [0, %.17g, 0]}]}]})",
                  degrees, box_friction, x, z, degrees);
    return text;
}

struct Slide {
    double acceleration;  // along the ramp, down, m/s^2, from 0.25 s to 1 s
    double travel;        // along the ramp, m, after 2 s
};

// The pendulum hanging still as the robot a scene needs: nothing of it touches the scene, or moves.
std::shared_ptr<const Model> stand_with(const std::string& scene_path, scp_solver_kind solver, const Setting& setting) {
    TempFile urdf(".urdf", kPendulumUrdf);
    ModelOptions options = options_for(solver, setting);
    options.camera_link = "bob";
    options.self_collision = 0;
    return make_model(urdf.path(), scene_path, options);
}

// A 1 kg box on a ramp of `degrees` with friction box_friction x 1 (Bullet multiplies the two).
Slide box_on_ramp(scp_solver_kind solver, const Setting& setting, double degrees, double box_friction) {
    TempFile scene(".json", ramp_scene(degrees, box_friction, 1.2));
    auto model = stand_with(scene.path(), solver, setting);
    World world(model);
    const int box = body(*model, "box");
    const double theta = degrees * kPi / 180.0;
    const Eigen::Vector3d down(std::cos(theta), 0.0, -std::sin(theta));
    const Eigen::Vector3d start = world.body_pose(box).translation();
    const std::vector<double> hold(model->dof_joints.size(), 0.0);
    double v_early = 0.0, v_late = 0.0;
    for (int action = 1; action <= 480; ++action) {
        world.step(hold.data(), hold.size());
        if (action == 60) v_early = world.body_velocity(box).first.dot(down);
        if (action == 240) v_late = world.body_velocity(box).first.dot(down);
    }
    return {(v_late - v_early) / 0.75, (world.body_pose(box).translation() - start).dot(down)};
}

struct Rest {
    double drift;  // horizontal, m, over 10 s
    double height_error;
    double speed;
};

// A 2 kg box set 0.5 mm above the floor, far from the robot, for 10 s.
Rest box_at_rest(scp_solver_kind solver, const Setting& setting) {
    const std::string scene_text = R"({"schema": "scpcore-scene/1", "name": "rest",
  "elements": [
    {"name": "floor", "category": "floor", "pos": [0, 0, 0], "parts": [{"shape": "box", "size": [10, 10, 0.1], "offset": [0, 0, -0.05]}]},
    {"name": "box", "category": "object", "mass": 2.0, "pos": [3, 3, 0.1005], "parts": [{"shape": "box", "size": [0.3, 0.2, 0.2]}]}]})";
    TempFile scene(".json", scene_text);
    auto model = stand_with(scene.path(), solver, setting);
    World world(model);
    const int box = body(*model, "box");
    const Eigen::Vector3d start = world.body_pose(box).translation();
    const std::vector<double> hold(model->dof_joints.size(), 0.0);
    for (int action = 0; action < 2400; ++action) world.step(hold.data(), hold.size());
    const Eigen::Vector3d end = world.body_pose(box).translation();
    return {(end - start).head<2>().norm(), std::fabs(end.z() - 0.1), world.body_velocity(box).first.norm()};
}

// A cart, its root frame on the floor: a 4 kg chassis on two 1 kg wheels (radius 0.1 m, 0.005 kg m^2 about the
// axle, friction 1) and a frictionless caster in front, so that the floor pushes it forward only through the
// wheels. Three supports carry it (a fourth would leave the split of its weight to the solver, which may take it
// off the wheels). Each wheel's motor is told a velocity it never reaches, so it gives its full effort, 0.2 N m,
// every step.
constexpr double kWheelRadius = 0.1, kWheelInertia = 0.005, kWheelTorque = 0.2;
constexpr double kCartMass = 4.0 + 2.0 * 1.0 + 0.01;
// One driven wheel on the chassis, `side` metres to its left.
std::string cart_wheel(const std::string& name, double side) {
    char text[1024];
    std::snprintf(text, sizeof text, R"(
  <joint name="%s_joint" type="continuous">
    <parent link="chassis"/><child link="%s"/><origin xyz="0 %.17g 0.1"/><axis xyz="0 1 0"/>
    <limit effort="0.2" velocity="1000"/>
  </joint>
  <link name="%s">
    <inertial><mass value="1"/><inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0025"/></inertial>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
    <contact><lateral_friction value="1.0"/></contact>
  </link>)",
                  name.c_str(), name.c_str(), side, name.c_str());
    return text;
}

std::string cart_urdf() {
    return std::string(R"(<?xml version="1.0"?>
<robot name="cart">
  <link name="chassis">
    <inertial><origin xyz="0.05 0 0.1"/><mass value="4"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.06"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.2 0.05"/></geometry></collision>
  </link>)") +
           cart_wheel("left_wheel", 0.15) + cart_wheel("right_wheel", -0.15) + R"(
  <joint name="front_caster_joint" type="fixed">
    <parent link="chassis"/><child link="front_caster"/><origin xyz="0.15 0 0.05"/>
  </joint>
  <link name="front_caster">
    <inertial><mass value="0.01"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
    <contact><lateral_friction value="0.0"/></contact>
  </link>
</robot>
)";
}

// The rolling cart's forward speed and travel after `seconds` from rest, in closed form up to a quadrature: with
// no slip, (m + 2 I / r^2) dv/dt = 2 torque / r - damping(v), where damping(v) is Bullet's multibody damping
// (0.04 (1 + |v|) times each link's momentum, and the same of each wheel's spin, I w (0.04 (1 + |w|)) at w = v /
// r, through the wheel's radius), a force of the model. Integrated by RK4 at 1e-5 s (error below 1e-12).
std::pair<double, double> rolling_cart(double seconds) {
    const double k = 0.04, r = kWheelRadius, m = kCartMass, inertia = kWheelInertia;
    auto acceleration = [&](double v) {
        const double w = v / r;
        const double damping = m * v * (k + k * std::fabs(v)) + 2.0 * inertia * w * (k + k * std::fabs(w)) / r;
        return (2.0 * kWheelTorque / r - damping) / (m + 2.0 * inertia / (r * r));
    };
    double v = 0.0, x = 0.0;
    const double h = 1e-5;
    for (int i = 0; i < static_cast<int>(std::lround(seconds / h)); ++i) {
        const double k1 = acceleration(v), k2 = acceleration(v + 0.5 * h * k1), k3 = acceleration(v + 0.5 * h * k2),
                     k4 = acceleration(v + h * k3);
        x += h * (v + h * (k1 + k2 + k3) / 6.0);
        v += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    }
    return {v, x};
}

struct Roll {
    double speed;   // forward, m/s, after 1 s of full torque
    double travel;  // forward, m
    double slip;    // wheel angle x r - travel, m
};

Roll cart_rolling(scp_solver_kind solver, const Setting& setting) {
    const std::string scene_text = R"({"schema": "scpcore-scene/1", "name": "flat",
  "elements": [
    {"name": "floor", "category": "floor", "pos": [0, 0, 0], "friction": 1.0, "parts": [{"shape": "box", "size": [20, 20, 0.1], "offset": [0, 0, -0.05]}]}]})";
    TempFile urdf(".urdf", cart_urdf());
    TempFile scene(".json", scene_text);
    ModelOptions options = options_for(solver, setting);
    options.camera_link = "chassis";
    options.self_collision = 0;
    auto model = make_model(urdf.path(), scene.path(), options);
    World world(model);
    std::vector<double> actions(model->dof_joints.size(), 0.0);
    for (int action = 0; action < 60; ++action) world.step(actions.data(), actions.size());  // settle, 0.25 s
    const int chassis = body(*model, "chassis");
    const Eigen::Vector3d start = world.body_pose(chassis).translation();
    std::vector<double> q0(actions.size()), q1(actions.size());
    world.joint_positions(q0.data());
    actions.assign(actions.size(), 1.0);
    for (int action = 0; action < 240; ++action) world.step(actions.data(), actions.size());
    world.joint_positions(q1.data());
    const double travel = (world.body_pose(chassis).translation() - start).x();
    const double rolled = 0.5 * (q1[0] - q0[0] + q1[1] - q0[1]) * kWheelRadius;
    return {world.body_velocity(chassis).first.x(), travel, rolled - travel};
}

}  // namespace

TEST(ClosedForm, APendulumSwingsAtItsSmallAnglePeriod) {
    // T = 2 pi sqrt(I / (m g l)) (1 + q0^2 / 16) about the hinge, I = 0.01 + 1 x 0.5^2, q0 = 0.05 rad; Bullet's
    // multibody damping (0.04) lengthens it by less than 0.001 %.
    const double expected = 2.0 * kPi * std::sqrt(0.26 / (1.0 * 9.81 * 0.5)) * (1.0 + 0.05 * 0.05 / 16.0);
    for (scp_solver_kind solver : kSolvers) {
        for (const Setting& setting : {kDefault, kConverged}) {
            const double period = pendulum_period(solver, setting);
            const double error = period / expected - 1.0;
            std::printf("pendulum, %s, %s: period %.6f s, closed form %.6f s, error %+.4f %%\n", solver_name(solver),
                        setting.name, period, expected, 100.0 * error);
            // Measured: -0.0076 % at 1/240 s (every solver: no contact), -0.0019 % converged.
            EXPECT_LT(std::fabs(error), setting.converged ? 0.01 : 2e-4) << solver_name(solver) << ", " << setting.name;
        }
    }
}

TEST(ClosedForm, ABoxOnARampSticksBelowTheFrictionAngleAndSlidesAboveWithTheCoulombAcceleration) {
    const double mu = 0.5;
    for (scp_solver_kind solver : kSolvers) {
        for (const Setting& setting : {kDefault, kConverged}) {
            const Slide stuck = box_on_ramp(solver, setting, 20.0, mu);  // tan 20 deg = 0.36 < 0.5
            const double theta = 35.0 * kPi / 180.0;                     // tan 35 deg = 0.70 > 0.5
            const double expected = 9.81 * (std::sin(theta) - mu * std::cos(theta));
            const Slide sliding = box_on_ramp(solver, setting, 35.0, mu);
            const double error = sliding.acceleration / expected - 1.0;
            std::printf("ramp, %s, %s: at 20 deg travel %.3g m; at 35 deg acceleration %.5f m/s^2, closed form "
                        "%.5f, error %+.3f %%\n",
                        solver_name(solver), setting.name, stuck.travel, sliding.acceleration, expected, 100.0 * error);
            // Measured: sliding within 0.001 % but for sequential impulse at 1/240 s (-0.88 %: 50 iterations leave the
            // friction row short of its bound); stuck, at most 0.09 mm in 2 s (the contacts' creep).
            const double stated = setting.converged ? 0.01 : solver == SCP_SOLVER_SEQUENTIAL_IMPULSE ? 0.015 : 1e-4;
            EXPECT_LT(std::fabs(error), stated) << solver_name(solver) << ", " << setting.name;
            EXPECT_LT(std::fabs(stuck.travel), 2e-4) << solver_name(solver) << ", " << setting.name;
        }
    }
}

TEST(ClosedForm, ABoxAtRestOnTheFloorStaysAtRest) {
    for (scp_solver_kind solver : kSolvers) {
        for (const Setting& setting : {kDefault, kConverged}) {
            const Rest rest = box_at_rest(solver, setting);
            std::printf("rest, %s, %s: drift %.3g m, height error %.3g m, speed %.3g m/s after 10 s\n",
                        solver_name(solver), setting.name, rest.drift, rest.height_error, rest.speed);
            // Measured: drift at most 9.9 um (sequential impulse at 1/240 s), height within 1 um, asleep (speed 0).
            EXPECT_LT(rest.drift, 5e-5) << solver_name(solver) << ", " << setting.name;
            EXPECT_LT(rest.height_error, 1e-5) << solver_name(solver) << ", " << setting.name;
            EXPECT_LT(rest.speed, 1e-6) << solver_name(solver) << ", " << setting.name;
        }
    }
}

TEST(ClosedForm, AWheeledCartRollsWithoutSlipUnderAKnownTorque) {
    const auto [expected_speed, expected_travel] = rolling_cart(1.0);
    for (scp_solver_kind solver : kSolvers) {
        for (const Setting& setting : {kDefault, kConverged}) {
            const Roll roll = cart_rolling(solver, setting);
            const double speed_error = roll.speed / expected_speed - 1.0;
            const double travel_error = roll.travel / expected_travel - 1.0;
            std::printf("cart, %s, %s: speed %.5f m/s (closed form %.5f, %+.3f %%), travel %.5f m (%.5f, %+.3f %%), "
                        "slip %.3g m\n",
                        solver_name(solver), setting.name, roll.speed, expected_speed, 100.0 * speed_error, roll.travel,
                        expected_travel, 100.0 * travel_error, roll.slip);
            // Measured: converged within 0.2 % (slip under 1 mm); at 1/240 s travel within 0.53 % (the integrator's
            // first-order error), speed within 0.14 % but the generalized solver's -1.96 % (its soft friction rows
            // let the wheels slip 4.7 mm).
            const std::string where = std::string(solver_name(solver)) + ", " + setting.name;
            EXPECT_LT(std::fabs(speed_error), setting.converged ? 0.01 : 0.025) << where;
            EXPECT_LT(std::fabs(travel_error), 0.01) << where;
            EXPECT_LT(std::fabs(roll.slip), setting.converged ? 1e-3 : 1e-2) << where;
        }
    }
}
