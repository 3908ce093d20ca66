#include "model/scene_randomizer.h"

#include <cmath>
#include <vector>

#include "common/random.h"
#include "model/shape_geometry.h"

namespace scp {
namespace {

constexpr double kSupportTolerance = 0.02;  // m between an object's bottom and its support's top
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
    std::vector<Eigen::AlignedBox3d> static_parts;
    std::vector<bool> on_floor;
    for (const SceneElement& element : scene.elements) {
        if (element.movable()) continue;
        for (const Shape& part : element.parts) {
            static_parts.push_back(shape_bounds(element.pose, part));
            on_floor.push_back(element.category == SceneCategory::Floor);
        }
    }
    std::vector<Eigen::AlignedBox3d> object_bounds(scene.elements.size());
    for (size_t e = 0; e < scene.elements.size(); ++e)
        if (scene.elements[e].movable()) object_bounds[e] = element_bounds(scene.elements[e], scene.elements[e].pose);

    Random random(seed);
    int moved = 0;
    for (size_t e = 0; e < scene.elements.size(); ++e) {
        SceneElement& element = scene.elements[e];
        if (!element.movable()) continue;
        const Eigen::AlignedBox3d bounds = object_bounds[e];
        const Eigen::Vector3d centre = bounds.center();
        int support = -1;
        for (size_t p = 0; p < static_parts.size(); ++p) {
            const Eigen::AlignedBox3d& part = static_parts[p];
            const bool under = centre.x() >= part.min().x() && centre.x() <= part.max().x() &&
                               centre.y() >= part.min().y() && centre.y() <= part.max().y();
            if (!under || std::fabs(part.max().z() - bounds.min().z()) > kSupportTolerance) continue;
            if (support < 0 || part.max().z() > static_parts[support].max().z()) support = static_cast<int>(p);
        }
        if (support < 0) continue;
        // The region to draw from: the support's top, or the object's room when it stands on the floor.
        Eigen::Vector2d low = static_parts[support].min().head<2>(), high = static_parts[support].max().head<2>();
        if (on_floor[support]) {
            for (const Room& room : scene.rooms) {
                if (centre.x() >= room.min.x() && centre.x() <= room.max.x() && centre.y() >= room.min.y() &&
                    centre.y() <= room.max.y()) {
                    low = low.cwiseMax(room.min);
                    high = high.cwiseMin(room.max);
                    break;
                }
            }
        }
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
            for (size_t p = 0; p < static_parts.size() && clear; ++p)
                clear = static_cast<int>(p) == support || !overlaps(placed, static_parts[p]);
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
