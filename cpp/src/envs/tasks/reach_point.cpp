// Reach a point: bring the gripper to a point in free space near where it starts (gymnasium-robotics' FetchReach
// in a furnished room). The goal is a function of the start alone, so every set of acting DOFs gets the same goals.
#include <cmath>

#include "common/random.h"
#include "envs/task.h"
#include "model/kinematics.h"
#include "model/shape_geometry.h"
#include "model/supports.h"

namespace scp {
namespace {

// Clearance of a goal from every static part and movable object, and its least height above the floor, m: the
// gripper link's origin must be able to sit there without the hand inside anything.
constexpr double kClearance = 0.05;

class ReachPoint final : public TaskRules {
public:
    ReachPoint(const Model& model, const TaskOptions& options)
        : model_(model),
          options_(options),
          statics_(static_parts(model.scene)),
          gripper_(model.robot_body_id(deepest_link(model.robot))) {}

    // A point goal_min..goal_max from the gripper in a uniformly drawn direction, kClearance clear of the scene.
    std::optional<Eigen::Vector3d> choose_goal(const World& world, int, uint64_t start_seed) const override {
        const Eigen::Vector3d hand = world.body_pose(gripper_).translation();
        Random random(start_seed ^ 0x5851F42D4C957F2DULL);
        for (int attempt = 0; attempt < 100; ++attempt) {
            const double z = random.uniform(-1.0, 1.0), angle = random.uniform(-M_PI, M_PI);
            const double planar = std::sqrt(std::max(0.0, 1.0 - z * z));
            const Eigen::Vector3d direction(planar * std::cos(angle), planar * std::sin(angle), z);
            const Eigen::Vector3d goal = hand + random.uniform(options_.goal_min, options_.goal_max) * direction;
            if (in_free_space(world, goal)) return goal;
        }
        return std::nullopt;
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
    int gripper_;  // the body whose origin Task observes as the gripper
};

}  // namespace

extern const TaskDefinition reach_point_task{
    "reach_point",
    "bring the gripper within success_radius_m of a point goal_min_m..goal_max_m from where it starts, in free "
    "space; reward -|gripper - goal| (shaped and dense) or 0/-1 (sparse); success: within success_radius_m",
    true,
    [](const Model& model, const TaskOptions& options) -> std::unique_ptr<TaskRules> {
        return std::make_unique<ReachPoint>(model, options);
    }};

}  // namespace scp
