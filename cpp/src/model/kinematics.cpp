#include "model/kinematics.h"

#include <algorithm>

#include "common/error.h"
#include "model/model.h"
#include "model/shape_geometry.h"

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

int link_named(const RobotDesc& robot, const std::string& name, const std::string& what) {
    for (size_t i = 0; i < robot.links.size(); ++i)
        if (robot.links[i].name == name) return static_cast<int>(i);
    std::string links;
    for (const RobotLink& link : robot.links) links += (links.empty() ? "" : ", ") + link.name;
    fail(SCP_ERR_INVALID_ARGUMENT, what + " '" + name + "' is not a link of " + robot.source_path + " (links: " +
                                       links + ")");
}

int deepest_link(const RobotDesc& robot) {
    int best = robot.root_link, best_depth = 0;
    for (size_t link = 0; link < robot.links.size(); ++link) {
        int depth = 0;
        for (int l = static_cast<int>(link); robot.links[l].parent_joint >= 0;
             l = robot.joints[robot.links[l].parent_joint].parent_link)
            ++depth;
        if (depth > best_depth) {
            best = static_cast<int>(link);
            best_depth = depth;
        }
    }
    return best;
}

std::vector<int> links_below(const RobotDesc& robot, int link) {
    std::vector<bool> below(robot.links.size(), false);
    below[link] = true;
    for (int l : robot.topological_links) {  // parents first, so a parent is marked before its children
        const int j = robot.links[l].parent_joint;
        if (j >= 0 && below[robot.joints[j].parent_link]) below[l] = true;
    }
    std::vector<int> links;
    for (size_t l = 0; l < below.size(); ++l)
        if (below[l]) links.push_back(static_cast<int>(l));
    return links;
}

Eigen::AlignedBox3d link_collision_bounds(const RobotLink& link, const Eigen::Isometry3d& frame) {
    Eigen::AlignedBox3d bounds;
    for (const Shape& shape : link.collisions) bounds.extend(shape_bounds(frame, shape));
    return bounds;
}

double resting_base_height(const Model& model, const std::vector<Eigen::Isometry3d>& frames_at_origin) {
    const RobotDesc& robot = model.robot;
    double lowest = 0.0, floor_top = 0.0;
    bool any_link = false, any_floor = false;
    for (size_t link = 0; link < robot.links.size(); ++link) {
        if (robot.links[link].collisions.empty()) continue;
        const double low = link_collision_bounds(robot.links[link], frames_at_origin[link]).min().z();
        lowest = any_link ? std::min(lowest, low) : low;
        any_link = true;
    }
    for (const SceneElement& element : model.scene.elements) {
        if (element.category != SceneCategory::Floor) continue;
        for (const Shape& part : element.parts) {
            const double top = shape_bounds(element.pose, part).max().z();
            floor_top = any_floor ? std::max(floor_top, top) : top;
            any_floor = true;
        }
    }
    return floor_top - lowest;
}

}  // namespace scp
