#include "model/scene_randomizer.h"

#include <cmath>
#include <optional>
#include <vector>

#include "common/random.h"
#include "model/shape_geometry.h"
#include "model/supports.h"

namespace scp {
namespace {

constexpr double kClearance = 0.002;        // m: boxes may touch by this much without counting as overlap
constexpr int kDraws = 200;

Eigen::AlignedBox3d element_bounds(const SceneElement& element, const Eigen::Isometry3d& pose) {
    Eigen::AlignedBox3d bounds;
    for (const Shape& part : element.parts) bounds.extend(shape_bounds(pose, part));
    return bounds;
}

bool overlaps(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
    for (int i = 0; i < 3; ++i)
        if (a.min()[i] >= b.max()[i] - kClearance || b.min()[i] >= a.max()[i] - kClearance) return false;
    return true;
}

}  // namespace

int randomize_objects(SceneDesc& scene, uint64_t seed) {
    const std::vector<StaticPart> parts = static_parts(scene);
    std::vector<Eigen::AlignedBox3d> object_bounds(scene.elements.size());
    for (size_t e = 0; e < scene.elements.size(); ++e)
        if (scene.elements[e].movable()) object_bounds[e] = element_bounds(scene.elements[e], scene.elements[e].pose);

    Random random(seed);
    int moved = 0;
    for (size_t e = 0; e < scene.elements.size(); ++e) {
        SceneElement& element = scene.elements[e];
        if (!element.movable()) continue;
        const Eigen::AlignedBox3d bounds = object_bounds[e];
        const std::optional<SupportTop> top = support_under(scene, parts, bounds);
        if (!top) continue;
        const int support = top->part;
        // The region to draw from: the support's top, or the object's room when it stands on the floor.
        Eigen::Vector2d low = top->low, high = top->high;
        // Offset of the pose origin from the bounds centre, and the footprint radius around the origin.
        const Eigen::Vector2d origin = element.pose.translation().head<2>();
        double radius = 0.0;
        for (double x : {bounds.min().x(), bounds.max().x()})
            for (double y : {bounds.min().y(), bounds.max().y()})
                radius = std::max(radius, (Eigen::Vector2d(x, y) - origin).norm());
        low += Eigen::Vector2d::Constant(radius);
        high -= Eigen::Vector2d::Constant(radius);
        if (low.x() > high.x() || low.y() > high.y()) continue;  // the support is smaller than the object

        for (int draw = 0; draw < kDraws; ++draw) {
            Eigen::Isometry3d pose = element.pose;
            const double yaw = random.uniform(-M_PI, M_PI);
            pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * element.pose.linear();
            pose.translation().head<2>() = Eigen::Vector2d(random.uniform(low.x(), high.x()), random.uniform(low.y(), high.y()));
            const Eigen::AlignedBox3d placed = element_bounds(element, pose);
            bool clear = true;
            for (size_t p = 0; p < parts.size() && clear; ++p)
                clear = static_cast<int>(p) == support || !overlaps(placed, parts[p].bounds);
            for (size_t other = 0; other < scene.elements.size() && clear; ++other)
                clear = other == e || !scene.elements[other].movable() || !overlaps(placed, object_bounds[other]);
            if (!clear) continue;
            element.pose = pose;
            object_bounds[e] = placed;
            ++moved;
            break;
        }
    }
    return moved;
}

}  // namespace scp
