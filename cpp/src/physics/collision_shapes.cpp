#include "physics/collision_shapes.h"

#include <algorithm>

#include "physics/bullet_eigen.h"

namespace scp {
namespace {

// A thin margin keeps small objects (books, cups) from being rounded off by Bullet's default 4 cm margin.
constexpr double kShapeMargin = 0.002;

}  // namespace

btCollisionShape* CollisionShapes::shape(const Shape& shape) {
    std::unique_ptr<btConvexInternalShape> result;
    double smallest = 0.0;
    switch (shape.type) {
        case ShapeType::Box:
            result = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(shape.size * 0.5)));
            smallest = 0.5 * shape.size.minCoeff();
            break;
        case ShapeType::Cylinder:
            result = std::make_unique<btCylinderShapeZ>(btVector3(shape.radius, shape.radius, 0.5 * shape.length));
            smallest = std::min(shape.radius, 0.5 * shape.length);
            break;
        case ShapeType::Sphere:
            return owned_.emplace_back(std::make_unique<btSphereShape>(shape.radius)).get();
        case ShapeType::Mesh: {
            auto hull = std::make_unique<btConvexHullShape>();
            Eigen::AlignedBox3d box;
            for (const Eigen::Vector3d& v : shape.mesh->vertices) {
                hull->addPoint(to_bt(v), false);
                box.extend(v);
            }
            hull->optimizeConvexHull();  // keeps only the hull's vertices: support queries scan them all
            hull->recalcLocalAabb();
            smallest = 0.5 * box.sizes().minCoeff();
            result = std::move(hull);
            break;
        }
    }
    result->setMargin(std::min(kShapeMargin, 0.25 * smallest));
    return owned_.emplace_back(std::move(result)).get();
}

btCompoundShape* CollisionShapes::compound(const std::vector<Shape>& parts, const Eigen::Isometry3d& frame_in_body) {
    auto compound = std::make_unique<btCompoundShape>(false, static_cast<int>(parts.size()));
    for (const Shape& part : parts) compound->addChildShape(to_bt(frame_in_body * part.origin), shape(part));
    auto* raw = compound.get();
    owned_.push_back(std::move(compound));
    return raw;
}

}  // namespace scp
