#include "model/supports.h"

#include <cmath>

#include "model/shape_geometry.h"

namespace scp {
namespace {

constexpr double kSupportTolerance = 0.02;  // m between an object's bottom and its support's top

}  // namespace

std::vector<StaticPart> static_parts(const SceneDesc& scene) {
    std::vector<StaticPart> parts;
    for (const SceneElement& element : scene.elements) {
        if (element.movable()) continue;
        for (const Shape& part : element.parts)
            parts.push_back({shape_bounds(element.pose, part), element.category == SceneCategory::Floor});
    }
    return parts;
}

std::optional<SupportTop> support_under(const SceneDesc& scene, const std::vector<StaticPart>& parts,
                                        const Eigen::AlignedBox3d& object_bounds) {
    const Eigen::Vector3d centre = object_bounds.center();
    int support = -1;
    for (size_t p = 0; p < parts.size(); ++p) {
        const Eigen::AlignedBox3d& part = parts[p].bounds;
        const bool under = centre.x() >= part.min().x() && centre.x() <= part.max().x() &&
                           centre.y() >= part.min().y() && centre.y() <= part.max().y();
        if (!under || std::fabs(part.max().z() - object_bounds.min().z()) > kSupportTolerance) continue;
        if (support < 0 || part.max().z() > parts[support].bounds.max().z()) support = static_cast<int>(p);
    }
    if (support < 0) return std::nullopt;
    SupportTop top;
    top.part = support;
    top.low = parts[support].bounds.min().head<2>();
    top.high = parts[support].bounds.max().head<2>();
    top.z = parts[support].bounds.max().z();
    if (parts[support].floor) {
        for (const Room& room : scene.rooms) {
            if (centre.x() >= room.min.x() && centre.x() <= room.max.x() && centre.y() >= room.min.y() &&
                centre.y() <= room.max.y()) {
                top.low = top.low.cwiseMax(room.min);
                top.high = top.high.cwiseMin(room.max);
                break;
            }
        }
    }
    return top;
}

}  // namespace scp
