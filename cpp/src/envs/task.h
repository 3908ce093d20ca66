// Reinforcement-learning tasks on one World: what an episode starts from, what the agent observes, its reward
// and when the episode ends. Pure functions of the world and the episode's seed, so N environments stepped on
// any threads give the bytes of N stepped one by one.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <vector>

#include "model/model.h"
#include "model/supports.h"
#include "physics/world.h"

namespace scp {

enum class TaskKind { Reach, Push };

struct TaskOptions {
    TaskKind kind = TaskKind::Push;
    std::vector<int> dofs;          // the DOFs the agent acts on (model DOF indices); the others hold still
    int max_steps = 50;             // actions per episode before it is truncated
    double goal_min = 0.10;         // push: goal distance from the object's start, m
    double goal_max = 0.25;
    double success_radius = 0.05;   // push: the object's centre within this of the goal (horizontally), m
    double object_max_distance = 0.5;  // the task object: the movable object nearest the gripper, within this
    double fall_drop = 0.1;         // push: the episode ends (failed) when the object drops this far, m
    SamplerOptions sampler;         // start states; reach starts by default (set by default_task_options)
    int max_start_draws = 64;       // start states drawn per reset before giving up
};

TaskOptions default_task_options();

// Observation layout, doubles, every position in the robot base frame (x forward, z up):
//   q[k], qdot[k] of the acting DOFs, gripper (3), object position (3), object orientation as a quaternion
//   (x, y, z, w; 4), goal (3; reach: the object's start position), gripper - object (3), object - goal (3).
size_t task_observation_size(const TaskOptions& options);

// Index of the first action that is not finite or lies outside [-1, 1]; count when all are good.
size_t first_bad_action(const double* actions, size_t count);

struct TaskStep {
    double reward = 0.0;
    bool terminated = false;  // success, or (push) the object fell
    bool truncated = false;   // max_steps reached
    bool success = false;
};

class Task {
public:
    Task(std::shared_ptr<const Model> model, const TaskOptions& options);

    // A new episode: a start state drawn from seed (redrawn until a movable object lies within reach and,
    // for push, a goal fits on the surface it stands on), then the goal.
    void reset(World& world, uint64_t seed);
    // One action on the acting DOFs (each in [-1, 1]); the reward and the end flags of this step.
    TaskStep step(World& world, const double* actions, size_t count);
    void observe(const World& world, double* out, size_t count) const;

    int object_body() const { return object_body_; }
    const Eigen::Vector3d& goal() const { return goal_; }
    int steps() const { return steps_; }

private:
    double reward_of(const World& world, bool* success) const;

    std::shared_ptr<const Model> model_;
    TaskOptions options_;
    std::vector<StaticPart> statics_;
    int gripper_ = 0;  // body id
    std::vector<double> full_actions_;
    int object_body_ = 0;
    Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
    double object_start_z_ = 0.0;
    int steps_ = 0;
};

}  // namespace scp
