#include "model/shape_geometry.h"

#include <cmath>

namespace scp {

double part_volume(const Shape& shape) {
    switch (shape.type) {
        case ShapeType::Box: return shape.size.prod();
        case ShapeType::Cylinder: return M_PI * shape.radius * shape.radius * shape.length;
        case ShapeType::Sphere: return 4.0 / 3.0 * M_PI * std::pow(shape.radius, 3);
        case ShapeType::Mesh: {
            // Divergence theorem over the triangles; an open or inside-out mesh falls back to its bounding box.
            double volume = 0.0;
            for (const auto& t : shape.mesh->triangles)
                volume += shape.mesh->vertices[t[0]].dot(shape.mesh->vertices[t[1]].cross(shape.mesh->vertices[t[2]]));
            volume /= 6.0;
            if (volume > 0.0) return volume;
            Eigen::AlignedBox3d box;
            for (const Eigen::Vector3d& v : shape.mesh->vertices) box.extend(v);
            return box.volume();
        }
    }
    return 0.0;
}

Eigen::AlignedBox3d shape_bounds(const Eigen::Isometry3d& frame, const Shape& shape) {
    const Eigen::Isometry3d pose = frame * shape.origin;
    const Eigen::Vector3d centre = pose.translation();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    switch (shape.type) {
        case ShapeType::Box:
            half = pose.linear().cwiseAbs() * (0.5 * shape.size);
            break;
        case ShapeType::Cylinder: {
            const Eigen::Vector3d axis = pose.linear().col(2);
            for (int i = 0; i < 3; ++i)
                half[i] = 0.5 * shape.length * std::fabs(axis[i]) +
                          shape.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
            break;
        }
        case ShapeType::Sphere:
            half = Eigen::Vector3d::Constant(shape.radius);
            break;
        case ShapeType::Mesh: {
            Eigen::AlignedBox3d bounds;
            for (const Eigen::Vector3d& v : shape.mesh->vertices) bounds.extend(pose * v);
            return bounds;
        }
    }
    return Eigen::AlignedBox3d(centre - half, centre + half);
}

}  // namespace scp
