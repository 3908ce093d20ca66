#include "envs/task.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"
#include "common/random.h"
#include "envs/task_registry.h"
#include "model/kinematics.h"

namespace scp {
namespace {

uint64_t draw_seed(uint64_t seed, int draw) {
    Random random(seed + 0x9E3779B97F4A7C15ULL * static_cast<uint64_t>(draw));
    return random.next_u64();
}

}  // namespace

const char* reward_type_name(RewardType type) {
    switch (type) {
        case RewardType::Shaped: return "shaped";
        case RewardType::Sparse: return "sparse";
        case RewardType::Dense: return "dense";
    }
    return "shaped";
}

RewardType parse_reward_type(const std::string& name) {
    for (RewardType type : {RewardType::Shaped, RewardType::Sparse, RewardType::Dense})
        if (name == reward_type_name(type)) return type;
    fail(SCP_ERR_INVALID_ARGUMENT, "task: reward_type: expected one of shaped, sparse, dense, got '" + name + "'");
}

TaskOptions default_task_options() {
    TaskOptions options;
    options.sampler.reach = true;
    return options;
}

Eigen::Vector3d grip_point(const World& world) {
    const Model& m = world.model();
    return world.body_pose(m.robot_body_id(m.grip.link)) * m.grip.offset;
}

namespace {

// The observation's fields in the order Task::observe writes them (task.h).
std::vector<ObservationField> observation_layout(const Model& m, bool observes_object, bool goal_conditioned) {
    size_t positions = 0;
    for (int joint : m.dof_joints) positions += m.robot.joints[joint].type == JointType::Continuous ? 2 : 1;
    const size_t dofs = m.dof_joints.size();
    std::vector<std::pair<const char*, size_t>> parts = {
        {"joint_positions", positions}, {"joint_velocities", dofs}, {"drive_lags", dofs}, {"base_pose", 4},
        {"base_velocity", 3}, {"grip", 3}};
    if (observes_object)
        parts.insert(parts.end(), {{"object_position", 3}, {"object_quaternion", 4}, {"grip_to_object", 3},
                                   {"object_linear_velocity", 3}, {"object_angular_velocity", 3}});
    if (goal_conditioned)
        parts.insert(parts.end(), {{"achieved_goal", kGoalSize}, {"desired_goal", kGoalSize}});
    else
        parts.insert(parts.end(), {{"goal", 3}, {observes_object ? "object_to_goal" : "grip_to_goal", 3}});
    std::vector<ObservationField> fields;
    size_t offset = 0;
    for (const auto& [name, size] : parts) {
        fields.push_back({name, offset, size});
        offset += size;
    }
    return fields;
}

}  // namespace

void goal_rewards(RewardType type, double success_radius, const double* achieved, const double* desired,
                  size_t count, double* rewards, uint8_t* success) {
    for (size_t i = 0; i < count; ++i) {
        double squared = 0.0;
        for (size_t a = 0; a < kGoalSize; ++a) {
            const double difference = static_cast<double>(static_cast<float>(achieved[i * kGoalSize + a])) -
                                      static_cast<double>(static_cast<float>(desired[i * kGoalSize + a]));
            squared += difference * difference;
        }
        const double distance = std::sqrt(squared);
        const bool reached = distance < success_radius;
        rewards[i] = type == RewardType::Dense ? -distance : (reached ? 0.0 : -1.0);
        if (success) success[i] = reached ? 1 : 0;
    }
}

size_t first_bad_action(const double* actions, size_t count) {
    for (size_t k = 0; k < count; ++k)
        if (!std::isfinite(actions[k]) || actions[k] < -1.0 || actions[k] > 1.0) return k;
    return count;
}

Task::Task(std::shared_ptr<const Model> model, const TaskOptions& options)
    : model_(std::move(model)), options_(options) {
    const TaskDefinition& definition = find_task(options_.name);
    const Model& m = *model_;
    const int dof_count = static_cast<int>(m.dof_joints.size());
    if (options_.dofs.empty())
        for (int d = 0; d < dof_count; ++d) options_.dofs.push_back(d);
    for (int d : options_.dofs)
        if (d < 0 || d >= dof_count)
            fail(SCP_ERR_INVALID_ARGUMENT, "task: dof index " + std::to_string(d) + " is outside [0, " +
                                               std::to_string(dof_count) + ")");
    if (m.object_body_ids.empty())
        fail(SCP_ERR_INVALID_ARGUMENT, "task: the scene has no movable object to reach or push");
    if (options_.max_steps < 1) fail(SCP_ERR_INVALID_ARGUMENT, "task: max_steps must be >= 1");
    if (!(options_.goal_min >= 0.0 && options_.goal_min <= options_.goal_max && options_.goal_max <= 2.0))
        fail(SCP_ERR_INVALID_ARGUMENT, "task: need 0 <= goal_min <= goal_max <= 2 m");
    if (!(options_.success_radius > 0.0) || !(options_.object_max_distance > 0.0) || !(options_.fall_drop > 0.0))
        fail(SCP_ERR_INVALID_ARGUMENT, "task: success_radius, object_max_distance and fall_drop must be > 0");
    if (options_.max_start_draws < 1) fail(SCP_ERR_INVALID_ARGUMENT, "task: max_start_draws must be >= 1");
    if (!options_.action_scales.empty() && options_.action_scales.size() != options_.dofs.size())
        fail(SCP_ERR_INVALID_ARGUMENT, "task: action_scales: expected one per acting DOF (" +
                                           std::to_string(options_.dofs.size()) + "), got " +
                                           std::to_string(options_.action_scales.size()));
    for (size_t k = 0; k < options_.action_scales.size(); ++k)
        if (!(options_.action_scales[k] > 0.0 && options_.action_scales[k] <= 1.0))
            fail(SCP_ERR_INVALID_ARGUMENT, "task: action_scales[" + std::to_string(k) + "] must lie in (0, 1], got " +
                                               std::to_string(options_.action_scales[k]));
    if (options_.action_scales.empty()) options_.action_scales.assign(options_.dofs.size(), 1.0);
    rules_ = definition.make(m, options_);
    observes_object_ = definition.observes_object;
    fields_ = observation_layout(m, observes_object_, goal_conditioned());
    observation_size_ = fields_.back().offset + fields_.back().size;
    if (goal_conditioned() && !definition.goal_conditioned) {
        std::string goal_tasks;
        for (int i = 0; i < task_count(); ++i)
            if (task_at(i)->goal_conditioned)
                goal_tasks += std::string(goal_tasks.empty() ? "" : ", ") + task_at(i)->name;
        fail(SCP_ERR_INVALID_ARGUMENT, std::string("task '") + definition.name + "': reward_type '" +
                                           reward_type_name(options_.reward_type) +
                                           "' needs a task whose success is a distance between goals; its is not "
                                           "(use reward_type 'shaped', or one of: " + goal_tasks + ")");
    }
    full_actions_.assign(m.dof_joints.size(), 0.0);
}

void Task::reset(World& world, uint64_t seed) {
    const Model& m = *model_;
    for (int draw = 0; draw < options_.max_start_draws; ++draw) {
        const uint64_t start_seed = draw_seed(seed, draw);
        world.sample_start(start_seed, options_.sampler);
        const Eigen::Vector3d hand = grip_point(world);
        int best = 0;
        double nearest = options_.object_max_distance;
        for (size_t o = 0; o < m.object_body_ids.size(); ++o) {
            const int body = m.object_body_ids[o];
            const double distance = (world.body_pose(body).translation() - hand).norm();
            if (distance < nearest && rules_->eligible(world, body)) {
                nearest = distance;
                best = body;
            }
        }
        if (best == 0) continue;
        const std::optional<Eigen::Vector3d> goal = rules_->choose_goal(world, best, start_seed);
        if (!goal) continue;
        episode_.object_body = best;
        episode_.goal = *goal;
        episode_.object_start_z = world.body_pose(best).translation().z();
        start_episode(world);
        return;
    }
    const std::string requirement = rules_->goal_requirement();
    fail(SCP_ERR_INVALID_ARGUMENT, "task: no start state with a movable object within " +
                                       std::to_string(options_.object_max_distance) + " m of the gripper" +
                                       (requirement.empty() ? "" : " and " + requirement) + " in " +
                                       std::to_string(options_.max_start_draws) + " draws (seed " +
                                       std::to_string(seed) + ")");
}

void Task::start_episode(const World& world) {
    episode_.start_base = world.body_pose(model_->robot_body_id(model_->robot.root_link));
    steps_ = 0;
}

void Task::begin(World& world, const Episode& start, uint64_t goal_seed) {
    episode_ = start;
    for (int draw = 0; draw < 16; ++draw) {
        const std::optional<Eigen::Vector3d> goal =
            rules_->choose_goal(world, episode_.object_body, draw_seed(goal_seed, draw));
        if (goal) {
            episode_.goal = *goal;
            break;
        }
    }
    start_episode(world);
}

void Task::goals(const World& world, Eigen::Vector3d* achieved, Eigen::Vector3d* desired) const {
    const Eigen::Isometry3d to_start = episode_.start_base.inverse();
    *achieved = to_start * rules_->achieved_goal(world, episode_);
    *desired = to_start * episode_.goal;
}

TaskStep Task::step(World& world, const double* actions, size_t count) {
    if (episode_.object_body == 0) fail(SCP_ERR_INVALID_ARGUMENT, "task: step before the first reset");
    if (!actions || count != options_.dofs.size())
        fail(SCP_ERR_INVALID_ARGUMENT, "task: expected " + std::to_string(options_.dofs.size()) +
                                           " actions (one per acting DOF), got " + std::to_string(count));
    const size_t bad = first_bad_action(actions, count);
    if (bad < count)
        fail(SCP_ERR_INVALID_ARGUMENT, "task: action " + std::to_string(bad) + " must be finite and in [-1, 1], got " +
                                           std::to_string(actions[bad]));
    std::fill(full_actions_.begin(), full_actions_.end(), 0.0);
    for (size_t k = 0; k < count; ++k) full_actions_[options_.dofs[k]] = actions[k] * options_.action_scales[k];
    world.clear_contact_log();
    world.step(full_actions_.data(), full_actions_.size());
    ++steps_;
    TaskStep result;
    const bool failed = rules_->failed(world, episode_);
    if (goal_conditioned()) {
        Eigen::Vector3d achieved, desired;
        goals(world, &achieved, &desired);
        uint8_t reached = 0;
        goal_rewards(options_.reward_type, options_.success_radius, achieved.data(), desired.data(), 1,
                     &result.reward, &reached);
        result.success = reached != 0;
        result.terminated = failed;  // reaching the goal does not end the episode (the GoalEnv convention)
        result.truncated = !result.terminated && steps_ >= options_.max_steps;
        return result;
    }
    result.reward = rules_->reward(world, episode_, &result.success);
    result.terminated = result.success || failed;
    // Every step costs, so ending an episode early would itself pay: a failure is charged for the rest of the
    // episode at the failed state's cost, never cheaper than staying failed until truncation.
    if (failed) result.reward *= static_cast<double>(options_.max_steps - steps_ + 1);
    result.truncated = !result.terminated && steps_ >= options_.max_steps;
    return result;
}

void Task::observe(const World& world, double* out, size_t count) const {
    if (!out || count != observation_size_)
        fail(SCP_ERR_INVALID_ARGUMENT, "task: observation needs " + std::to_string(observation_size_) +
                                           " doubles, got " + std::to_string(count));
    const Model& m = *model_;
    const size_t dofs = m.dof_joints.size();
    std::vector<double> values(dofs);
    size_t i = 0;
    world.joint_positions(values.data());
    for (size_t d = 0; d < dofs; ++d) {
        if (m.robot.joints[m.dof_joints[d]].type == JointType::Continuous) {
            out[i++] = std::cos(values[d]);
            out[i++] = std::sin(values[d]);
        } else {
            out[i++] = values[d];
        }
    }
    world.joint_velocities(out + i);
    i += dofs;
    world.drive_lags(out + i);
    i += dofs;
    const int root = m.robot_body_id(m.robot.root_link);
    const Eigen::Isometry3d base_pose = world.body_pose(root);
    const Eigen::Isometry3d to_base = base_pose.inverse();
    const Eigen::Isometry3d in_start = episode_.start_base.inverse() * base_pose;
    const double yaw = std::atan2(in_start.linear()(1, 0), in_start.linear()(0, 0));
    out[i++] = in_start.translation().x();
    out[i++] = in_start.translation().y();
    out[i++] = std::cos(yaw);
    out[i++] = std::sin(yaw);
    const auto [base_linear, base_angular] = world.body_velocity(root);
    const Eigen::Vector3d linear_in_base = to_base.linear() * base_linear;
    out[i++] = linear_in_base.x();
    out[i++] = linear_in_base.y();
    out[i++] = (to_base.linear() * base_angular).z();
    auto put = [&](const Eigen::Vector3d& v) {
        for (int a = 0; a < 3; ++a) out[i++] = v[a];
    };
    const Eigen::Vector3d hand = to_base * grip_point(world);
    put(hand);
    Eigen::Vector3d object_position = Eigen::Vector3d::Zero();
    if (observes_object_) {
        const Eigen::Isometry3d object = to_base * world.body_pose(episode_.object_body);
        const Eigen::Quaterniond rotation(object.linear());
        object_position = object.translation();
        put(object_position);
        out[i++] = rotation.x();
        out[i++] = rotation.y();
        out[i++] = rotation.z();
        out[i++] = rotation.w();
        put(hand - object_position);
        const auto [linear, angular] = world.body_velocity(episode_.object_body);
        put(to_base.linear() * linear);
        put(to_base.linear() * angular);
    }
    if (goal_conditioned()) {
        Eigen::Vector3d achieved, desired;
        goals(world, &achieved, &desired);
        put(achieved);
        put(desired);
        if (i != observation_size_) fail(SCP_ERR_INTERNAL, "task: the observation does not match its layout");
        return;
    }
    const Eigen::Vector3d goal = to_base * episode_.goal;
    put(goal);
    put(observes_object_ ? Eigen::Vector3d(object_position - goal) : Eigen::Vector3d(hand - goal));
    if (i != observation_size_) fail(SCP_ERR_INTERNAL, "task: the observation does not match its layout");
}

}  // namespace scp
