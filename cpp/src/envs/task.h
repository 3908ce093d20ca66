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

// What an episode's reward is. Shaped: the task's own reward (a function of the whole world; success ends the
// episode). Sparse and dense: goal-conditioned, a function of the achieved and desired goals alone, as
// gymnasium-robotics' GoalEnv: sparse 0 at the goal and -1 elsewhere, dense -|achieved - desired|; success
// (the two goals within success_radius) does not end the episode, a failure does.
enum class RewardType { Shaped, Sparse, Dense };

struct TaskOptions {
    std::string name = "push";      // a task of the registry (envs/task_registry.h)
    std::vector<int> dofs;          // the DOFs the agent acts on (model DOF indices); the others hold still
    int max_steps = 50;             // actions per episode before it is truncated
    double goal_min = 0.10;         // push: goal distance from the object's start, m
    double goal_max = 0.25;
    double success_radius = 0.05;   // push: the object's centre within this of the goal (horizontally), m
    double object_max_distance = 0.5;  // the task object: the movable object nearest the gripper, within this
    double fall_drop = 0.1;         // push: the episode ends (failed) when the object drops this far, m
    // Per acting DOF, in (0, 1]: an action a on it commands a * scale (of its velocity limit, or of its travel in
    // one action under position actions). Empty: 1 for every DOF.
    std::vector<double> action_scales;
    SamplerOptions sampler;         // start states; reach starts by default (set by default_task_options)
    int max_start_draws = 64;       // start states drawn per reset before giving up
    RewardType reward_type = RewardType::Shaped;
};

// The name of a reward type ("shaped", "sparse", "dense") and back; an unknown name is SCP_ERR_INVALID_ARGUMENT.
const char* reward_type_name(RewardType type);
RewardType parse_reward_type(const std::string& name);

TaskOptions default_task_options();

// Observation layout (doubles; positions in the current robot base frame, x forward, z up, unless said):
// robot, every task: per model DOF (acting or not) its position, cos and sin for a continuous joint; per DOF its
//   velocity; per DOF its drive's lag (World::drive_lags: the commanded position minus the position); the base's
//   pose in the episode's start frame (x, y, cos yaw, sin yaw); the base's velocity in its own frame (forward,
//   left, yaw rate); the grip point (3).
// the task object, tasks that observe one (TaskDefinition::observes_object): its position (3), quaternion (x, y,
//   z, w), grip point - object (3), linear (3) and angular (3) velocity.
// shaped: the goal (3), then object - goal (3) with an object, else grip point - goal (3).
// sparse or dense (goal-conditioned): nothing else that depends on the goal, so that a relabelled goal (hindsight
//   experience replay) leaves the observation true; then the achieved goal (3) and the desired goal (3), both in
//   the episode's start frame (the base frame when the episode began), so that goals of different steps compare
//   even when the base drives.
constexpr size_t kGoalSize = 3;

// One named part of the observation: its first double and how many.
struct ObservationField {
    const char* name;  // static
    size_t offset = 0;
    size_t size = 0;
};

// The goal-conditioned reward of each pair (achieved[i], desired[i]) and whether it counts as success; goals are
// rounded to float first, so goals read back from a float32 observation give the step's reward to the bit.
void goal_rewards(RewardType type, double success_radius, const double* achieved, const double* desired,
                  size_t count, double* rewards, uint8_t* success);

// Index of the first action that is not finite or lies outside [-1, 1]; count when all are good.
size_t first_bad_action(const double* actions, size_t count);

// The model's grip point in the world (Model::grip): what every task calls the gripper.
Eigen::Vector3d grip_point(const World& world);

// What a task's rules see of the running episode.
struct Episode {
    int object_body = 0;            // body id
    Eigen::Vector3d goal = Eigen::Vector3d::Zero();
    double object_start_z = 0.0;
    Eigen::Isometry3d start_base = Eigen::Isometry3d::Identity();  // the robot base when the episode began
};

// What differs between tasks. One instance per environment, made with its model and options; every call is a
// pure function of its arguments and the instance, so environments stay independent of threads.
class TaskRules {
public:
    virtual ~TaskRules() = default;
    // The goal of an episode on object_body in the start state just drawn from start_seed; nullopt draws another.
    // It may simulate from the start (reach_point tries its goals out), but leaves the world in that start.
    virtual std::optional<Eigen::Vector3d> choose_goal(World& world, int object_body, uint64_t start_seed) const = 0;
    // What choose_goal needs of a start besides the object, for the message when no draw has it ("" if nothing).
    virtual std::string goal_requirement() const { return ""; }
    // Whether a movable object may be an episode's task object in this start (the nearest one that may is taken).
    virtual bool eligible(const World& world, int object_body) const { return true; }
    // This step's shaped reward; *success when the task is done (which ends the episode).
    virtual double reward(const World& world, const Episode& episode, bool* success) const = 0;
    // What the agent moves toward the goal (world frame; tasks whose definition is goal_conditioned).
    virtual Eigen::Vector3d achieved_goal(const World& world, const Episode& episode) const {
        return grip_point(world);
    }
    // Whether the episode failed: it ends; under the shaped reward that step's reward is charged for each step left.
    virtual bool failed(const World& world, const Episode& episode) const { return false; }
};

// How a task's environments are made by name (the gymnasium ids and scp-bench rl), read by Python through
// scp_task_get_info: with it, a task is declared in its own file and its registry entry alone.
struct TaskRegistration {
    scp_solver_kind solver = SCP_SOLVER_SEQUENTIAL_IMPULSE;  // the physics its registered environments step with
    const char* starts = "reach";  // its episodes' start distribution (a name of scpcore.engine.starts)
    // The registered ids' sizing of the object and goal; 0: the environment options' own defaults.
    double object_max_distance_m = 0.0;
    double goal_range_min_m = 0.0;
    double goal_range_max_m = 0.0;
    const char* id_name = "";  // its name in the ids ("Push"); "": the task's own name, capitalised
    int id_version = 2;
    const char* id_robots = "";  // comma-separated robots of its ids ("Fetch"); "": every bundled robot
};

struct TaskDefinition {
    const char* name;         // what TaskOptions::name and scp_env_options.task call it
    const char* description;  // one line: the goal, reward, success and failure
    // Success is the achieved goal within success_radius of the goal, so the task runs with the sparse and dense
    // rewards too (reach's success is a contact: it cannot).
    bool goal_conditioned;
    // Whether the observation holds the task object (reach_point's goal is a point in free space: it does not).
    bool observes_object;
    // The rules of one environment; the model outlives them.
    std::unique_ptr<TaskRules> (*make)(const Model& model, const TaskOptions& options);
    TaskRegistration registration{};
};

struct TaskStep {
    double reward = 0.0;
    bool terminated = false;  // the task's failure (push: the object fell), or (shaped) success
    bool truncated = false;   // max_steps reached
    bool success = false;
};

class Task {
public:
    Task(std::shared_ptr<const Model> model, const TaskOptions& options);

    // A new episode: a start state drawn from seed (redrawn until a movable object lies within reach and the
    // task finds a goal for it), then the goal.
    void reset(World& world, uint64_t seed);
    // A new episode from a start state reset() drew before (the world already holds it; its episode as reset()
    // left it), with a goal drawn afresh from goal_seed (the start's own goal if no other draw finds one).
    void begin(World& world, const Episode& start, uint64_t goal_seed);
    const Episode& episode() const { return episode_; }
    // One action on the acting DOFs (each in [-1, 1]); the reward and the end flags of this step.
    TaskStep step(World& world, const double* actions, size_t count);
    void observe(const World& world, double* out, size_t count) const;
    const TaskOptions& options() const { return options_; }
    size_t observation_size() const { return observation_size_; }
    // The observation's parts in order, named (task.h's layout); they tile it.
    const std::vector<ObservationField>& observation_fields() const { return fields_; }
    // Where the two goals start in a goal-conditioned observation (0 under the shaped reward).
    size_t achieved_goal_offset() const { return goal_conditioned() ? observation_size_ - 2 * kGoalSize : 0; }
    size_t desired_goal_offset() const { return goal_conditioned() ? observation_size_ - kGoalSize : 0; }

    int object_body() const { return episode_.object_body; }
    const Eigen::Vector3d& goal() const { return episode_.goal; }
    int steps() const { return steps_; }

private:
    bool goal_conditioned() const { return options_.reward_type != RewardType::Shaped; }
    // Achieved and desired goal in the episode's start frame, as the observation holds them.
    void goals(const World& world, Eigen::Vector3d* achieved, Eigen::Vector3d* desired) const;
    void start_episode(const World& world);

    std::shared_ptr<const Model> model_;
    TaskOptions options_;
    std::unique_ptr<TaskRules> rules_;
    bool observes_object_ = true;
    std::vector<ObservationField> fields_;
    size_t observation_size_ = 0;
    std::vector<double> full_actions_;
    Episode episode_;
    int steps_ = 0;
};

}  // namespace scp
