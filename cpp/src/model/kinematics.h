// Robot link frames from the URDF alone (no simulation): for what a model needs to know about its robot's
// zero pose before any World exists.
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace scp {

struct Model;
struct RobotDesc;
struct RobotLink;

// One position per robot joint: 0, clamped into the joint's limits (fixed joints 0).
std::vector<double> zero_joint_positions(const RobotDesc& robot);

// Bounds of a link's collision shapes, the link at frame.
Eigen::AlignedBox3d link_collision_bounds(const RobotLink& link, const Eigen::Isometry3d& frame);

// Root height that puts the robot's lowest collision point on the top of the model's floor, given every link's
// frame with the root at the origin (whoever computed them: the URDF alone or a simulated multibody).
double resting_base_height(const Model& model, const std::vector<Eigen::Isometry3d>& frames_at_origin);

// Every link's frame in the world, given the root link's frame and one position per robot joint.
std::vector<Eigen::Isometry3d> link_frames(const RobotDesc& robot, const Eigen::Isometry3d& root_frame,
                                           const std::vector<double>& joint_positions);

// The index of the link named name; refused naming what it was asked for (e.g. "camera link") and every link.
int link_named(const RobotDesc& robot, const std::string& name, const std::string& what);

// The link at the end of the longest kinematic chain (the gripper of an arm), first in URDF order on a tie.
int deepest_link(const RobotDesc& robot);

// The link and every link below it in the URDF tree, in URDF order: what moves when the joint above it moves.
std::vector<int> links_below(const RobotDesc& robot, int link);

}  // namespace scp
