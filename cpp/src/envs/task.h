// Reinforcement-learning tasks on one World: what an episode starts from, what the agent observes, its reward
// and when the episode ends. Pure functions of the world and the episode's seed, so N environments stepped on
// any threads give the bytes of N stepped one by one.
//
// A task (envs/tasks/<name>.cpp, listed in envs/task_registry.cpp) decides only its goal, reward, success and
// failure (TaskRules); the episode around it is Task's, the same for every task.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/model.h"
#include "physics/world.h"

namespace scp {

struct TaskOptions {
    std::string name = "push";      // a task of the registry (envs/task_registry.h)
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

// What a task's rules see of the running episode.
struct Episode {
    int gripper = 0;                // body ids
    int object_body = 0;
    Eigen::Vector3d goal = Eigen::Vector3d::Zero();
    double object_start_z = 0.0;
};

// What differs between tasks. One instance per environment, made with its model and options; every call is a
// pure function of its arguments and the instance, so environments stay independent of threads.
class TaskRules {
public:
    virtual ~TaskRules() = default;
    // The goal of an episode on object_body in the start state just drawn from start_seed; nullopt draws another.
    virtual std::optional<Eigen::Vector3d> choose_goal(const World& world, int object_body,
                                                       uint64_t start_seed) const = 0;
    // What choose_goal needs of a start besides the object, for the message when no draw has it ("" if nothing).
    virtual std::string goal_requirement() const { return ""; }
    // This step's reward; *success when the task is done (which ends the episode).
    virtual double reward(const World& world, const Episode& episode, bool* success) const = 0;
    // Whether the episode failed: it ends, and that step's reward is charged for each step left.
    virtual bool failed(const World& world, const Episode& episode) const { return false; }
};

struct TaskDefinition {
    const char* name;         // what TaskOptions::name and scp_env_options.task call it
    const char* description;  // one line: the goal, reward, success and failure
    // The rules of one environment; the model outlives them.
    std::unique_ptr<TaskRules> (*make)(const Model& model, const TaskOptions& options);
};

struct TaskStep {
    double reward = 0.0;
    bool terminated = false;  // success, or the task's failure (push: the object fell)
    bool truncated = false;   // max_steps reached
    bool success = false;
};

class Task {
public:
    Task(std::shared_ptr<const Model> model, const TaskOptions& options);

    // A new episode: a start state drawn from seed (redrawn until a movable object lies within reach and the
    // task finds a goal for it), then the goal.
    void reset(World& world, uint64_t seed);
    // One action on the acting DOFs (each in [-1, 1]); the reward and the end flags of this step.
    TaskStep step(World& world, const double* actions, size_t count);
    void observe(const World& world, double* out, size_t count) const;

    int object_body() const { return episode_.object_body; }
    const Eigen::Vector3d& goal() const { return episode_.goal; }
    int steps() const { return steps_; }

private:
    std::shared_ptr<const Model> model_;
    TaskOptions options_;
    std::unique_ptr<TaskRules> rules_;
    std::vector<double> full_actions_;
    Episode episode_;
    int steps_ = 0;
};

}  // namespace scp
