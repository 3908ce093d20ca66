// Physics sanity: kinematics agree with the URDF, actions move what their signs say, the world rests.
#include <cmath>
#include <cstring>

#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

double yaw_of(const Eigen::Isometry3d& pose) { return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)); }

std::shared_ptr<const Model> fetch_on_floor() { return make_model(asset("robots/fetch.urdf"), ""); }

}  // namespace

TEST(Physics, LinkPosesFollowTheUrdfJointChain) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(7, SamplerOptions());
    std::vector<double> q(model->dof_joints.size());
    world.joint_positions(q.data());
    std::vector<double> joint_position(model->robot.joints.size(), 0.0);
    for (size_t d = 0; d < q.size(); ++d) joint_position[model->dof_joints[d]] = q[d];

    const RobotDesc& robot = model->robot;
    std::vector<Eigen::Isometry3d> frames(robot.links.size());
    frames[robot.root_link] = world.body_pose(model->robot_body_id(robot.root_link));
    for (size_t k = 1; k < robot.topological_links.size(); ++k) {
        const int link = robot.topological_links[k];
        const RobotJoint& joint = robot.joints[robot.links[link].parent_joint];
        Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
        const double value = joint_position[robot.links[link].parent_joint];
        if (joint.type == JointType::Prismatic) motion.translation() = value * joint.axis;
        if (joint.type == JointType::Revolute || joint.type == JointType::Continuous)
            motion.linear() = Eigen::AngleAxisd(value, joint.axis).toRotationMatrix();
        frames[link] = frames[joint.parent_link] * joint.origin * motion;
        const Eigen::Isometry3d simulated = world.body_pose(model->robot_body_id(link));
        EXPECT_LT((simulated.translation() - frames[link].translation()).norm(), 1e-6) << robot.links[link].name;
        EXPECT_LT((simulated.linear() - frames[link].linear()).norm(), 1e-6) << robot.links[link].name;
    }
}

TEST(Physics, CameraSitsWhereTheReferenceFetchHasItsEyes) {
    auto model = fetch_on_floor();
    World world(model);
    const Eigen::Isometry3d base = world.body_pose(1);
    const Eigen::Isometry3d eyes = base.inverse() * world.body_pose(model->camera_body_id);
    // shared/reference/robots.md: eyes at (0.1677, 0, 1.0459) in the base frame, looking 15 degrees down.
    EXPECT_NEAR(eyes.translation().x(), 0.1677, 0.005);
    EXPECT_NEAR(eyes.translation().y(), 0.0, 1e-9);
    EXPECT_NEAR(eyes.translation().z(), 1.0459, 0.005);
    const Eigen::Vector3d view = eyes.linear().col(0);
    EXPECT_NEAR(std::asin(-view.z()) * 180.0 / M_PI, 15.0, 0.1);
}

TEST(Physics, BothWheelsForwardDriveTheBaseForward) {
    auto model = fetch_on_floor();
    World world(model);
    std::vector<double> actions(model->dof_joints.size(), 0.0);
    actions[dof(*model, "r_wheel_joint")] = 1.0;
    actions[dof(*model, "l_wheel_joint")] = 1.0;
    const Eigen::Isometry3d start = world.body_pose(1);
    for (int i = 0; i < 10; ++i) world.step(actions.data(), actions.size());
    const Eigen::Isometry3d end = world.body_pose(1);
    const Eigen::Vector3d moved = start.inverse() * end.translation();
    EXPECT_GT(moved.x(), 0.3);
    EXPECT_LT(std::fabs(moved.y()), 0.05);
    EXPECT_LT(std::fabs(yaw_of(end) - yaw_of(start)), 0.05);
}

TEST(Physics, OppositeWheelsTurnTheBaseInPlace) {
    auto model = fetch_on_floor();
    World world(model);
    std::vector<double> actions(model->dof_joints.size(), 0.0);
    actions[dof(*model, "r_wheel_joint")] = 1.0;  // right forward, left back: turn left (counter-clockwise)
    actions[dof(*model, "l_wheel_joint")] = -1.0;
    const Eigen::Isometry3d start = world.body_pose(1);
    for (int i = 0; i < 5; ++i) world.step(actions.data(), actions.size());
    const Eigen::Isometry3d end = world.body_pose(1);
    EXPECT_GT(yaw_of(end) - yaw_of(start), 0.3);
    EXPECT_LT((end.translation() - start.translation()).head<2>().norm(), 0.05);
}

TEST(Physics, LeftWheelAloneTurnsTheBaseClockwise) {
    auto model = fetch_on_floor();
    World world(model);
    const Eigen::Isometry3d start = world.body_pose(1);
    play(world, dof(*model, "l_wheel_joint"), 1.0, 5);
    const Eigen::Isometry3d end = world.body_pose(1);
    EXPECT_LT(yaw_of(end) - yaw_of(start), -0.2);
    EXPECT_GT((start.inverse() * end.translation()).x(), 0.05);
}

TEST(Physics, TorsoRaisesTheCameraAndStopsAtItsLimit) {
    auto model = fetch_on_floor();
    World world(model);
    const int torso = dof(*model, "torso_lift_joint");
    const double camera_start = world.body_pose(model->camera_body_id).translation().z();
    play(world, torso, 1.0, 10);  // 1 s at 0.1 m/s
    const double camera_mid = world.body_pose(model->camera_body_id).translation().z();
    EXPECT_NEAR(camera_mid - camera_start, 0.1, 0.01);
    play(world, torso, 1.0, 50);  // well past the upper limit
    std::vector<double> q(model->dof_joints.size());
    world.joint_positions(q.data());
    EXPECT_NEAR(q[torso], 0.38615, 0.005);
    EXPECT_LE(q[torso], 0.38615 + 0.005);
}

TEST(Physics, ArmSweepPushesTheObjectOnTheTable) {
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path());
    World world(model);
    const int box = body(*model, "box");
    const Eigen::Vector3d before = world.body_pose(box).translation();
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    const Eigen::Vector3d after = world.body_pose(box).translation();
    EXPECT_GT((after - before).norm(), 0.03);
    const int cup = body(*model, "cup");  // on the other side: untouched
    EXPECT_LT((world.body_pose(cup).translation() - Eigen::Vector3d(1.05, -0.4, 0.7)).norm(), 2e-3);
}

TEST(Physics, IdleApartmentStaysStillForTenSeconds) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(3, SamplerOptions());
    std::vector<Eigen::Isometry3d> before;
    for (size_t id = 1; id <= model->bodies.size(); ++id) before.push_back(world.body_pose(static_cast<int>(id)));
    std::vector<double> q_before(model->dof_joints.size()), q_after(model->dof_joints.size());
    world.joint_positions(q_before.data());
    play(world, 0, 0.0, 100);  // 100 actions of 0.1 s, every motor holding still
    world.joint_positions(q_after.data());
    for (size_t d = 0; d < q_after.size(); ++d) EXPECT_NEAR(q_after[d], q_before[d], 1e-3) << d;
    for (size_t id = 1; id <= model->bodies.size(); ++id) {
        const Body& body_info = model->bodies[id - 1];
        const Eigen::Isometry3d after = world.body_pose(static_cast<int>(id));
        const double moved = (after.translation() - before[id - 1].translation()).norm();
        const double turned = Eigen::AngleAxisd(after.linear() * before[id - 1].linear().transpose()).angle();
        if (body_info.kind != SCP_BODY_ROBOT_LINK) {
            EXPECT_LT(moved, 1e-3) << body_info.name;
            EXPECT_LT(turned, 1e-2) << body_info.name;
        } else if (body_info.index == model->robot.root_link) {
            // Bound from before the wheels held (friction anchors and friction compliance, 0.3): the held base
            // then crept 0.8-1.7 mm over 10 s; test_base_holds.py checks the tighter bounds of today.
            EXPECT_LT(moved, 5e-3);
            EXPECT_LT(turned, 3e-2);
        }
    }
}

TEST(Physics, ActionsOutsideTheRangeOrNotFiniteAreRejected) {
    auto model = fetch_on_floor();
    World world(model);
    std::vector<double> actions(model->dof_joints.size(), 0.0);
    actions[3] = std::nan("");
    EXPECT_NE(error_message([&] { world.step(actions.data(), actions.size()); }).find("not finite"), std::string::npos);
    actions[3] = 1.5;
    EXPECT_NE(error_message([&] { world.step(actions.data(), actions.size()); }).find("outside [-1, 1]"),
              std::string::npos);
    EXPECT_NE(error_message([&] { world.step(actions.data(), 3); }).find("expected 10 values"), std::string::npos);
}

TEST(Physics, SampledStartsAreCollisionFreeAndKeepJointsAwayFromLimits) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    SamplerOptions options;
    for (uint64_t seed = 0; seed < 8; ++seed) {
        world.sample_start(seed, options);
        std::vector<double> q(model->dof_joints.size());
        world.joint_positions(q.data());
        for (size_t d = 0; d < q.size(); ++d) {
            const RobotJoint& joint = model->robot.joints[model->dof_joints[d]];
            if (!joint.has_limits) continue;
            const double margin = std::min(options.joint_limit_margin_s * joint.max_velocity,
                                           0.5 * (joint.upper - joint.lower));
            EXPECT_GE(q[d], joint.lower + margin - 0.02) << joint.name;
            EXPECT_LE(q[d], joint.upper - margin + 0.02) << joint.name;
        }
        const Eigen::Isometry3d base = world.body_pose(1);
        EXPECT_NEAR(base.linear()(2, 2), 1.0, 1e-3);  // upright
    }
}

TEST(Physics, ObjectsSleepAfterSamplingAndWakeWhenTheRobotPushesThem) {
    // A ring of boxes around a one-place room: whatever heading the sampler draws, driving forward hits one.
    std::string elements = R"({"name": "floor", "category": "floor", "pos": [0, 0, 0],
        "parts": [{"shape": "box", "size": [6, 6, 0.1], "offset": [0, 0, -0.05]}]})";
    for (int k = 0; k < 8; ++k) {
        const double angle = k * M_PI / 4.0;
        elements += ", {\"name\": \"box" + std::to_string(k) + "\", \"category\": \"object\", \"mass\": 1.0, \"pos\": [" +
                    std::to_string(0.5 * std::cos(angle)) + ", " + std::to_string(0.5 * std::sin(angle)) +
                    ", 0.15], \"yaw_deg\": " + std::to_string(k * 45.0) +
                    ", \"parts\": [{\"shape\": \"box\", \"size\": [0.2, 0.3, 0.3]}]}";
    }
    TempFile scene(".json", R"({"schema": "scpcore-scene/1", "rooms": [{"name": "spot", "min": [-0.3, -0.3],
        "max": [0.3, 0.3]}], "elements": [)" + elements + "]}");
    auto model = make_model(asset("robots/fetch.urdf"), scene.path());
    World world(model);
    SamplerOptions options;
    options.near_furniture = false;
    world.sample_start(4, options);
    const std::vector<uint8_t> start = state_of(world);
    const size_t objects = model->object_elements.size();
    for (size_t i = 0; i < objects; ++i) {  // activation state: value 36 of each object's 38 (world_state.cpp)
        double activation = 0.0;
        std::memcpy(&activation, start.data() + start.size() - 8 * 38 * (objects - i) + 8 * 36, 8);
        EXPECT_EQ(activation, 2.0) << i;  // ISLAND_SLEEPING
    }
    std::vector<Eigen::Vector3d> before;
    for (int id : model->object_body_ids) before.push_back(world.body_pose(id).translation());
    std::vector<double> forward(model->dof_joints.size(), 0.0);
    forward[dof(*model, "r_wheel_joint")] = forward[dof(*model, "l_wheel_joint")] = 0.8;
    for (int i = 0; i < 10; ++i) world.step(forward.data(), forward.size());
    double pushed = 0.0;
    for (size_t i = 0; i < objects; ++i)
        pushed = std::max(pushed, (world.body_pose(model->object_body_ids[i]).translation() - before[i]).norm());
    EXPECT_GT(pushed, 0.05);
}

TEST(Physics, TheContactLogRecordsTheArmOnTheBoxAndStartsAgainOnRestore) {
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path());
    World world(model);
    const std::vector<uint8_t> start = state_of(world);
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    const int box = body(*model, "box");
    bool box_touched = false;
    for (const ContactRecord& record : world.contact_log()) {
        EXPECT_LE(record.body_a, static_cast<int>(model->robot.links.size()));  // a robot link first
        EXPECT_LT(record.body_a, record.body_b);
        EXPECT_GE(record.max_impulse, 0.0);
        if (record.body_b == box) {
            box_touched = true;
            EXPECT_GT(record.first_step, 0);
            EXPECT_GT(record.max_impulse, 0.0);
        }
    }
    EXPECT_TRUE(box_touched);
    world.set_state(start.data(), start.size());
    EXPECT_TRUE(world.contact_log().empty());
}

TEST(Physics, SupportLinksAreTheWheelsAndCasters) {
    auto model = fetch_on_floor();
    std::vector<std::string> names;
    for (int id : model->support_links) names.push_back(model->bodies[id - 1].name);
    EXPECT_EQ(names, (std::vector<std::string>{"r_wheel_link", "l_wheel_link", "fl_caster_link", "fr_caster_link",
                                               "rl_caster_link", "rr_caster_link"}));
}

TEST(Physics, AnAccelerationLimitedJointArrivesAtTheSumOfItsActionsAfterTheSettle) {
    auto model = fetch_on_floor();
    World world(model);
    const int elbow = dof(*model, "elbow_flex_joint");
    const RobotJoint& joint = model->robot.joints[model->dof_joints[elbow]];
    ASSERT_GT(joint.max_acceleration, 0.0);
    const double values[] = {0.9, -0.4, 0.7, -1.0, 0.3};
    double expected = 0.0;
    for (double value : values) {
        play(world, elbow, value, 1);
        expected += value * joint.max_velocity * model->options.steps_per_action * model->options.physics_dt;
    }
    std::vector<double> q(model->dof_joints.size());
    world.joint_positions(q.data());
    EXPECT_GT(std::fabs(q[elbow] - expected), 1e-2);  // still lagging behind when the actions end
    const int steps = world.settle(240);
    EXPECT_GT(steps, 0);
    EXPECT_LT(steps, 240);
    world.joint_positions(q.data());
    EXPECT_NEAR(q[elbow], expected, 2e-3);  // where the solver lets a held arm come to rest
    EXPECT_EQ(world.settle(240), 0);  // already there
}

TEST(Physics, AnAccelerationLimitedDriveNeverAcceleratesFasterThanItsLimit) {
    auto model = fetch_on_floor();
    World world(model);
    const int wrist = dof(*model, "wrist_flex_joint");
    const RobotJoint& joint = model->robot.joints[model->dof_joints[wrist]];
    std::vector<double> actions(model->dof_joints.size(), 0.0), qd(model->dof_joints.size());
    actions[wrist] = 1.0;
    world.step(actions.data(), actions.size());  // 0.1 s from rest
    world.joint_velocities(qd.data());
    const double action_s = model->options.steps_per_action * model->options.physics_dt;
    EXPECT_LT(std::fabs(qd[wrist]), 1.02 * joint.max_acceleration * action_s);
    EXPECT_GT(std::fabs(qd[wrist]), 0.5 * joint.max_acceleration * action_s);
}

TEST(Physics, CountersAddUpTheSolverWorkOfEachStep) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(3, SamplerOptions());
    world.reset_physics_counters();
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 2);
    const PhysicsCounters counters = world.physics_counters();
    const int steps = 2 * model->options.steps_per_action;
    EXPECT_EQ(counters.steps, steps);
    EXPECT_GE(counters.island_solves, steps);  // the robot's island, every step
    EXPECT_GE(counters.iterations, counters.island_solves);
    EXPECT_LE(counters.iterations, counters.island_solves * model->options.solver_iterations);
    // One motor row per DOF every step; wheels and casters on the floor; two friction rows per contact with
    // friction (the frictionless casters' rows are dropped, all but one pair a step).
    EXPECT_GE(counters.joint_rows, static_cast<int64_t>(steps * model->dof_joints.size()));
    EXPECT_GE(counters.contact_rows, steps * 4);
    EXPECT_EQ(counters.friction_rows % 2, 0);
    EXPECT_LE(counters.friction_rows, 2 * counters.contact_rows);
    EXPECT_GT(counters.collision_s, 0.0);
    EXPECT_GT(counters.iterate_s, 0.0);
    EXPECT_LT(counters.collision_s + counters.setup_s + counters.iterate_s, counters.step_s);
    world.reset_physics_counters();
    EXPECT_EQ(world.physics_counters().steps, 0);
    EXPECT_EQ(world.physics_counters().iterations, 0);
}

TEST(Physics, WarmStartingConvergesInFewerIterationsThanAColdStart) {
    ModelOptions bad;
    bad.solver_warm_start = 1.5;
    EXPECT_THROW(make_model(asset("robots/fetch.urdf"), "", bad), Error);
    ModelOptions cold_options;
    cold_options.solver_warm_start = 0.0;  // as before 0.4
    auto warm = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    auto cold = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), cold_options);
    auto iterations_holding_still = [](const std::shared_ptr<const Model>& model) {
        World world(model);
        world.sample_start(5, SamplerOptions());
        world.reset_physics_counters();
        play(world, 0, 0.0, 10);
        return world.physics_counters().iterations;
    };
    const int64_t warm_iterations = iterations_holding_still(warm);
    const int64_t cold_iterations = iterations_holding_still(cold);
    EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(Physics, TheDirectSolverPushesTheBoxRarelyFallsBackAndReplaysBitForBit) {
    ModelOptions options;
    options.solver = SCP_SOLVER_DIRECT;  // its default contact stiffness: 4.8e10 N/m
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path(), options);
    EXPECT_EQ(model->options.contact_stiffness, 4.8e10);
    World world(model);
    const std::vector<uint8_t> start = state_of(world);
    const int box = body(*model, "box");
    const Eigen::Vector3d before = world.body_pose(box).translation();
    world.reset_physics_counters();
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    EXPECT_GT((world.body_pose(box).translation() - before).norm(), 0.03);
    const PhysicsCounters counters = world.physics_counters();
    EXPECT_GE(counters.island_solves, counters.steps);
    // The arm pressing the box on the table is where pivoting can fail (2 fallbacks in this push, measured);
    // iterations count only sequential impulse, here its fallbacks.
    EXPECT_LE(counters.solver_fallbacks * 20, counters.island_solves);
    EXPECT_LE(counters.iterations, counters.solver_fallbacks * model->options.solver_iterations);
    const std::vector<uint8_t> end = state_of(world);
    world.set_state(start.data(), start.size());
    play(world, dof(*model, "shoulder_pan_joint"), 1.0, 6);
    EXPECT_EQ(state_of(world), end);
}

TEST(Physics, TheModelKnowsItsDerivedPhysicsBeforeAnyWorldExists) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    auto name = [&](int id) { return model->bodies[id - 1].name; };
    std::vector<std::pair<std::string, std::string>> touching;
    for (const auto& [a, b] : model->excluded_link_pairs) touching.emplace_back(name(a), name(b));
    // The three pairs that overlap in Fetch's zero pose (issue 10), found by collision detection alone.
    for (const auto& pair : {std::pair<std::string, std::string>{"torso_fixed_link", "shoulder_pan_link"},
                             {"torso_lift_link", "shoulder_lift_link"}})
        EXPECT_NE(std::find(touching.begin(), touching.end(), pair), touching.end()) << pair.first;
    EXPECT_EQ(model->carried.carrier.size(), model->robot.links.size());
    World world(model);
    EXPECT_EQ(model->state_size, world.state_size());

    ModelOptions alone;
    alone.self_collision = false;
    auto without = make_model(asset("robots/fetch.urdf"), "", alone);
    EXPECT_TRUE(without->excluded_link_pairs.empty());  // no self-collision: nothing to exclude
    EXPECT_EQ(without->support_links, model->support_links);
}

TEST(Physics, ARobotStateMovesIntoTheControlWorldAndOnlyThere) {
    auto scene = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    ModelOptions options;
    options.scene_content = SCP_SCENE_FLOOR;
    auto control = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), options);
    World scene_world(scene), control_world(control);
    SamplerOptions sampler;
    scene_world.sample_start(17, sampler);
    const std::vector<uint8_t> start = state_of(scene_world);
    control_world.set_robot_state(*scene, start.data(), start.size());
    const std::vector<uint8_t> control_start = state_of(control_world);
    ASSERT_LT(control_start.size(), start.size());
    EXPECT_TRUE(std::equal(control_start.begin() + kStateHeaderBytes, control_start.end(),
                           start.begin() + kStateHeaderBytes));
    // The same actions then move the robot alike while it touches nothing but the floor.
    play(scene_world, dof(*scene, "wrist_roll_joint"), 0.5, 3);
    play(control_world, dof(*control, "wrist_roll_joint"), 0.5, 3);
    std::vector<double> q_scene(scene->dof_joints.size()), q_control(control->dof_joints.size());
    scene_world.joint_positions(q_scene.data());
    control_world.joint_positions(q_control.data());
    EXPECT_NEAR(q_scene[dof(*scene, "wrist_roll_joint")], q_control[dof(*control, "wrist_roll_joint")], 1e-9);
    // A state of another robot, or one checked against the wrong model, is refused.
    auto other = make_model(asset("robots/jackrabbot.urdf"), "");
    World other_world(other);
    const std::vector<uint8_t> other_state = state_of(other_world);
    EXPECT_NE(error_message([&] { control_world.set_robot_state(*other, other_state.data(), other_state.size()); })
                  .find("robot fingerprints differ"),
              std::string::npos);
    EXPECT_NE(error_message([&] { control_world.set_robot_state(*control, start.data(), start.size()); })
                  .find("another model"),
              std::string::npos);
}

TEST(Physics, PositionActionsCommandTheSumOfTheirDisplacements) {
    ModelOptions options;
    options.action_interface = SCP_ACTIONS_POSITION;
    auto model = make_model(asset("robots/fetch.urdf"), "", options);
    World world(model);
    const int torso = dof(*model, "torso_lift_joint");
    const RobotJoint& joint = model->robot.joints[model->dof_joints[torso]];
    const double action_s = model->options.steps_per_action * model->options.physics_dt;
    double expected = 0.0;  // the zero pose sits at the torso's lower limit, so go up first
    for (double value : {1.0, 0.6, -0.3, 0.8}) {
        play(world, torso, value, 1);
        expected += value * joint.max_velocity * action_s;
    }
    world.settle(480);
    std::vector<double> q(model->dof_joints.size()), qd(model->dof_joints.size());
    world.joint_positions(q.data());
    world.joint_velocities(qd.data());
    EXPECT_NEAR(q[torso], expected, 5e-3);
    // The command stays within the joint limits: pushing far past the top ends at the top.
    play(world, torso, 1.0, 60);
    world.settle(480);
    world.joint_positions(q.data());
    EXPECT_NEAR(q[torso], joint.upper, 5e-3);
    // Never faster than the velocity limit while catching up.
    play(world, torso, -1.0, 30);
    world.joint_velocities(qd.data());
    EXPECT_LE(std::fabs(qd[torso]), joint.max_velocity * 1.02);
}

// The drive profiles' code paths (model/drives.cpp, the world's velocity-only, twist and trajectory drives), run
// here so that the sanitizer build covers them; their behaviour is tested from Python (test_drive_profiles.py).
TEST(Physics, EveryDriveProfileStepsRestoresAndReplaysTheSameBytes) {
    for (scp_drive_profile profile : {SCP_DRIVES_URDF, SCP_DRIVES_PAPER, SCP_DRIVES_REAL}) {
        ModelOptions options;
        options.drives = profile;
        auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), options);
        EXPECT_EQ(model->drives.profile, profile);
        EXPECT_EQ(model->drives.base.present(), profile == SCP_DRIVES_REAL);
        World world(model);
        world.sample_start(3, SamplerOptions());
        const std::vector<uint8_t> start = state_of(world);
        auto sequence = [&] {
            play(world, dof(*model, "r_wheel_joint"), 1.0, 2);
            play(world, dof(*model, "shoulder_pan_joint"), -0.8, 2);
            play(world, dof(*model, "torso_lift_joint"), 1.0, 1);
            world.settle(480);
            return state_of(world);
        };
        const std::vector<uint8_t> first = sequence();
        world.set_state(start.data(), start.size());
        EXPECT_EQ(sequence(), first) << drive_profile_name(profile);
    }
    ModelOptions real;
    real.drives = SCP_DRIVES_REAL;
    const std::string message = error_message([&] { make_model(asset("robots/fetch.urdf"), "", [&] {
        ModelOptions o = real;
        o.action_interface = SCP_ACTIONS_POSITION;
        return o;
    }()); });
    EXPECT_NE(message.find("velocity actions only"), std::string::npos) << message;
}
