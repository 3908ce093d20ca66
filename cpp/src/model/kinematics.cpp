#include "model/kinematics.h"

#include <algorithm>

#include "model/model.h"

namespace scp {

std::vector<double> zero_joint_positions(const RobotDesc& robot) {
    std::vector<double> positions(robot.joints.size(), 0.0);
    for (size_t j = 0; j < positions.size(); ++j) {
        const RobotJoint& joint = robot.joints[j];
        if (joint.has_limits) positions[j] = std::clamp(0.0, joint.lower, joint.upper);
    }
    return positions;
}

std::vector<Eigen::Isometry3d> link_frames(const RobotDesc& robot, const Eigen::Isometry3d& root_frame,
                                           const std::vector<double>& joint_positions) {
    std::vector<Eigen::Isometry3d> frames(robot.links.size(), Eigen::Isometry3d::Identity());
    frames[robot.root_link] = root_frame;
    for (int link : robot.topological_links) {  // parents first
        const int j = robot.links[link].parent_joint;
        if (j < 0) continue;
        const RobotJoint& joint = robot.joints[j];
        Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
        if (joint.type == JointType::Revolute || joint.type == JointType::Continuous)
            motion.linear() = Eigen::AngleAxisd(joint_positions[j], joint.axis).toRotationMatrix();
        else if (joint.type == JointType::Prismatic)
            motion.translation() = joint_positions[j] * joint.axis;
        frames[link] = frames[joint.parent_link] * joint.origin * motion;
    }
    return frames;
}

}  // namespace scp
