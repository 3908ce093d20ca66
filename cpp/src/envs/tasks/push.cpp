// Push: move the task object to a goal on the surface it stands on, without knocking it off. push_clear, the same
// task drawn as FetchPush is (issue 48): an object that a push moves without tipping, on a raised top that the
// gripper starts above, and a goal away from the robot or across whose path is clear, so that a scripted
// controller can push every episode's object to its goal.
#include <algorithm>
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

// push_clear's object: at least this tall (FetchPush's cube: 5 cm), at most this many times as tall as it is
// wide (pushed at half its height it slides rather than tips), at most this heavy, on a top this high (not the
// floor: the arm reaches a table's height).
constexpr double kClearMinHeight = 0.05;
constexpr double kClearMaxAspect = 2.0;
constexpr double kClearMaxMass = 2.0;
constexpr double kClearMinTopHeight = 0.3;
// The gripper starts above that top (FetchPush's starts over its table), not under it: from under a table top
// the arm must first find its way out round the top's edge, which no push needs.
constexpr double kClearGripAboveTop = 0.02;
// Its path: from the gripper's place behind it (kClearGripperRoom beyond its bounding circle, away from the goal)
// to the goal, nothing but its own top within kClearGap of its bounding circle, up to kClearHeadroom above the
// top (an upper shelf over it would block the arm).
constexpr double kClearGripperRoom = 0.12;
constexpr double kClearGap = 0.03;
constexpr double kClearHeadroom = 0.4;

Eigen::AlignedBox3d bounds_at(const SceneElement& element, const Eigen::Isometry3d& pose) {
    Eigen::AlignedBox3d bounds;
    for (const Shape& part : element.parts) bounds.extend(shape_bounds(pose, part));
    return bounds;
}

// The horizontal distance from point to an axis-aligned rectangle (0 inside).
double distance_to_rectangle(const Eigen::Vector2d& point, const Eigen::Vector2d& low, const Eigen::Vector2d& high) {
    return (point - point.cwiseMax(low).cwiseMin(high)).norm();
}

class Push final : public TaskRules {
public:
    Push(const Model& model, const TaskOptions& options, bool clear)
        : model_(model), options_(options), statics_(static_parts(model.scene)), clear_(clear) {}

    bool eligible(const World& world, int object_body) const override {
        if (!clear_) return true;
        const SceneElement& element = model_.scene.elements[model_.bodies[object_body - 1].index];
        const Eigen::AlignedBox3d bounds = bounds_at(element, world.body_pose(object_body));
        const Eigen::Vector3d size = bounds.max() - bounds.min();
        const std::optional<SupportTop> top = support_under(model_.scene, statics_, bounds);
        return size.z() >= kClearMinHeight && size.z() <= kClearMaxAspect * std::min(size.x(), size.y()) &&
               element.mass <= kClearMaxMass && top && !statics_[top->part].floor && top->z >= kClearMinTopHeight &&
               grip_point(world).z() >= top->z + kClearGripAboveTop;
    }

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
            if (clear_ && !(pushed_away(world, pose.translation().head<2>(), goal) &&
                            path_clear(world, object_body, pose.translation().head<2>(), goal, radius, *top)))
                continue;
            return Eigen::Vector3d(goal.x(), goal.y(), pose.translation().z());
        }
        return std::nullopt;
    }

    std::string goal_requirement() const override {
        return clear_ ? "a goal on its surface with a clear path (push_clear: an object at least 5 cm tall, at most "
                        "twice as tall as wide, at most 2 kg, on a top at least 0.3 m high, the gripper at least "
                        "2 cm above that top)"
                      : "room for a goal on its surface";
    }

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
    // push_clear pushes away from the robot or across, never toward it: the point behind the object, where the
    // hand starts its push, then lies on the robot's side of the object, within the arm's reach.
    bool pushed_away(const World& world, const Eigen::Vector2d& start, const Eigen::Vector2d& goal) const {
        const int root = model_.robot_body_id(model_.robot.root_link);
        const Eigen::Vector2d base = world.body_pose(root).translation().head<2>();
        return (goal - start).dot(start - base) >= 0.0;
    }

    // Nothing but the object's own top within kClearGap of its circle (radius) swept from the gripper's place
    // behind it to the goal, from the top up to kClearHeadroom: no other object, no wall, shelf side or shelf.
    bool path_clear(const World& world, int object_body, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                    double radius, const SupportTop& top) const {
        const Eigen::Vector2d offset = goal - start;
        // A goal on the start (goal_min 0) has no path to clear beyond the object's own place.
        const Eigen::Vector2d direction = offset.norm() > 1e-9 ? Eigen::Vector2d(offset / offset.norm())
                                                               : Eigen::Vector2d(1.0, 0.0);
        const Eigen::Vector2d from = start - direction * (radius + kClearGripperRoom);
        const double length = (goal - from).norm(), low = top.z + 0.005, high = top.z + kClearHeadroom;
        const int samples = static_cast<int>(std::ceil(length / 0.01)) + 1;
        auto blocks = [&](const Eigen::AlignedBox3d& box) {
            if (box.max().z() <= low || box.min().z() >= high) return false;
            for (int k = 0; k < samples; ++k) {
                const Eigen::Vector2d point = from + (goal - from) * (static_cast<double>(k) / (samples - 1));
                if (distance_to_rectangle(point, box.min().head<2>(), box.max().head<2>()) < radius + kClearGap)
                    return true;
            }
            return false;
        };
        for (size_t p = 0; p < statics_.size(); ++p)
            if (static_cast<int>(p) != top.part && blocks(statics_[p].bounds)) return false;
        for (const int other : model_.object_body_ids) {
            if (other == object_body) continue;
            const SceneElement& element = model_.scene.elements[model_.bodies[other - 1].index];
            if (blocks(bounds_at(element, world.body_pose(other)))) return false;
        }
        return true;
    }

    const Model& model_;
    TaskOptions options_;
    std::vector<StaticPart> statics_;
    bool clear_ = false;
};

}  // namespace

// The registered ids: push sized as FetchPush is, the object within reach of the grip point (0.25 m, about five full
// actions) and a goal 0.10-0.15 m from it (FetchPush: within 0.15 m), never within the 0.05 m success radius at the
// start, so that success takes moving the object. Sequential impulse: the direct solver moves pushed objects
// differently from the converged reference (max 120 against 4 mm, docs/physics.md).
namespace {

TaskRegistration push_registration() {
    TaskRegistration registration;
    registration.object_max_distance_m = 0.25;
    registration.goal_range_min_m = 0.10;
    registration.goal_range_max_m = 0.15;
    return registration;
}

}  // namespace

extern const TaskDefinition push_task{
    "push",
    "push the movable object nearest the gripper to a goal on the surface it stands on; reward -|object - goal| "
    "- 0.1 |gripper - object|; success: its centre within success_radius_m of the goal horizontally; fails when "
    "it drops fall_drop_m (sparse and dense: the object's goal-conditioned reward, success within success_radius_m "
    "in 3-D)",
    true, true,
    [](const Model& model, const TaskOptions& options) -> std::unique_ptr<TaskRules> {
        return std::make_unique<Push>(model, options, false);
    },
    push_registration()};

// push_clear is push's third id version, registered for Fetch, whose hand its scripted ceiling was shown with (95
// of 100 held-out episodes, studies/rl/protocol_v3_environment.md section 2; docs/rl.md); its gripper starts 5-15
// cm from a movable object, as FetchPush's starts near its cube; it steps with the generalized solver, under which
// the environments' own SCP ranking and creep agree by the rule written first (protocol section 1), at half the
// physics time.
namespace {

TaskRegistration push_clear_registration() {
    TaskRegistration registration = push_registration();
    registration.solver = SCP_SOLVER_GENERALIZED;
    registration.starts = "near_object";
    registration.id_name = "Push";
    registration.id_version = 3;
    registration.id_robots = "Fetch";
    return registration;
}

}  // namespace

extern const TaskDefinition push_clear_task{
    "push_clear",
    "push, drawn as FetchPush is: the nearest movable object that a push slides without tipping (at least 5 cm "
    "tall, at most twice as tall as wide, at most 2 kg) on a raised top (at least 0.3 m) with the gripper above "
    "it (at least 2 cm), with a goal away from the "
    "robot or across (never toward it) whose path "
    "from the gripper's place behind the object is clear of other objects, walls and shelves; reward, success and "
    "failure as push's",
    true, true,
    [](const Model& model, const TaskOptions& options) -> std::unique_ptr<TaskRules> {
        return std::make_unique<Push>(model, options, true);
    },
    push_clear_registration()};

}  // namespace scp
