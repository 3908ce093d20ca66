// Reach: touch the task object. The goal is where the object starts.
#include "envs/task.h"

namespace scp {
namespace {

class Reach final : public TaskRules {
public:
    std::optional<Eigen::Vector3d> choose_goal(World& world, int object_body, uint64_t) const override {
        return world.body_pose(object_body).translation();
    }

    double reward(const World& world, const Episode& episode, bool* success) const override {
        bool touching = false;
        for (const ContactRecord& contact : world.contact_log())
            touching = touching || contact.body_b == episode.object_body;
        *success = touching;
        return -(grip_point(world) - world.body_pose(episode.object_body).translation()).norm();
    }
};

}  // namespace

// The registered ids step with the direct solver: at the default step it stays as close to the converged reference
// as the default solver in the joints (p90 13.3 against 11.2 mrad), and the grip point's error at that is far
// inside a 5 cm radius, at 0.65x the physics time (docs/physics.md, the solver accuracy reference).
extern const TaskDefinition reach_task{
    "reach", "touch the movable object nearest the gripper; reward -|gripper - object|; success: a contact with it",
    false, true,
    [](const Model&, const TaskOptions&) -> std::unique_ptr<TaskRules> { return std::make_unique<Reach>(); },
    [] {
        TaskRegistration registration;
        registration.solver = SCP_SOLVER_DIRECT;
        return registration;
    }()};

}  // namespace scp
