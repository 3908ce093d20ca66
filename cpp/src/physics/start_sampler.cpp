// Seeded start states for SC-experiments.
//
// Distribution (documented in docs/scp_run.md, "Start states"):
//  - base: with near_furniture, a piece of furniture is drawn uniformly, then one side of its floor-plan bounding
//    box with probability proportional to the side's length, a point uniformly along that side, and the base is
//    put outside it at footprint radius + gap (gap uniform in [min_gap, max_gap]), facing the side, heading noise
//    uniform in +-yaw_noise_deg; without it, a room is drawn in proportion to its area and the base uniformly in
//    it with a uniform heading. The footprint must lie inside the room that holds the furniture.
//  - joints: every DOF with limits uniformly in [lower + m, upper - m], m = joint_limit_margin_s * max_velocity
//    (the middle of the range when narrower than 2m); unlimited joints uniformly in [-pi, pi). The same rule for
//    every DOF: it keeps a length-l sequence from reaching a limit in most experiments, since a limit makes the
//    order of actions matter whatever the environment does. Non-DOF movable joints sit at 0 (clamped).
//  - with reach: the joints are drawn first (as above); then a target uniformly among the movable objects, the
//    fixtures and the furniture (for furniture, a point uniformly on the edges of its top, the top of its
//    bounding box), a heading uniformly in [-pi, pi) and a point uniformly within reach_max of the target in the horizontal
//    plane for the gripper (the origin of the deepest link of the robot); the base goes where that puts the
//    gripper, which must then lie reach_min to reach_max from the target (the object's bounding box, or the
//    edge), with the footprint inside a room.
//  - a robot welded by the model option fixed_base (an arm without a "world" link): with near_furniture, a piece
//    of furniture is drawn uniformly, a point uniformly on the edges of its top (the top of its bounding box),
//    and the root put on the top at footprint radius + gap inward from that point, 1 mm above it, facing across
//    the top (heading noise as above); the footprint must lie on the top. Without it the root stays at
//    base_pose, and a URDF that bolts its root to "world" keeps it where the URDF (and base_pose) put it.
//    Joints as above.
//  - a placement is accepted when no robot link penetrates another link, furniture, walls, objects, or the floor
//    (links that touch the floor in the zero pose, wheels and casters, may); then all motors hold still for
//    settle_s simulated seconds so objects come to rest, and the state is taken with time reset to 0; objects at
//    rest by then (below their sleeping thresholds) are put to sleep, to be woken by the first contact.
//  - a scene with scheduled elements: the state's time is drawn uniformly in [0, the longest schedule period)
//    from a stream of its own, and the settle ends at that time (so placements are drawn as without schedules).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "common/error.h"
#include "common/random.h"
#include "physics/world_impl.h"

namespace scp {
namespace {

// Salts the seed of the start clock's own stream (see sample_start).
constexpr uint64_t kClockSalt = 0x5343504B434C4F43ULL;

struct Rect {
    Eigen::Vector2d min, max;
    bool contains(const Eigen::Vector2d& p, double inset) const {
        return p.x() - inset >= min.x() && p.x() + inset <= max.x() && p.y() - inset >= min.y() &&
               p.y() + inset <= max.y();
    }
    double area() const { return (max - min).prod(); }
};

// What a reach start puts the gripper near: an object or fixture (its bounding box) or a furniture top edge.
struct ReachTarget {
    bool furniture = false;
    Eigen::AlignedBox3d box;  // object or furniture bounds in the world
};

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

double distance_to_box(const Eigen::Vector3d& p, const Eigen::AlignedBox3d& box) {
    return (p - p.cwiseMax(box.min()).cwiseMin(box.max())).norm();
}

// Corners of a furniture top, in order around it.
std::array<Eigen::Vector3d, 4> top_corners(const Eigen::AlignedBox3d& box) {
    const double z = box.max().z();
    return {Eigen::Vector3d(box.min().x(), box.min().y(), z), Eigen::Vector3d(box.max().x(), box.min().y(), z),
            Eigen::Vector3d(box.max().x(), box.max().y(), z), Eigen::Vector3d(box.min().x(), box.max().y(), z)};
}

// A point drawn uniformly on the edges of a furniture top, and which edge (0: -y side, 1: +x, 2: +y, 3: -x).
struct TopEdgePoint {
    int edge;
    Eigen::Vector3d point;
};

TopEdgePoint random_top_edge_point(const Eigen::AlignedBox3d& box, Random& random) {
    const auto corners = top_corners(box);
    const Eigen::Vector2d size = box.sizes().head<2>();
    const double pick = random.uniform(0.0, 2.0 * (size.x() + size.y()));
    const double along = random.uniform();
    const int edge = pick < size.x() ? 0 : pick < size.x() + size.y() ? 1 : pick < 2 * size.x() + size.y() ? 2 : 3;
    return {edge, corners[edge] + along * (corners[(edge + 1) % 4] - corners[edge])};
}

double distance_to_top_edges(const Eigen::Vector3d& p, const Eigen::AlignedBox3d& box) {
    const auto corners = top_corners(box);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i) best = std::min(best, distance_to_segment(p, corners[i], corners[(i + 1) % 4]));
    return best;
}

void check_sampler_options(const SamplerOptions& o) {
    auto finite_nonnegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
    if (!finite_nonnegative(o.min_gap) || !finite_nonnegative(o.max_gap) || o.min_gap > o.max_gap)
        fail(SCP_ERR_INVALID_ARGUMENT, "sampler: need 0 <= min_gap <= max_gap (finite), got " +
                                           std::to_string(o.min_gap) + ", " + std::to_string(o.max_gap));
    if (!finite_nonnegative(o.yaw_noise_deg) || o.yaw_noise_deg > 180.0)
        fail(SCP_ERR_INVALID_ARGUMENT, "sampler: yaw_noise_deg must lie in [0, 180]");
    if (!finite_nonnegative(o.joint_limit_margin_s))
        fail(SCP_ERR_INVALID_ARGUMENT, "sampler: joint_limit_margin_s must be a finite number >= 0");
    if (!finite_nonnegative(o.settle_s) || o.settle_s > 60.0)
        fail(SCP_ERR_INVALID_ARGUMENT, "sampler: settle_s must lie in [0, 60]");
    if (!finite_nonnegative(o.reach_min) || !finite_nonnegative(o.reach_max) || o.reach_min > o.reach_max ||
        o.reach_max > 2.0)
        fail(SCP_ERR_INVALID_ARGUMENT, "sampler: need 0 <= reach_min <= reach_max <= 2 m, got " +
                                           std::to_string(o.reach_min) + ", " + std::to_string(o.reach_max));
    if (o.max_attempts < 1 || o.max_attempts > 1000000)
        fail(SCP_ERR_INVALID_ARGUMENT, "sampler: max_attempts must lie in [1, 1000000]");
}

Eigen::AlignedBox3d element_bounds(const SceneElement& element) {
    Eigen::AlignedBox3d box;
    for (const Shape& part : element.parts) box.extend(shape_bounds(element.pose, part));
    return box;
}

Rect floor_plan_box(const btCollisionObject& object) {
    btVector3 low, high;
    object.getCollisionShape()->getAabb(object.getWorldTransform(), low, high);
    return {Eigen::Vector2d(low.x(), low.y()), Eigen::Vector2d(high.x(), high.y())};
}

// Why no start was found, and which sampler option would change that: what rejected the attempts (placements
// outside a room or off the reach distance; collisions, the most frequent pair named) and the DOFs the
// joint-limit margin pins at mid-range (a range shorter than twice the margin).
std::string sampling_failure(const Model& m, const SamplerOptions& options, uint64_t seed,
                             const std::map<std::pair<int, int>, int>& rejected_by_pair) {
    std::ostringstream text;
    text << "sampler: no collision-free start state in " << options.max_attempts << " attempts (start seed " << seed
         << ")";
    int collided = 0;
    std::pair<std::pair<int, int>, int> most{{0, 0}, 0};
    for (const auto& [pair, count] : rejected_by_pair) {
        collided += count;
        if (count > most.second) most = {pair, count};
    }
    const int missed = options.max_attempts - collided;
    text << ": " << missed << " placed the robot outside the rooms" << (options.reach ? " or off the reach distance" : "")
         << ", " << collided << " collided";
    if (collided > 0) {
        const auto [a, b] = most.first;
        const bool self = b <= static_cast<int>(m.robot.links.size());
        text << ", most often '" << m.bodies[a - 1].name << "' with '" << m.bodies[b - 1].name << "' (" << most.second
             << (self ? ", a self-collision" : "") << ")";
    }
    std::string pinned;
    int pinned_count = 0;
    for (int joint_index : m.dof_joints) {
        const RobotJoint& joint = m.robot.joints[joint_index];
        if (joint.has_limits && joint.upper - joint.lower < 2.0 * options.joint_limit_margin_s * joint.max_velocity) {
            pinned += (pinned.empty() ? "'" : ", '") + joint.name + "'";
            ++pinned_count;
        }
    }
    if (pinned_count > 0)
        text << (pinned_count == 1 ? "; DOF " : "; DOFs ") << pinned
             << (pinned_count == 1 ? " has" : " have") << " less range than twice the joint-limit margin "
             << "(joint_limit_margin_s = " << options.joint_limit_margin_s << " s of travel) and "
             << (pinned_count == 1 ? "starts" : "all start") << " at mid-range";
    text << ". Try " << (pinned.empty() ? "" : "joint_limit_margin_s 0, ") << "more max_attempts"
         << (options.near_furniture || options.reach ? ", other start distributions" : "")
         << (collided > 0 ? " or fewer DOFs" : "");
    return text.str();
}

}  // namespace

void World::sample_start(uint64_t seed, const SamplerOptions& options) {
    check_sampler_options(options);
    Impl& w = *impl_;
    const Model& m = model();
    const RobotDesc& robot = m.robot;
    Random random(seed);

    std::vector<Rect> rooms;
    for (const Room& room : m.scene.rooms) rooms.push_back({room.min, room.max});
    std::vector<int> furniture;
    for (size_t e = 0; e < m.scene.elements.size(); ++e) {
        const SceneCategory category = m.scene.elements[e].category;
        if (category == SceneCategory::Furniture) furniture.push_back(static_cast<int>(e));
        if (rooms.empty() && category == SceneCategory::Floor) rooms.push_back(floor_plan_box(*w.statics[e]));
    }
    if (rooms.empty()) fail(SCP_ERR_INVALID_ARGUMENT, "sampler: the scene has neither rooms nor a floor");

    // Footprint radius (and, for a fixed base, the root's lowest point) from the zero pose with the root at the
    // origin; the links allowed to touch the floor are the model's support.
    reset();
    if (robot.fixed_base) w.set_robot_configuration(Eigen::Isometry3d::Identity(), zero_joint_positions(robot));
    double footprint = 0.0, root_bottom = 0.0;
    if (!robot.links[robot.root_link].collisions.empty()) {
        const Eigen::AlignedBox3d bounds = w.link_collision_bounds(robot.root_link);
        footprint = std::max({std::fabs(bounds.min().x()), std::fabs(bounds.min().y()), std::fabs(bounds.max().x()),
                              std::fabs(bounds.max().y())});
        root_bottom = bounds.min().z();
    }
    const int robot_bodies = static_cast<int>(robot.links.size());

    // The first penetrating pair a rejected placement had (body ids, a < b), or {0, 0} when it had none.
    auto robot_collision = [&]() -> std::pair<int, int> {
        btDispatcher* dispatcher = w.dynamics->getDispatcher();
        for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
            const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
            bool penetrating = false;
            for (int p = 0; p < manifold->getNumContacts(); ++p)
                penetrating = penetrating || manifold->getContactPoint(p).getDistance() < 0.0;
            if (!penetrating) continue;
            int a = manifold->getBody0()->getUserIndex(), b = manifold->getBody1()->getUserIndex();
            if (a > b) std::swap(a, b);
            if (a > robot_bodies) continue;  // scene-only contact
            if (b <= robot_bodies || !m.is_support_contact(a, b)) return {a, b};
        }
        return {0, 0};
    };
    std::map<std::pair<int, int>, int> rejected_by_pair;

    auto sample_joints = [&]() {
        std::vector<double> joints = zero_joint_positions(robot);
        for (int joint_index : m.dof_joints) {
            const RobotJoint& joint = robot.joints[joint_index];
            if (joint.has_limits) {
                const double margin = options.joint_limit_margin_s * joint.max_velocity;
                double low = joint.lower + margin, high = joint.upper - margin;
                if (low > high) low = high = 0.5 * (joint.lower + joint.upper);
                joints[joint_index] = random.uniform(low, high);
            } else {
                joints[joint_index] = random.uniform(-M_PI, M_PI);
            }
        }
        return joints;
    };

    std::vector<ReachTarget> targets;
    if (options.reach) {
        if (robot.fixed_base) fail(SCP_ERR_INVALID_ARGUMENT, "sampler: reach starts need a mobile robot");
        for (size_t e = 0; e < m.scene.elements.size(); ++e) {
            const SceneElement& element = m.scene.elements[e];
            if (element.category != SceneCategory::Object && element.category != SceneCategory::Fixture &&
                element.category != SceneCategory::Furniture)
                continue;
            if (options.reach_objects_only && element.category != SceneCategory::Object) continue;
            ReachTarget target;
            target.furniture = element.category == SceneCategory::Furniture;
            target.box = element_bounds(element);
            targets.push_back(target);
        }
        if (targets.empty())
            fail(SCP_ERR_INVALID_ARGUMENT,
                 options.reach_objects_only ? "sampler: reach starts near objects need movable objects in the scene"
                                            : "sampler: reach starts need objects, fixtures or furniture in the scene");
    }
    const int gripper = deepest_link(robot);

    std::vector<Eigen::AlignedBox3d> furniture_bounds;
    for (int element : furniture) furniture_bounds.push_back(element_bounds(m.scene.elements[element]));

    // With scheduled elements the start's clock is drawn uniformly in [0, longest period), so that starts do not
    // all see the schedules in one phase. It comes from a stream of its own (the seed, salted): the placement
    // draws stay those of the same scene without schedules, so a scene and its scheduled variant start alike
    // wherever the moving elements leave the placement free, and scenes without schedules are unchanged. The
    // settle runs up to the drawn time, so the state shows the elements where the drawn time puts them.
    const int settle_steps = static_cast<int>(std::lround(options.settle_s / m.options.physics_dt));
    double start_time = 0.0;
    if (m.has_schedules()) {
        Random clock(seed ^ kClockSalt);
        start_time = clock.uniform(0.0, m.longest_schedule_period);
        w.time = start_time - settle_steps * m.options.physics_dt;
        w.pose_kinematics(w.time, w.time);  // the furniture boxes below are read from the posed bodies
    }

    const double yaw_noise = options.yaw_noise_deg * M_PI / 180.0;
    for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
        Eigen::Vector2d position;
        double yaw = 0.0;
        std::vector<double> joints;
        Eigen::Isometry3d root = robot.fixed_base_origin;
        if (robot.fixed_base) {
            if (!robot.world_joint && options.near_furniture && !furniture.empty()) {
                // Mounted on a furniture top near one of its edges, facing across the top.
                const Eigen::AlignedBox3d& top = furniture_bounds[random.below(furniture.size())];
                const TopEdgePoint on_edge = random_top_edge_point(top, random);
                const Eigen::Vector2d inward[4] = {{0.0, 1.0}, {-1.0, 0.0}, {0.0, -1.0}, {1.0, 0.0}};
                const int edge = on_edge.edge;
                const double inset = footprint + random.uniform(options.min_gap, options.max_gap);
                position = on_edge.point.head<2>() + inset * inward[edge];
                const Rect surface{top.min().head<2>(), top.max().head<2>()};
                if (!surface.contains(position, footprint)) continue;
                yaw = std::atan2(inward[edge].y(), inward[edge].x()) + random.uniform(-yaw_noise, yaw_noise);
                root = Eigen::Isometry3d::Identity();
                // 1 mm above the top: the base is welded, and must not start inside the furniture.
                root.translation() = Eigen::Vector3d(position.x(), position.y(), top.max().z() - root_bottom + 0.001);
                root.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
            }
        } else if (options.reach) {
            joints = sample_joints();
            const ReachTarget& target = targets[random.below(targets.size())];
            Eigen::Vector3d anchor = target.box.center();
            if (target.furniture) anchor = random_top_edge_point(target.box, random).point;
            yaw = random.uniform(-M_PI, M_PI);
            const double radius = options.reach_max * std::sqrt(random.uniform());
            const double angle = random.uniform(-M_PI, M_PI);
            Eigen::Isometry3d placed = Eigen::Isometry3d::Identity();
            placed.translation().z() = w.resting_base_height;
            w.set_robot_configuration(placed, joints);
            const Eigen::Vector3d reach = w.link_frame(gripper).translation();  // base at the origin, heading 0
            const Eigen::Rotation2Dd heading(yaw);
            const Eigen::Vector2d wanted = anchor.head<2>() + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
            position = wanted - heading * reach.head<2>();
            const Eigen::Vector3d tip(wanted.x(), wanted.y(), reach.z());
            const double distance = target.furniture ? distance_to_top_edges(tip, target.box) : distance_to_box(tip, target.box);
            if (distance < options.reach_min || distance > options.reach_max) continue;
            bool inside = false;
            for (const Rect& room : rooms) inside = inside || room.contains(position, footprint);
            if (!inside) continue;
        } else if (options.near_furniture && !furniture.empty()) {
            const int element = furniture[random.below(furniture.size())];
            const Rect box = floor_plan_box(*w.statics[element]);
            const Eigen::Vector2d size = box.max - box.min;
            const double pick = random.uniform(0.0, 2.0 * (size.x() + size.y()));
            const double along = random.uniform();
            const double offset = footprint + random.uniform(options.min_gap, options.max_gap);
            if (pick < size.y()) {  // -x side, face +x
                position = {box.min.x() - offset, box.min.y() + along * size.y()};
                yaw = 0.0;
            } else if (pick < 2.0 * size.y()) {  // +x side, face -x
                position = {box.max.x() + offset, box.min.y() + along * size.y()};
                yaw = M_PI;
            } else if (pick < 2.0 * size.y() + size.x()) {  // -y side, face +y
                position = {box.min.x() + along * size.x(), box.min.y() - offset};
                yaw = M_PI / 2.0;
            } else {  // +y side, face -y
                position = {box.min.x() + along * size.x(), box.max.y() + offset};
                yaw = -M_PI / 2.0;
            }
            yaw += random.uniform(-yaw_noise, yaw_noise);
            const Eigen::Vector2d centre = 0.5 * (box.min + box.max);
            bool inside = true;
            for (const Rect& room : rooms)
                if (room.contains(centre, 0.0)) inside = room.contains(position, footprint);
            if (!inside) continue;
        } else {
            double total = 0.0;
            for (const Rect& room : rooms) total += room.area();
            double pick = random.uniform(0.0, total);
            const Rect* chosen = &rooms.back();
            for (const Rect& room : rooms) {
                if (pick < room.area()) {
                    chosen = &room;
                    break;
                }
                pick -= room.area();
            }
            position = {random.uniform(chosen->min.x(), chosen->max.x()), random.uniform(chosen->min.y(), chosen->max.y())};
            yaw = random.uniform(-M_PI, M_PI);
            if (!chosen->contains(position, footprint)) continue;
        }
        if (robot.fixed_base || !options.reach) joints = sample_joints();  // reach starts drew theirs first
        if (!robot.fixed_base) {
            root = Eigen::Isometry3d::Identity();
            root.translation() = Eigen::Vector3d(position.x(), position.y(), w.resting_base_height);
            root.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        }
        w.place_objects_as_in_scene();
        w.set_robot_configuration(root, joints);
        w.canonicalize_caches();
        w.dynamics->performDiscreteCollisionDetection();
        const std::pair<int, int> collision = robot_collision();
        if (collision.first != 0) {
            ++rejected_by_pair[collision];
            continue;
        }

        w.step_physics(settle_steps);
        // Objects that have come to rest go to sleep now, as Bullet would put them after gDeactivationTime of
        // rest: they then cost nothing until something touches them. (Waiting for the timer instead is not
        // enough: a restore drops the contact caches, and the first steps without warm starting jostle resting
        // objects just above their thresholds, which resets the timer.)
        for (auto& object : w.objects) {
            if (object->getLinearVelocity().length() < object->getLinearSleepingThreshold() &&
                object->getAngularVelocity().length() < object->getAngularSleepingThreshold()) {
                object->setLinearVelocity(btVector3(0, 0, 0));
                object->setAngularVelocity(btVector3(0, 0, 0));
                object->forceActivationState(ISLAND_SLEEPING);
                object->setDeactivationTime(gDeactivationTime);
            }
        }
        w.time = start_time;  // exactly, not the settle's sum of steps
        w.canonicalize_caches();
        return;
    }
    fail(SCP_ERR_INVALID_ARGUMENT, sampling_failure(m, options, seed, rejected_by_pair));
}

}  // namespace scp
