// Robot link frames from the URDF alone (no simulation): for what a model needs to know about its robot's
// zero pose before any World exists.
#pragma once

#include <Eigen/Geometry>

#include <vector>

namespace scp {

struct RobotDesc;

// One position per robot joint: 0, clamped into the joint's limits (fixed joints 0).
std::vector<double> zero_joint_positions(const RobotDesc& robot);

// Every link's frame in the world, given the root link's frame and one position per robot joint.
std::vector<Eigen::Isometry3d> link_frames(const RobotDesc& robot, const Eigen::Isometry3d& root_frame,
                                           const std::vector<double>& joint_positions);

}  // namespace scp
