// Geometry of one shape: its volume and its exact world bounds (Bullet's AABBs of rotated compounds are loose).
#pragma once

#include <Eigen/Geometry>

#include "model/model.h"

namespace scp {

double part_volume(const Shape& shape);
// Exact axis-aligned bounds of a shape whose owner sits at frame.
Eigen::AlignedBox3d shape_bounds(const Eigen::Isometry3d& frame, const Shape& shape);
// Inertia tensor (in the owner's frame, about point) of shapes filled with mass spread by volume. A mesh counts
// as its bounding box in its own frame, as Bullet's calculateLocalInertia does for convex hulls. Zero when the
// shapes have no volume.
Eigen::Matrix3d shapes_inertia(const std::vector<Shape>& shapes, double mass, const Eigen::Vector3d& point);

}  // namespace scp
