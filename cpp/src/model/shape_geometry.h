// Geometry of one shape: its volume and its exact world bounds (Bullet's AABBs of rotated compounds are loose).
#pragma once

#include <Eigen/Geometry>

#include "model/model.h"

namespace scp {

double part_volume(const Shape& shape);
// Exact axis-aligned bounds of a shape whose owner sits at frame.
Eigen::AlignedBox3d shape_bounds(const Eigen::Isometry3d& frame, const Shape& shape);

}  // namespace scp
