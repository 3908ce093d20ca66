// A robot's Bullet multibody in generalized coordinates: the floating base's angular and linear velocity (world
// frame, the linear one at the base's centre of mass, as btMultiBody keeps them) followed by one velocity per
// joint. Bullet's multibody stays the source of the kinematic tree (parents, axes, masses, inertias, offsets)
// and of the positions; this class forms, in world-frame spatial algebra (angular part first, about the world
// origin):
// - the joint-space mass matrix by the composite-rigid-body algorithm;
// - the bias forces (Coriolis, centrifugal, gravity and Bullet's multibody damping) by recursive Newton-Euler;
// - Jacobian rows of forces on links, for constraint rows in these coordinates.
// It models what btMultiBody's articulated-body pass integrates, so both give the same accelerations.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

class btMultiBody;

namespace scp {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

class TreeDynamics {
public:
    explicit TreeDynamics(const btMultiBody& body);

    int dofs() const { return dofs_; }
    int base_dofs() const { return base_dofs_; }  // 6 for a floating base, 0 for a fixed one
    // Index of a joint's velocity in the generalized vector (multibody link index).
    int dof_of_link(int link) const { return base_dofs_ + link_dof_[link]; }

    // Reads positions and velocities from the multibody and forms the mass matrix and bias forces for them.
    void update(const btMultiBody& body, const Eigen::Vector3d& gravity);

    const Eigen::MatrixXd& mass_matrix() const { return mass_; }
    // C(q, v) v + g(q) + damping(v): the generalized force the drives and contacts must add to for zero
    // acceleration.
    const Eigen::VectorXd& bias() const { return bias_; }
    const Eigen::VectorXd& velocity() const { return velocity_; }

    // Adds the generalized force of a world-frame force along `direction` at world point `point` on a link
    // (multibody link index, -1 the base), times `scale`, to `row` (length dofs()).
    void add_point_force(int link, const Eigen::Vector3d& point, const Eigen::Vector3d& direction, double scale,
                         double* row) const;
    // The velocity of a world point riding on a link, for generalized velocity `v`.
    Eigen::Vector3d point_velocity(int link, const Eigen::Vector3d& point, const Eigen::VectorXd& v) const;

    // World centre of mass of a link (-1: the base) at the last update.
    const Eigen::Vector3d& com(int link) const { return com_[link + 1]; }

private:
    int links_ = 0;
    int dofs_ = 0;
    int base_dofs_ = 0;
    std::vector<int> parent_;    // per link: parent link, -1 the base
    std::vector<int> link_dof_;  // per link: its joint's index among the joint velocities
    std::vector<double> mass_of_;                    // per body (0: base)
    std::vector<Eigen::Vector3d> local_inertia_;     // per body: principal moments in its COM frame
    std::vector<Vector6d> local_axis_;               // per link: Bullet's motion axis (angular; COM linear), local
    double linear_damping_ = 0.0;
    double angular_damping_ = 0.0;

    // Per body (0: base, k + 1: link k), at the last update.
    std::vector<Eigen::Quaterniond> world_to_local_;
    std::vector<Eigen::Matrix3d> rotation_;  // body COM frame -> world
    std::vector<Eigen::Vector3d> com_;
    std::vector<Matrix6d> inertia_;         // spatial inertia about the world origin
    std::vector<Vector6d> axis_;            // per body k + 1: joint motion subspace about the world origin
    std::vector<Matrix6d> composite_;
    std::vector<Vector6d> spatial_velocity_;
    std::vector<Vector6d> bias_acceleration_;
    std::vector<Vector6d> bias_force_;
    Eigen::MatrixXd mass_;
    Eigen::VectorXd bias_;
    Eigen::VectorXd velocity_;

    // The base's 6 x 6 motion subspace: (omega, v_com) -> spatial velocity about the origin.
    Vector6d base_force_to_generalized(const Vector6d& force) const;
};

}  // namespace scp
