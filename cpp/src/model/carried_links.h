// The robot as the multibody sees it: every link on a fixed joint rides on its nearest moving ancestor (its
// carrier), and each carrier's mass, centre of mass and inertia combine everything it carries. Pure geometry
// of the URDF, computed once when the model is built and shared by every World.
#pragma once

#include <Eigen/Geometry>

#include <vector>

namespace scp {

struct RobotDesc;

struct CarriedLinks {
    std::vector<int> carrier;                         // robot link -> the link whose multibody link carries it
    std::vector<Eigen::Isometry3d> frame_in_carrier;  // robot link frame in its carrier's link frame
    std::vector<Eigen::Isometry3d> carrier_inertial;  // carrier link -> combined principal inertial frame in it
    std::vector<double> combined_mass;                // carrier link -> mass of all it carries
    std::vector<Eigen::Vector3d> combined_inertia;    // carrier link -> principal moments of all it carries
};

CarriedLinks combine_carried_links(const RobotDesc& robot);

}  // namespace scp
