// The robot's grip point: where a task measures "the gripper" (the centre between the fingers), a point fixed in
// one link's frame. Given in the model options, else by the robot's grip description "<robot file stem>.grip.json"
// beside it, else the origin of the deepest link (the end of the longest kinematic chain).
#pragma once

#include <Eigen/Geometry>

#include <string>

namespace scp {

struct Model;
struct RobotDesc;

struct GripPoint {
    int link = -1;                                    // robot link index
    Eigen::Vector3d offset = Eigen::Vector3d::Zero(); // in the link's frame, m
    std::string source;                               // where it came from, one line (reported in env specs)
};

// Where a robot file's grip description is: its path with the extension replaced by ".grip.json".
std::string grip_description_path(const std::string& robot_path);

// link_name "" takes the description or, without one, the deepest link's origin; otherwise link_name at offset.
GripPoint resolve_grip_point(const RobotDesc& robot, const std::string& robot_path, const std::string& link_name,
                             const Eigen::Vector3d& offset);

// The grip point in the root link's frame with the DOFs at dof_positions (one per model DOF; other joints at
// their zero positions): forward kinematics of the robot file, no simulation.
Eigen::Vector3d grip_point_in_root(const Model& model, const double* dof_positions);

}  // namespace scp
