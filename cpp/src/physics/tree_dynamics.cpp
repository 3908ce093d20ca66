#include "physics/tree_dynamics.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <Eigen/Geometry>

#include "physics/bullet_eigen.h"

namespace scp {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}

// Motion-vector cross product (V x m): how a motion vector fixed in a body moving at V changes.
Vector6d cross_motion(const Vector6d& velocity, const Vector6d& motion) {
    Vector6d out;
    const Eigen::Vector3d w = velocity.head<3>(), v = velocity.tail<3>();
    out.head<3>() = w.cross(motion.head<3>());
    out.tail<3>() = w.cross(motion.tail<3>()) + v.cross(motion.head<3>());
    return out;
}

// Force-vector cross product (V x* F).
Vector6d cross_force(const Vector6d& velocity, const Vector6d& force) {
    Vector6d out;
    const Eigen::Vector3d w = velocity.head<3>(), v = velocity.tail<3>();
    out.head<3>() = w.cross(force.head<3>()) + v.cross(force.tail<3>());
    out.tail<3>() = w.cross(force.tail<3>());
    return out;
}

// Spatial inertia about the world origin of a body of mass m, centre of mass c and rotational inertia I_c.
Matrix6d spatial_inertia(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia_at_com) {
    const Eigen::Matrix3d c = skew(com);
    Matrix6d out;
    out.topLeftCorner<3, 3>() = inertia_at_com - mass * c * c;
    out.topRightCorner<3, 3>() = mass * c;
    out.bottomLeftCorner<3, 3>() = -mass * c;
    out.bottomRightCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
    return out;
}

Eigen::Quaterniond to_eigen_quaternion(const btQuaternion& q) { return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()); }

}  // namespace

TreeDynamics::TreeDynamics(const btMultiBody& body) {
    links_ = body.getNumLinks();
    base_dofs_ = body.hasFixedBase() ? 0 : 6;
    parent_.resize(links_);
    link_dof_.resize(links_);
    local_axis_.resize(links_);
    mass_of_.resize(links_ + 1);
    local_inertia_.resize(links_ + 1);
    mass_of_[0] = body.getBaseMass();
    local_inertia_[0] = to_eigen(body.getBaseInertia());
    int joint_dofs = 0;
    for (int k = 0; k < links_; ++k) {
        const btMultibodyLink& link = body.getLink(k);
        parent_[k] = link.m_parent;
        link_dof_[k] = link.m_dofOffset;
        joint_dofs += link.m_dofCount;
        mass_of_[k + 1] = link.m_mass;
        local_inertia_[k + 1] = to_eigen(link.m_inertiaLocal);
        local_axis_[k] << to_eigen(link.m_axes[0].m_topVec), to_eigen(link.m_axes[0].m_bottomVec);
    }
    dofs_ = base_dofs_ + joint_dofs;
    linear_damping_ = body.getLinearDamping();
    angular_damping_ = body.getAngularDamping();
    world_to_local_.resize(links_ + 1);
    rotation_.resize(links_ + 1);
    com_.resize(links_ + 1);
    inertia_.resize(links_ + 1);
    axis_.resize(links_ + 1);
    composite_.resize(links_ + 1);
    spatial_velocity_.resize(links_ + 1);
    bias_acceleration_.resize(links_ + 1);
    bias_force_.resize(links_ + 1);
    mass_.setZero(dofs_, dofs_);
    bias_.setZero(dofs_);
    velocity_.setZero(dofs_);
}

Vector6d TreeDynamics::base_force_to_generalized(const Vector6d& force) const {
    // Base velocity (omega, v_com) moves the origin's point at v_com + c0 x omega: the generalized force of a
    // spatial force (n_O, F) is the torque about the centre of mass and the force.
    Vector6d out;
    out.head<3>() = force.head<3>() - com_[0].cross(force.tail<3>());
    out.tail<3>() = force.tail<3>();
    return out;
}

void TreeDynamics::update(const btMultiBody& body, const Eigen::Vector3d& gravity) {
    // Positions, as btMultiBody::forwardKinematics composes them.
    std::vector<Eigen::Quaterniond>& world_to_local = world_to_local_;
    world_to_local[0] = to_eigen_quaternion(body.getWorldToBaseRot());
    com_[0] = to_eigen(body.getBasePos());
    for (int k = 0; k < links_; ++k) {
        world_to_local[k + 1] = to_eigen_quaternion(body.getParentToLocalRot(k)) * world_to_local[parent_[k] + 1];
        com_[k + 1] = com_[parent_[k] + 1] + world_to_local[k + 1].conjugate() * to_eigen(body.getRVector(k));
    }
    for (int b = 0; b <= links_; ++b) {
        rotation_[b] = world_to_local[b].conjugate().toRotationMatrix();
        const Eigen::Matrix3d inertia_at_com =
            rotation_[b] * local_inertia_[b].asDiagonal() * rotation_[b].transpose();
        inertia_[b] = spatial_inertia(mass_of_[b], com_[b], inertia_at_com);
    }
    for (int k = 0; k < links_; ++k) {
        const Eigen::Vector3d w = rotation_[k + 1] * local_axis_[k].head<3>();
        const Eigen::Vector3d v_com = rotation_[k + 1] * local_axis_[k].tail<3>();
        axis_[k + 1] << w, v_com + com_[k + 1].cross(w);
    }

    // Velocities.
    if (base_dofs_) {
        velocity_.head<3>() = to_eigen(body.getBaseOmega());
        velocity_.segment<3>(3) = to_eigen(body.getBaseVel());
    }
    for (int k = 0; k < links_; ++k) velocity_[dof_of_link(k)] = body.getJointVel(k);

    // Recursive Newton-Euler with zero generalized acceleration: gravity as an upward acceleration of the base.
    const Eigen::Vector3d omega0 = base_dofs_ ? Eigen::Vector3d(velocity_.head<3>()) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d v0 = base_dofs_ ? Eigen::Vector3d(velocity_.segment<3>(3)) : Eigen::Vector3d::Zero();
    spatial_velocity_[0] << omega0, v0 + com_[0].cross(omega0);
    bias_acceleration_[0] << Eigen::Vector3d::Zero(), v0.cross(omega0) - gravity;
    for (int k = 0; k < links_; ++k) {
        const Vector6d joint_motion = axis_[k + 1] * velocity_[dof_of_link(k)];
        spatial_velocity_[k + 1] = spatial_velocity_[parent_[k] + 1] + joint_motion;
        bias_acceleration_[k + 1] =
            bias_acceleration_[parent_[k] + 1] + cross_motion(spatial_velocity_[k + 1], joint_motion);
    }
    for (int b = 0; b <= links_; ++b) {
        const Vector6d& velocity = spatial_velocity_[b];
        Vector6d force = inertia_[b] * bias_acceleration_[b] + cross_force(velocity, inertia_[b] * velocity);
        // Bullet's multibody damping (btMultiBody's linear and angular damping, 0.04 by default): a drag on each
        // body's centre-of-mass velocity and angular velocity, linear plus quadratic in their magnitude.
        const Eigen::Vector3d omega = velocity.head<3>();
        const Eigen::Vector3d v_com = velocity.tail<3>() + omega.cross(com_[b]);
        const Eigen::Vector3d drag = mass_of_[b] * v_com * linear_damping_ * (1.0 + v_com.norm());
        const Eigen::Vector3d local_omega = rotation_[b].transpose() * omega;
        const Eigen::Vector3d angular_drag = rotation_[b] * (local_inertia_[b].cwiseProduct(local_omega)) *
                                             angular_damping_ * (1.0 + omega.norm());
        force.head<3>() += angular_drag + com_[b].cross(drag);
        force.tail<3>() += drag;
        bias_force_[b] = force;
    }
    for (int k = links_ - 1; k >= 0; --k) bias_force_[parent_[k] + 1] += bias_force_[k + 1];
    for (int k = 0; k < links_; ++k) bias_[dof_of_link(k)] = axis_[k + 1].dot(bias_force_[k + 1]);
    if (base_dofs_) bias_.head<6>() = base_force_to_generalized(bias_force_[0]);

    // Composite-rigid-body algorithm.
    for (int b = 0; b <= links_; ++b) composite_[b] = inertia_[b];
    for (int k = links_ - 1; k >= 0; --k) composite_[parent_[k] + 1] += composite_[k + 1];
    mass_.setZero();
    for (int k = 0; k < links_; ++k) {
        const Vector6d force = composite_[k + 1] * axis_[k + 1];
        const int i = dof_of_link(k);
        mass_(i, i) = axis_[k + 1].dot(force);
        for (int j = parent_[k]; j >= 0; j = parent_[j]) {
            const int column = dof_of_link(j);
            mass_(column, i) = mass_(i, column) = axis_[j + 1].dot(force);
        }
        if (base_dofs_) {
            const Vector6d base = base_force_to_generalized(force);
            mass_.block<6, 1>(0, i) = base;
            mass_.block<1, 6>(i, 0) = base.transpose();
        }
    }
    if (base_dofs_) {
        // S_base^T I_c S_base, with S_base = [[1, 0], [c0 x, 1]] (columns omega, v_com).
        Matrix6d motion = Matrix6d::Identity();
        motion.bottomLeftCorner<3, 3>() = skew(com_[0]);
        mass_.topLeftCorner<6, 6>() = motion.transpose() * composite_[0] * motion;
    }
}

void TreeDynamics::add_point_force(int link, const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                   double scale, double* row) const {
    Vector6d force;
    force << point.cross(direction) * scale, direction * scale;
    for (int k = link; k >= 0; k = parent_[k]) row[dof_of_link(k)] += axis_[k + 1].dot(force);
    if (base_dofs_) {
        const Vector6d base = base_force_to_generalized(force);
        for (int i = 0; i < 6; ++i) row[i] += base[i];
    }
}

Eigen::Vector3d TreeDynamics::point_velocity(int link, const Eigen::Vector3d& point, const Eigen::VectorXd& v) const {
    Vector6d spatial = Vector6d::Zero();
    for (int k = link; k >= 0; k = parent_[k]) spatial += axis_[k + 1] * v[dof_of_link(k)];
    if (base_dofs_) {
        const Eigen::Vector3d omega = v.head<3>();
        spatial.head<3>() += omega;
        spatial.tail<3>() += Eigen::Vector3d(v.segment<3>(3)) + com_[0].cross(omega);
    }
    return spatial.tail<3>() + spatial.head<3>().cross(point);
}

}  // namespace scp
