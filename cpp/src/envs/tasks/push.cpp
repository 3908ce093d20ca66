// Push: move the task object to a goal on the surface it stands on, without knocking it off.
#include <cmath>

#include "common/random.h"
#include "envs/task.h"
#include "model/shape_geometry.h"
#include "model/supports.h"

namespace scp {
namespace {

// Shaping weight of the gripper's distance to the object in the reward: enough to lead the hand to the
// object, small against the object's distance to the goal that the task is about.
constexpr double kApproachWeight = 0.1;

Eigen::AlignedBox3d bounds_at(const SceneElement& element, const Eigen::Isometry3d& pose) {
    Eigen::AlignedBox3d bounds;
    for (const Shape& part : element.parts) bounds.extend(shape_bounds(pose, part));
    return bounds;
}

class Push final : public TaskRules {
public:
    Push(const Model& model, const TaskOptions& options)
        : model_(model), options_(options), statics_(static_parts(model.scene)) {}

    // A point goal_min..goal_max from the object's centre where the whole object would still stand on the
    // top it stands on now.
    std::optional<Eigen::Vector3d> choose_goal(World& world, int object_body,
                                               uint64_t start_seed) const override {
        const Eigen::Isometry3d pose = world.body_pose(object_body);
        const SceneElement& element = model_.scene.elements[model_.bodies[object_body - 1].index];
        const Eigen::AlignedBox3d bounds = bounds_at(element, pose);
        const std::optional<SupportTop> top = support_under(model_.scene, statics_, bounds);
        if (!top) return std::nullopt;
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
            return Eigen::Vector3d(goal.x(), goal.y(), pose.translation().z());
        }
        return std::nullopt;
    }

    std::string goal_requirement() const override { return "room for a goal on its surface"; }

    // Success is judged on the table's plane; the reward uses the full distance so that an object knocked off
    // its table is far from the goal, never nearer than one left standing beside it.
    double reward(const World& world, const Episode& episode, bool* success) const override {
        const Eigen::Vector3d hand = grip_point(world);
        const Eigen::Vector3d object = world.body_pose(episode.object_body).translation();
        *success = (object - episode.goal).head<2>().norm() < options_.success_radius;
        return -(object - episode.goal).norm() - kApproachWeight * (hand - object).norm();
    }

    Eigen::Vector3d achieved_goal(const World& world, const Episode& episode) const override {
        return world.body_pose(episode.object_body).translation();
    }

    bool failed(const World& world, const Episode& episode) const override {
        return world.body_pose(episode.object_body).translation().z() < episode.object_start_z - options_.fall_drop;
    }

private:
    const Model& model_;
    TaskOptions options_;
    std::vector<StaticPart> statics_;
};

}  // namespace

extern const TaskDefinition push_task{
    "push",
    "push the movable object nearest the gripper to a goal on the surface it stands on; reward -|object - goal| "
    "- 0.1 |gripper - object|; success: its centre within success_radius_m of the goal horizontally; fails when "
    "it drops fall_drop_m (sparse and dense: the object's goal-conditioned reward, success within success_radius_m "
    "in 3-D)",
    true, true,
    [](const Model& model, const TaskOptions& options) -> std::unique_ptr<TaskRules> {
        return std::make_unique<Push>(model, options);
    }};

}  // namespace scp
