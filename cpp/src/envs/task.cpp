#include "envs/task.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "common/random.h"
#include "model/kinematics.h"
#include "model/shape_geometry.h"

namespace scp {
namespace {

// Shaping weight of the gripper's distance to the object in the push reward: enough to lead the hand to the
// object, small against the object's distance to the goal that the task is about.
constexpr double kApproachWeight = 0.1;

Eigen::AlignedBox3d bounds_at(const SceneElement& element, const Eigen::Isometry3d& pose) {
    Eigen::AlignedBox3d bounds;
    for (const Shape& part : element.parts) bounds.extend(shape_bounds(pose, part));
    return bounds;
}

uint64_t draw_seed(uint64_t seed, int draw) {
    Random random(seed + 0x9E3779B97F4A7C15ULL * static_cast<uint64_t>(draw));
    return random.next_u64();
}

}  // namespace

TaskOptions default_task_options() {
    TaskOptions options;
    options.sampler.reach = true;
    return options;
}

size_t task_observation_size(const TaskOptions& options) { return 2 * options.dofs.size() + 19; }

size_t first_bad_action(const double* actions, size_t count) {
    for (size_t k = 0; k < count; ++k)
        if (!std::isfinite(actions[k]) || actions[k] < -1.0 || actions[k] > 1.0) return k;
    return count;
}

Task::Task(std::shared_ptr<const Model> model, const TaskOptions& options)
    : model_(std::move(model)), options_(options), statics_(static_parts(model_->scene)) {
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
    gripper_ = m.robot_body_id(deepest_link(m.robot));
    full_actions_.assign(m.dof_joints.size(), 0.0);
}

void Task::reset(World& world, uint64_t seed) {
    const Model& m = *model_;
    for (int draw = 0; draw < options_.max_start_draws; ++draw) {
        const uint64_t start_seed = draw_seed(seed, draw);
        world.sample_start(start_seed, options_.sampler);
        const Eigen::Vector3d hand = world.body_pose(gripper_).translation();
        int best = 0;
        double nearest = options_.object_max_distance;
        for (size_t o = 0; o < m.object_body_ids.size(); ++o) {
            const int body = m.object_body_ids[o];
            const double distance = (world.body_pose(body).translation() - hand).norm();
            if (distance < nearest) {
                nearest = distance;
                best = body;
            }
        }
        if (best == 0) continue;
        const Eigen::Isometry3d pose = world.body_pose(best);
        if (options_.kind == TaskKind::Reach) {
            object_body_ = best;
            goal_ = pose.translation();
            object_start_z_ = goal_.z();
            steps_ = 0;
            return;
        }
        const SceneElement& element = m.scene.elements[m.bodies[best - 1].index];
        const Eigen::AlignedBox3d bounds = bounds_at(element, pose);
        const std::optional<SupportTop> top = support_under(m.scene, statics_, bounds);
        if (!top) continue;
        // The goal: a point goal_min..goal_max from the object's centre, where the whole object would still
        // stand on the same top.
        const Eigen::Vector2d half = 0.5 * (bounds.max() - bounds.min()).head<2>();
        const double radius = half.norm();
        Random random(start_seed ^ 0xD1B54A32D192ED03ULL);
        for (int attempt = 0; attempt < 100; ++attempt) {
            const double angle = random.uniform(-M_PI, M_PI);
            const double distance = random.uniform(options_.goal_min, options_.goal_max);
            const Eigen::Vector2d goal = pose.translation().head<2>() +
                                         distance * Eigen::Vector2d(std::cos(angle), std::sin(angle));
            if (goal.x() - radius < top->low.x() || goal.x() + radius > top->high.x() ||
                goal.y() - radius < top->low.y() || goal.y() + radius > top->high.y())
                continue;
            object_body_ = best;
            goal_ = Eigen::Vector3d(goal.x(), goal.y(), pose.translation().z());
            object_start_z_ = pose.translation().z();
            steps_ = 0;
            return;
        }
    }
    fail(SCP_ERR_INVALID_ARGUMENT, "task: no start state with a movable object within " +
                                       std::to_string(options_.object_max_distance) + " m of the gripper" +
                                       (options_.kind == TaskKind::Push ? " and room for a goal on its surface" : "") +
                                       " in " + std::to_string(options_.max_start_draws) + " draws (seed " +
                                       std::to_string(seed) + ")");
}

double Task::reward_of(const World& world, bool* success) const {
    const Eigen::Vector3d hand = world.body_pose(gripper_).translation();
    const Eigen::Vector3d object = world.body_pose(object_body_).translation();
    if (options_.kind == TaskKind::Reach) {
        bool touching = false;
        for (const ContactRecord& contact : world.contact_log())
            touching = touching || contact.body_b == object_body_;
        *success = touching;
        return -(hand - object).norm();
    }
    // Success is judged on the table's plane; the reward uses the full distance so that an object knocked off
    // its table is far from the goal, never nearer than one left standing beside it.
    *success = (object - goal_).head<2>().norm() < options_.success_radius;
    return -(object - goal_).norm() - kApproachWeight * (hand - object).norm();
}

TaskStep Task::step(World& world, const double* actions, size_t count) {
    if (object_body_ == 0) fail(SCP_ERR_INVALID_ARGUMENT, "task: step before the first reset");
    if (!actions || count != options_.dofs.size())
        fail(SCP_ERR_INVALID_ARGUMENT, "task: expected " + std::to_string(options_.dofs.size()) +
                                           " actions (one per acting DOF), got " + std::to_string(count));
    const size_t bad = first_bad_action(actions, count);
    if (bad < count)
        fail(SCP_ERR_INVALID_ARGUMENT, "task: action " + std::to_string(bad) + " must be finite and in [-1, 1], got " +
                                           std::to_string(actions[bad]));
    std::fill(full_actions_.begin(), full_actions_.end(), 0.0);
    for (size_t k = 0; k < count; ++k) full_actions_[options_.dofs[k]] = actions[k];
    world.clear_contact_log();
    world.step(full_actions_.data(), full_actions_.size());
    ++steps_;
    TaskStep result;
    result.reward = reward_of(world, &result.success);
    const bool fell = options_.kind == TaskKind::Push &&
                      world.body_pose(object_body_).translation().z() < object_start_z_ - options_.fall_drop;
    result.terminated = result.success || fell;
    // Every step costs, so ending an episode early would itself pay: a fall is charged for the rest of the
    // episode at the fallen state's cost, never cheaper than staying fallen until truncation.
    if (fell) result.reward *= static_cast<double>(options_.max_steps - steps_ + 1);
    result.truncated = !result.terminated && steps_ >= options_.max_steps;
    return result;
}

void Task::observe(const World& world, double* out, size_t count) const {
    const size_t expected = task_observation_size(options_);
    if (!out || count != expected)
        fail(SCP_ERR_INVALID_ARGUMENT, "task: observation needs " + std::to_string(expected) + " doubles, got " +
                                           std::to_string(count));
    const Model& m = *model_;
    std::vector<double> q(m.dof_joints.size()), qdot(m.dof_joints.size());
    world.joint_positions(q.data());
    world.joint_velocities(qdot.data());
    size_t i = 0;
    for (int d : options_.dofs) out[i++] = q[d];
    for (int d : options_.dofs) out[i++] = qdot[d];
    const Eigen::Isometry3d to_base = world.body_pose(m.robot_body_id(m.robot.root_link)).inverse();
    const Eigen::Vector3d hand = to_base * world.body_pose(gripper_).translation();
    const Eigen::Isometry3d object = to_base * world.body_pose(object_body_);
    const Eigen::Vector3d goal = to_base * goal_;
    const Eigen::Quaterniond rotation(object.linear());
    const Eigen::Vector3d object_position = object.translation();
    for (const Eigen::Vector3d& v : {hand, object_position}) {
        for (int a = 0; a < 3; ++a) out[i++] = v[a];
    }
    out[i++] = rotation.x();
    out[i++] = rotation.y();
    out[i++] = rotation.z();
    out[i++] = rotation.w();
    for (const Eigen::Vector3d& v : {goal, Eigen::Vector3d(hand - object_position), Eigen::Vector3d(object_position - goal)})
        for (int a = 0; a < 3; ++a) out[i++] = v[a];
}

}  // namespace scp
