// Conversions between Eigen's and Bullet's vectors and rigid transforms (both double precision here).
#pragma once

#include <Eigen/Geometry>
#include <LinearMath/btTransform.h>

namespace scp {

inline btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline btTransform to_bt(const Eigen::Isometry3d& pose) {
    const Eigen::Matrix3d& r = pose.linear();
    const btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
    return btTransform(basis, to_bt(Eigen::Vector3d(pose.translation())));
}

inline Eigen::Isometry3d to_eigen(const btTransform& pose) {
    Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
    const btMatrix3x3& b = pose.getBasis();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) result.linear()(i, j) = b[i][j];
    result.translation() = to_eigen(pose.getOrigin());
    return result;
}

}  // namespace scp
