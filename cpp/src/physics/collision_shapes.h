// Bullet collision shapes for the model's shapes (boxes, cylinders, spheres, convex hulls of meshes), with the
// engine's thin margins: one factory for the World and for the model's zero-pose collision checks, so both see
// the same geometry.
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "model/model.h"

namespace scp {

class CollisionShapes {
public:
    btCollisionShape* shape(const Shape& shape);
    // The parts as one compound, each at frame_in_body * part.origin.
    btCompoundShape* compound(const std::vector<Shape>& parts, const Eigen::Isometry3d& frame_in_body);

private:
    std::vector<std::unique_ptr<btCollisionShape>> owned_;  // every shape, compound children included
};

}  // namespace scp
