// The vector environment: N environments in one pool give the bytes of N pools of one, through auto-resets;
// a refused step moves nothing; the registry names every task; each task's goal is where it says.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "envs/env_batch.h"
#include "envs/start_bank.h"
#include "envs/task_registry.h"
#include "model/kinematics.h"
#include "model/shape_geometry.h"
#include "model/supports.h"
#include "test_support.h"

using scp::testing::asset;
using scp::testing::make_model;

namespace {

scp::EnvBatchOptions arm_options(const scp::Model& model, int threads) {
    scp::EnvBatchOptions options;
    options.num_threads = threads;
    options.task.max_steps = 4;  // every environment ends and auto-resets within the test
    for (const char* name : {"shoulder_pan_joint", "elbow_flex_joint", "wrist_flex_joint"})
        options.task.dofs.push_back(scp::testing::dof(model, name));
    return options;
}

struct Outputs {
    std::vector<double> observations, rewards;
    std::vector<uint8_t> terminated, truncated, success;
    explicit Outputs(const scp::EnvBatch& pool)
        : observations(pool.count() * pool.observation_size()), rewards(pool.count()), terminated(pool.count()),
          truncated(pool.count()), success(pool.count()) {}
    scp::EnvStepSpec spec(const std::vector<double>& actions) {
        scp::EnvStepSpec s;
        s.actions = actions.data();
        s.actions_size = actions.size();
        s.observations = observations.data();
        s.observations_size = observations.size();
        s.rewards = rewards.data();
        s.rewards_size = rewards.size();
        s.terminated = terminated.data();
        s.terminated_size = terminated.size();
        s.truncated = truncated.data();
        s.truncated_size = truncated.size();
        s.success = success.data();
        s.success_size = success.size();
        return s;
    }
};

}  // namespace

TEST(EnvBatch, ManyEnvironmentsInOnePoolGiveTheBytesOfEachAlone) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    const size_t count = 3, steps = 10;
    scp::EnvBatch together(model, arm_options(*model, 2), count);
    std::vector<std::unique_ptr<scp::EnvBatch>> alone;
    for (size_t e = 0; e < count; ++e) alone.push_back(std::make_unique<scp::EnvBatch>(model, arm_options(*model, 1), 1));
    const std::vector<uint64_t> seeds = {11, 12, 13};
    Outputs all(together);
    together.reset(seeds.data(), seeds.size(), all.observations.data(), all.observations.size(), nullptr, 0);
    std::vector<Outputs> one;
    for (size_t e = 0; e < count; ++e) {
        one.emplace_back(*alone[e]);
        alone[e]->reset(&seeds[e], 1, one[e].observations.data(), one[e].observations.size(), nullptr, 0);
    }
    const size_t obs = together.observation_size(), acts = together.action_size();
    int ends = 0;
    for (size_t k = 0; k < steps; ++k) {
        std::vector<double> actions(count * acts);
        for (size_t i = 0; i < actions.size(); ++i) actions[i] = std::sin(0.7 * static_cast<double>(i + 5 * k));
        together.step(all.spec(actions));
        for (size_t e = 0; e < count; ++e) {
            std::vector<double> mine(actions.begin() + e * acts, actions.begin() + (e + 1) * acts);
            alone[e]->step(one[e].spec(mine));
            ASSERT_EQ(std::vector<double>(all.observations.begin() + e * obs, all.observations.begin() + (e + 1) * obs),
                      one[e].observations) << "step " << k << " env " << e;
            EXPECT_EQ(all.rewards[e], one[e].rewards[0]);
            EXPECT_EQ(all.truncated[e], one[e].truncated[0]);
            ends += all.truncated[e] + all.terminated[e];
        }
    }
    EXPECT_GE(ends, static_cast<int>(count));
}

TEST(EnvBatch, ARefusedStepMovesNoEnvironment) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::EnvBatch refused(model, arm_options(*model, 2), 2), clean(model, arm_options(*model, 2), 2);
    const std::vector<uint64_t> seeds = {5, 6};
    Outputs a(refused), b(clean);
    refused.reset(seeds.data(), 2, a.observations.data(), a.observations.size(), nullptr, 0);
    clean.reset(seeds.data(), 2, b.observations.data(), b.observations.size(), nullptr, 0);
    std::vector<double> bad(2 * refused.action_size(), 0.3);
    bad.back() = std::nan("");
    const std::string message = scp::testing::error_message([&] { refused.step(a.spec(bad)); });
    EXPECT_NE(message.find("env 1: action 2 must be finite"), std::string::npos) << message;
    const std::vector<double> hold(2 * refused.action_size(), 0.3);
    refused.step(a.spec(hold));
    clean.step(b.spec(hold));
    EXPECT_EQ(a.observations, b.observations);
}

TEST(EnvBatch, ThePushGoalLiesOnTheObjectsSurfaceAtTheDrawnDistance) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::World world(model);
    scp::TaskOptions options = scp::default_task_options();
    options.name = "push";
    scp::Task task(model, options);
    for (uint64_t seed = 0; seed < 5; ++seed) {
        task.reset(world, seed);
        const Eigen::Vector3d object = world.body_pose(task.object_body()).translation();
        const double distance = (task.goal() - object).head<2>().norm();
        EXPECT_GE(distance, options.goal_min - 1e-9);
        EXPECT_LE(distance, options.goal_max + 1e-9);
        EXPECT_EQ(task.goal().z(), object.z());
        EXPECT_EQ(model->bodies[task.object_body() - 1].kind, SCP_BODY_MOVABLE);
    }
}

TEST(EnvBatch, PushClearTakesAnObjectAPushSlidesOnARaisedTopBelowTheGripperWithNothingWithinReachOfItsPath) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::World world(model);
    scp::TaskOptions options = scp::default_task_options();
    options.name = "push_clear";
    options.sampler.reach_objects_only = true;  // the near-object starts it is registered with
    options.sampler.reach_max = 0.15;
    options.goal_min = 0.10;
    options.goal_max = 0.15;
    scp::Task task(model, options);
    const std::vector<scp::StaticPart> statics = scp::static_parts(model->scene);
    for (uint64_t seed = 0; seed < 3; ++seed) {
        task.reset(world, seed);
        const int body = task.object_body();
        const scp::SceneElement& element = model->scene.elements[model->bodies[body - 1].index];
        Eigen::AlignedBox3d bounds;
        for (const scp::Shape& part : element.parts) bounds.extend(scp::shape_bounds(world.body_pose(body), part));
        const Eigen::Vector3d size = bounds.max() - bounds.min();
        EXPECT_GE(size.z(), 0.05) << element.name;
        EXPECT_LE(size.z(), 2.0 * std::min(size.x(), size.y())) << element.name;
        EXPECT_LE(element.mass, 2.0) << element.name;
        const std::optional<scp::SupportTop> top = scp::support_under(model->scene, statics, bounds);
        ASSERT_TRUE(top.has_value()) << element.name;
        EXPECT_FALSE(statics[top->part].floor);
        EXPECT_GE(top->z, 0.3);
        // The gripper starts above that top, not under it.
        EXPECT_GE(scp::grip_point(world).z(), top->z + 0.02) << element.name;
        // Pushed away from the robot or across, and no other object's box near its way to the goal.
        const Eigen::Vector2d start = world.body_pose(body).translation().head<2>(), goal = task.goal().head<2>();
        const Eigen::Vector2d base =
            world.body_pose(model->robot_body_id(model->robot.root_link)).translation().head<2>();
        EXPECT_GE((goal - start).dot(start - base), 0.0);
        for (const int other : model->object_body_ids) {
            if (other == body) continue;
            const scp::SceneElement& them = model->scene.elements[model->bodies[other - 1].index];
            Eigen::AlignedBox3d box;
            for (const scp::Shape& part : them.parts) box.extend(scp::shape_bounds(world.body_pose(other), part));
            if (box.max().z() <= top->z + 0.005 || box.min().z() >= top->z + 0.4) continue;
            for (int k = 0; k <= 10; ++k) {
                const Eigen::Vector2d point = start + (goal - start) * (k / 10.0);
                const Eigen::Vector2d nearest = point.cwiseMax(box.min().head<2>()).cwiseMin(box.max().head<2>());
                EXPECT_GT((point - nearest).norm(), 0.03) << element.name << " meets " << them.name;
            }
        }
    }
}

TEST(EnvBatch, TheReachGoalIsWhereTheObjectStarts) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::World world(model);
    scp::TaskOptions options = scp::default_task_options();
    options.name = "reach";
    scp::Task task(model, options);
    for (uint64_t seed = 0; seed < 3; ++seed) {
        task.reset(world, seed);
        EXPECT_EQ(task.goal(), world.body_pose(task.object_body()).translation());
    }
}

namespace {

std::string task_list() {
    std::string names;
    for (int i = 0; i < scp::task_count(); ++i) names += (i ? ", " : "") + std::string(scp::task_at(i)->name);
    return names;
}

}  // namespace

TEST(TaskRegistry, ListsReachAndPushByNameWithADescriptionEach) {
    ASSERT_GE(scp::task_count(), 2);
    EXPECT_STREQ(scp::task_at(0)->name, "reach");
    EXPECT_STREQ(scp::task_at(1)->name, "push");
    for (int i = 0; i < scp::task_count(); ++i) {
        const scp::TaskDefinition* task = scp::task_at(i);
        ASSERT_NE(task, nullptr);
        EXPECT_GT(std::string(task->description).size(), 20u) << task->name;
        EXPECT_EQ(&scp::find_task(task->name), task);
    }
    EXPECT_EQ(scp::task_at(-1), nullptr);
    EXPECT_EQ(scp::task_at(scp::task_count()), nullptr);
}

TEST(TaskRegistry, AnUnknownTaskIsAnInvalidArgumentNamingTheKnownOnes) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::TaskOptions options = scp::default_task_options();
    options.name = "fly";
    try {
        scp::Task task(model, options);
        FAIL() << "an unknown task was accepted";
    } catch (const scp::Error& error) {
        EXPECT_EQ(error.status(), SCP_ERR_INVALID_ARGUMENT);
        EXPECT_NE(std::string(error.what()).find("expected one of " + task_list() + ", got 'fly'"), std::string::npos)
            << error.what();
    }
}

TEST(StartBank, AnEntryIsTheBytesOfTheFreshStartOfItsSeed) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::TaskOptions options = scp::default_task_options();
    scp::StartBank bank(4, 100);
    scp::World banked(model), fresh(model);
    scp::Task banked_task(model, options), fresh_task(model, options);
    for (size_t index : {2u, 0u, 2u}) {
        const scp::StartBank::Entry& entry = bank.entry(index, banked, banked_task);
        fresh_task.reset(fresh, scp::episode_seed(100 + index, 0));
        std::vector<uint8_t> state(fresh.state_size());
        fresh.get_state(state.data(), state.size());
        EXPECT_EQ(entry.state, state) << "entry " << index;
        EXPECT_EQ(entry.episode.goal, fresh_task.goal());
        EXPECT_EQ(entry.episode.object_body, fresh_task.object_body());
    }
}

TEST(StartBank, ABankedPoolGivesTheSameBytesOnAnyThreadsDrawnAheadOrOnDemand) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    std::vector<std::vector<double>> runs;
    for (int run = 0; run < 3; ++run) {
        const int threads = run == 0 ? 1 : 2;
        scp::EnvBatchOptions options = arm_options(*model, threads);
        options.task.name = "reach_point";
        options.task.reward_type = scp::RewardType::Sparse;
        options.start_bank_size = 3;
        options.start_bank_seed = 7;
        scp::EnvBatch pool(model, options, 4);
        if (run == 2) pool.draw_start_bank();
        const std::vector<uint64_t> seeds = {1, 2, 3, 4};
        Outputs out(pool);
        std::vector<double> record;
        pool.reset(seeds.data(), seeds.size(), out.observations.data(), out.observations.size(), nullptr, 0);
        record.insert(record.end(), out.observations.begin(), out.observations.end());
        for (int k = 0; k < 12; ++k) {  // max_steps 4: every environment starts two more episodes
            std::vector<double> actions(pool.count() * pool.action_size(), 0.5 * std::sin(k));
            pool.step(out.spec(actions));
            record.insert(record.end(), out.observations.begin(), out.observations.end());
            record.insert(record.end(), out.rewards.begin(), out.rewards.end());
        }
        runs.push_back(record);
    }
    EXPECT_EQ(runs[0], runs[1]);
    EXPECT_EQ(runs[0], runs[2]);
}

TEST(ReachPoint, TheGoalLiesInTheDrawnDistanceOfTheGripperAndClearOfTheScene) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::World world(model);
    scp::TaskOptions options = scp::default_task_options();
    options.name = "reach_point";
    options.reward_type = scp::RewardType::Dense;
    scp::Task task(model, options);
    for (uint64_t seed = 0; seed < 5; ++seed) {
        task.reset(world, seed);
        const double distance = (task.goal() - scp::grip_point(world)).norm();
        EXPECT_GE(distance, options.goal_min - 1e-9);
        EXPECT_LE(distance, options.goal_max + 1e-9);
        // The observation's last six values: the gripper (achieved) and the goal in the start frame, whose
        // distance is the dense reward's.
        std::vector<double> observation(task.observation_size());
        task.observe(world, observation.data(), observation.size());
        const size_t a = task.achieved_goal_offset(), d = task.desired_goal_offset();
        const Eigen::Vector3d achieved(observation[a], observation[a + 1], observation[a + 2]);
        const Eigen::Vector3d desired(observation[d], observation[d + 1], observation[d + 2]);
        EXPECT_NEAR((achieved - desired).norm(), distance, 1e-9);
    }
}

TEST(ReachPoint, TheContactReachRefusesAGoalConditionedReward) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::TaskOptions options = scp::default_task_options();
    options.name = "reach";
    options.reward_type = scp::RewardType::Sparse;
    const std::string message = scp::testing::error_message([&] { scp::Task task(model, options); });
    EXPECT_NE(message.find("needs a task whose success is a distance between goals"), std::string::npos) << message;
}

namespace {

// Byte offset of a non-fixed joint's position in a world state (physics/world_state.cpp's layout: a 32-byte
// header, time, 13 base values, then 5 values per non-fixed joint in URDF order).
size_t joint_position_offset(const scp::Model& model, int joint) {
    size_t index = 0;
    for (int j = 0; j < joint; ++j)
        if (model.robot.joints[j].type != scp::JointType::Fixed) ++index;
    return 32 + 8 * (1 + 13 + 5 * index);
}

// The world with one joint's position set to value (every other byte of its state kept).
void set_joint_position(scp::World& world, int joint, double value) {
    std::vector<uint8_t> state(world.state_size());
    world.get_state(state.data(), state.size());
    std::memcpy(state.data() + joint_position_offset(world.model(), joint), &value, sizeof value);
    scp::World::reseal_state(state.data(), state.size());
    world.set_state(state.data(), state.size());
}

struct ObservedJoint {
    std::vector<double> observation;
    size_t entry = 0;  // where the joint's position (or its cosine) is
};

ObservedJoint observe(const scp::Task& task, const scp::World& world, const std::string& field_name, size_t item) {
    ObservedJoint result;
    result.observation.resize(task.observation_size());
    task.observe(world, result.observation.data(), result.observation.size());
    for (const scp::ObservationField& field : task.observation_fields())
        if (field.name == field_name) result.entry = field.offset + item;
    return result;
}

// The dense reach_point task on every DOF, or on the DOFs given.
scp::TaskOptions reach_point_options(std::vector<int> dofs = {}) {
    scp::TaskOptions options = scp::default_task_options();
    options.name = "reach_point";
    options.reward_type = scp::RewardType::Dense;
    options.dofs = std::move(dofs);
    return options;
}

// Where a DOF's position starts in the observation's joint positions (continuous DOFs before it take two).
size_t position_entry(const scp::Model& model, int dof) {
    size_t item = 0;
    for (int d = 0; d < dof; ++d)
        item += model.robot.joints[model.dof_joints[d]].type == scp::JointType::Continuous ? 2 : 1;
    return item;
}

const scp::ObservationField& field_named(const scp::Task& task, const std::string& name) {
    for (const scp::ObservationField& field : task.observation_fields())
        if (field.name == name) return field;
    throw std::runtime_error("no observation field " + name);
}

}  // namespace

TEST(Observation, HoldsAJointThatDoesNotActAndChangesWhenOnlyItMoves) {
    scp::ModelOptions paper;
    paper.drives = SCP_DRIVES_PAPER;  // pure velocity control: no lag entry moves with the joint
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), paper);
    scp::World world(model);
    // The torso does not act.
    scp::Task task(model, reach_point_options({scp::testing::dof(*model, "shoulder_pan_joint")}));
    task.reset(world, 3);
    const int torso_dof = scp::testing::dof(*model, "torso_lift_joint");
    const int torso_joint = model->dof_joints[torso_dof];
    const size_t item = position_entry(*model, torso_dof);
    const ObservedJoint before = observe(task, world, "joint_positions", item);
    std::vector<double> q(model->dof_joints.size());
    world.joint_positions(q.data());
    EXPECT_EQ(before.observation[before.entry], q[torso_dof]);
    set_joint_position(world, torso_joint, q[torso_dof] + 0.05);
    const ObservedJoint after = observe(task, world, "joint_positions", item);
    EXPECT_NEAR(after.observation[after.entry] - before.observation[before.entry], 0.05, 1e-12);
    // Only the torso's entry and what the torso carries (the grip point, as observed and as the achieved goal)
    // change; the grip point rises by the torso's travel.
    const scp::ObservationField& grip = field_named(task, "grip");
    const scp::ObservationField& achieved = field_named(task, "achieved_goal");
    for (size_t i = 0; i < before.observation.size(); ++i) {
        const bool carried =
            (i >= grip.offset && i < grip.offset + 3) || (i >= achieved.offset && i < achieved.offset + 3);
        if (i != before.entry && !carried) {
            EXPECT_EQ(before.observation[i], after.observation[i]) << i;
        }
    }
    EXPECT_NEAR(after.observation[grip.offset + 2] - before.observation[grip.offset + 2], 0.05, 1e-6);
}

TEST(Observation, AContinuousJointReadsAsCosineAndSineContinuousAcrossPi) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    scp::World world(model);
    scp::Task task(model, reach_point_options());
    task.reset(world, 1);
    const int wheel_dof = scp::testing::dof(*model, "r_wheel_joint");
    ASSERT_EQ(model->robot.joints[model->dof_joints[wheel_dof]].type, scp::JointType::Continuous);
    const size_t item = position_entry(*model, wheel_dof);
    auto read = [&](double angle) {
        set_joint_position(world, model->dof_joints[wheel_dof], angle);
        const ObservedJoint seen = observe(task, world, "joint_positions", item);
        return std::make_pair(seen.observation[seen.entry], seen.observation[seen.entry + 1]);
    };
    const auto below = read(M_PI - 1e-6), above = read(-M_PI + 1e-6);
    EXPECT_NEAR(below.first, above.first, 1e-9);
    EXPECT_NEAR(below.second, above.second, 3e-6);
    const auto turn = read(0.7), turned = read(0.7 + 6 * M_PI);  // accumulated turns do not show
    EXPECT_NEAR(turn.first, turned.first, 1e-12);
    EXPECT_NEAR(turn.second, turned.second, 1e-12);
    EXPECT_NEAR(turn.first, std::cos(0.7), 1e-12);
    EXPECT_NEAR(turn.second, std::sin(0.7), 1e-12);
}
