// Links on fixed joints ride on their nearest moving ancestor, as one rigid body: computed once per model.
#include "model/carried_links.h"

#include <Eigen/Eigenvalues>

#include <cmath>

#include "model/model.h"

namespace scp {

CarriedLinks combine_carried_links(const RobotDesc& robot) {
    CarriedLinks result;
    auto& carrier = result.carrier;
    auto& frame_in_carrier = result.frame_in_carrier;
    auto& carrier_inertial = result.carrier_inertial;
    auto& combined_mass = result.combined_mass;
    auto& combined_inertia = result.combined_inertia;
    carrier.assign(robot.links.size(), -1);
    frame_in_carrier.assign(robot.links.size(), Eigen::Isometry3d::Identity());
    for (int link : robot.topological_links) {  // parents first
        const int joint = robot.links[link].parent_joint;
        if (joint >= 0 && robot.joints[joint].type == JointType::Fixed) {
            const int parent = robot.joints[joint].parent_link;
            carrier[link] = carrier[parent];
            frame_in_carrier[link] = frame_in_carrier[parent] * robot.joints[joint].origin;
        } else {
            carrier[link] = link;
        }
    }
    // Mass, centre of mass and inertia of everything a carrier carries, in the carrier's link frame.
    carrier_inertial.assign(robot.links.size(), Eigen::Isometry3d::Identity());
    combined_mass.assign(robot.links.size(), 0.0);
    combined_inertia.assign(robot.links.size(), Eigen::Vector3d::Zero());
    for (size_t c = 0; c < robot.links.size(); ++c) {
        if (carrier[c] != static_cast<int>(c)) continue;
        double mass = 0.0;
        Eigen::Vector3d moment = Eigen::Vector3d::Zero();
        for (size_t l = 0; l < robot.links.size(); ++l) {
            if (carrier[l] != static_cast<int>(c)) continue;
            mass += robot.links[l].mass;
            moment += robot.links[l].mass * (frame_in_carrier[l] * robot.links[l].inertial_frame).translation();
        }
        const Eigen::Vector3d centre = mass > 0.0 ? Eigen::Vector3d(moment / mass) : Eigen::Vector3d::Zero();
        Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
        for (size_t l = 0; l < robot.links.size(); ++l) {
            if (carrier[l] != static_cast<int>(c)) continue;
            const Eigen::Isometry3d inertial = frame_in_carrier[l] * robot.links[l].inertial_frame;
            const Eigen::Matrix3d& axes = inertial.linear();
            const Eigen::Vector3d d = inertial.translation() - centre;
            inertia += axes * robot.links[l].principal_inertia.asDiagonal() * axes.transpose() +
                       robot.links[l].mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia);
        // Order and orient the principal axes as close to the link's own axes as possible: a nearly unrotated
        // centre-of-mass frame keeps Bullet's bounding boxes of the link's colliders tight.
        const Eigen::Matrix3d vectors = principal.eigenvectors();
        Eigen::Matrix3d axes = Eigen::Matrix3d::Zero();
        Eigen::Vector3d moments = Eigen::Vector3d::Zero();
        bool used[3] = {false, false, false};
        for (int axis = 0; axis < 3; ++axis) {
            int best = -1;
            for (int k = 0; k < 3; ++k)
                if (!used[k] && (best < 0 || std::fabs(vectors(axis, k)) > std::fabs(vectors(axis, best)))) best = k;
            used[best] = true;
            axes.col(axis) = vectors(axis, best) < 0.0 ? Eigen::Vector3d(-vectors.col(best)) : Eigen::Vector3d(vectors.col(best));
            moments[axis] = principal.eigenvalues()[best];
        }
        if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
        carrier_inertial[c].linear() = axes;
        carrier_inertial[c].translation() = centre;
        combined_mass[c] = mass;
        combined_inertia[c] = moments.cwiseMax(0.0);
    }
    return result;
}

}  // namespace scp
