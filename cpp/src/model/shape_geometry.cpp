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

namespace {

// Inertia of a solid shape of this mass about its own centre, in its own frame.
Eigen::Matrix3d central_inertia(const Shape& shape, double mass, Eigen::Vector3d& centre) {
    centre = Eigen::Vector3d::Zero();
    Eigen::Vector3d size = shape.size;  // full extents of the box the inertia is taken of
    switch (shape.type) {
        case ShapeType::Box: break;
        case ShapeType::Sphere:
            return Eigen::Matrix3d::Identity() * (0.4 * mass * shape.radius * shape.radius);
        case ShapeType::Cylinder: {
            const double r2 = shape.radius * shape.radius, h2 = shape.length * shape.length;
            const double side = mass * (3.0 * r2 + h2) / 12.0;
            return Eigen::Vector3d(side, side, 0.5 * mass * r2).asDiagonal();
        }
        case ShapeType::Mesh: {
            Eigen::AlignedBox3d box;
            for (const Eigen::Vector3d& v : shape.mesh->vertices) box.extend(v);
            centre = box.center();
            size = box.sizes();
            break;
        }
    }
    const Eigen::Vector3d s2 = size.cwiseProduct(size);
    return Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal() * (mass / 12.0);
}

}  // namespace

Eigen::Matrix3d shapes_inertia(const std::vector<Shape>& shapes, double mass, const Eigen::Vector3d& point) {
    double volume = 0.0;
    for (const Shape& shape : shapes) volume += part_volume(shape);
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    if (!(volume > 0.0)) return inertia;
    for (const Shape& shape : shapes) {
        const double part_mass = mass * part_volume(shape) / volume;
        Eigen::Vector3d local_centre;
        const Eigen::Matrix3d local = central_inertia(shape, part_mass, local_centre);
        const Eigen::Matrix3d rotation = shape.origin.linear();
        // Rotated into the owner's frame, then moved to the point (parallel axes).
        const Eigen::Vector3d offset = shape.origin * local_centre - point;
        inertia += rotation * local * rotation.transpose() +
                   part_mass * (offset.squaredNorm() * Eigen::Matrix3d::Identity() - offset * offset.transpose());
    }
    return inertia;
}

}  // namespace scp
