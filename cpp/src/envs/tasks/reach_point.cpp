// Reach a point: bring the gripper to a point in free space near where it starts (gymnasium-robotics' FetchReach
// in a furnished room). The goal is a function of the start alone, so every set of acting DOFs gets the same goals.
// It is a point the arm has been to: from the start, the joints between the root and the grip link move at random
// velocities, action by action, until the grip point is a drawn distance from where it started (at most
// kMaxActions), then hold still; where the grip point comes to rest is the goal, if nothing of the robot touched
// anything on the way (so the goal is reachable, not through furniture) and it lies goal_min..goal_max from the
// start's grip point, clear of the scene.
#include <cmath>
#include <vector>

#include "common/random.h"
#include "envs/task.h"
#include "model/shape_geometry.h"
#include "model/supports.h"

namespace scp {
namespace {

// Clearance of a goal from every static part and movable object, and its least height above the floor, m: the
// grip point must be able to sit there without the hand inside anything.
constexpr double kClearance = 0.05;
// Tries per goal: each an excursion of at most kMaxActions actions, then a hold until the drives rest.
constexpr int kExcursions = 12;
constexpr int kMaxActions = 6;
constexpr int kHoldSteps = 240;  // at most 1 s of holding still

// The DOFs whose joints lie between the root link and the grip link: what moves the grip point on the robot.
std::vector<int> arm_dofs(const Model& model) {
    std::vector<bool> on_chain(model.robot.joints.size(), false);
    for (int link = model.grip.link; link >= 0;) {
        const int joint = model.robot.links[link].parent_joint;
        if (joint < 0) break;
        on_chain[joint] = true;
        link = model.robot.joints[joint].parent_link;
    }
    std::vector<int> dofs;
    for (size_t d = 0; d < model.dof_joints.size(); ++d)
        if (on_chain[model.dof_joints[d]]) dofs.push_back(static_cast<int>(d));
    return dofs;
}

class ReachPoint final : public TaskRules {
public:
    ReachPoint(const Model& model, const TaskOptions& options)
        : model_(model), options_(options), statics_(static_parts(model.scene)), arm_(arm_dofs(model)) {}

    std::optional<Eigen::Vector3d> choose_goal(World& world, int, uint64_t start_seed) const override {
        std::vector<uint8_t> start(world.state_size());
        world.get_state(start.data(), start.size());
        const Eigen::Vector3d hand = grip_point(world);
        Random random(start_seed ^ 0x5851F42D4C957F2DULL);
        std::vector<double> actions(model_.dof_joints.size(), 0.0);
        std::optional<Eigen::Vector3d> goal;
        for (int attempt = 0; attempt < kExcursions && !goal; ++attempt) {
            if (attempt > 0) world.set_state(start.data(), start.size());
            for (int d : arm_) actions[d] = random.uniform(-1.0, 1.0);
            // Short of the drawn distance, as the drives' lag carries the arm on while it stops.
            const double reach = 0.8 * random.uniform(options_.goal_min, options_.goal_max);
            world.clear_contact_log();
            for (int k = 0; k < kMaxActions && (grip_point(world) - hand).norm() < reach; ++k)
                world.step(actions.data(), actions.size());
            world.settle(kHoldSteps);
            bool touched = false;
            for (const ContactRecord& contact : world.contact_log()) touched = touched || !contact.support;
            const Eigen::Vector3d reached = grip_point(world);
            const double distance = (reached - hand).norm();
            if (!touched && distance >= options_.goal_min && distance <= options_.goal_max &&
                in_free_space(world, reached))
                goal = reached;
        }
        world.set_state(start.data(), start.size());
        return goal;
    }

    std::string goal_requirement() const override { return "free space near the gripper for a goal"; }

    double reward(const World& world, const Episode& episode, bool* success) const override {
        const double distance = (achieved_goal(world, episode) - episode.goal).norm();
        *success = distance < options_.success_radius;
        return -distance;
    }

private:
    bool in_free_space(const World& world, const Eigen::Vector3d& point) const {
        for (const StaticPart& part : statics_) {
            if (part.floor) {
                if (point.z() < part.bounds.max().z() + kClearance) return false;
                continue;
            }
            if (part.bounds.exteriorDistance(point) < kClearance) return false;
        }
        for (int body : model_.object_body_ids) {
            const SceneElement& element = model_.scene.elements[model_.bodies[body - 1].index];
            Eigen::AlignedBox3d bounds;
            for (const Shape& shape : element.parts) bounds.extend(shape_bounds(world.body_pose(body), shape));
            if (bounds.exteriorDistance(point) < kClearance) return false;
        }
        return true;
    }

    const Model& model_;
    TaskOptions options_;
    std::vector<StaticPart> statics_;
    std::vector<int> arm_;  // DOF indices
};

}  // namespace

// The registered ids step with the direct solver, as reach's do (reach.cpp says why).
extern const TaskDefinition reach_point_task{
    "reach_point",
    "bring the gripper (the robot's grip point) within success_radius_m of a point goal_min_m..goal_max_m from "
    "where it starts, in free space, where the arm has been without touching anything; reward -|gripper - goal| "
    "(shaped and dense) or 0/-1 (sparse); success: within success_radius_m; the observation holds no object",
    true, false,
    [](const Model& model, const TaskOptions& options) -> std::unique_ptr<TaskRules> {
        return std::make_unique<ReachPoint>(model, options);
    },
    [] {
        TaskRegistration registration;
        registration.solver = SCP_SOLVER_DIRECT;
        return registration;
    }()};

}  // namespace scp
