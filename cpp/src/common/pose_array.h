// A pose as the flat array the C ABI uses everywhere: x, y, z, qx, qy, qz, qw.
#pragma once

#include <Eigen/Geometry>

namespace scp {

inline void write_pose(const Eigen::Isometry3d& pose, double* out) {
    const Eigen::Quaterniond rotation(pose.linear());
    out[0] = pose.translation().x();
    out[1] = pose.translation().y();
    out[2] = pose.translation().z();
    out[3] = rotation.x();
    out[4] = rotation.y();
    out[5] = rotation.z();
    out[6] = rotation.w();
}

}  // namespace scp
