// Drive profiles: reading a robot's drive description and applying a profile to its loaded description.
#include "model/drives.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "model/file_text.h"
#include "model/model.h"

namespace scp {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& path, const std::string& where, const std::string& what) {
    fail(SCP_ERR_PARSE, path + ": " + where + ": " + what);
}

const json& member(const json& object, const char* key, const std::string& path, const std::string& where) {
    if (!object.contains(key)) bad(path, where, std::string("missing \"") + key + "\"");
    return object.at(key);
}

double positive(const json& object, const char* key, const std::string& path, const std::string& where) {
    const json& value = member(object, key, path, where);
    if (!value.is_number() || !std::isfinite(value.get<double>()) || !(value.get<double>() > 0.0))
        bad(path, where + "." + key, "expected a positive number");
    return value.get<double>();
}

std::vector<std::string> strings(const json& section, const char* key, const std::string& path,
                                 const std::string& where) {
    std::vector<std::string> lines;
    if (!section.contains(key)) return lines;
    const json& list = section.at(key);
    if (!list.is_array()) bad(path, where + "." + key, "expected a list of strings");
    for (const json& line : list) {
        if (!line.is_string()) bad(path, where + "." + key, "expected a list of strings");
        lines.push_back(line.get<std::string>());
    }
    return lines;
}

int joint_index(const RobotDesc& robot, const std::string& name, const std::string& path, const std::string& where) {
    for (size_t j = 0; j < robot.joints.size(); ++j)
        if (robot.joints[j].name == name) {
            if (robot.joints[j].type == JointType::Fixed) bad(path, where, "joint '" + name + "' is fixed");
            return static_cast<int>(j);
        }
    bad(path, where, "'" + name + "' is not a movable joint of " + robot.source_path);
}

// paper: the simulator's masses (inertia scaled with them: the same shape, a uniform density) and velocity limits
// where they differ from the robot file.
void apply_variant(RobotDesc& robot, const json& section, const std::string& path, DriveSetup& setup) {
    if (section.contains("variant")) {
        if (!section.at("variant").is_string() || section.at("variant").get<std::string>().empty())
            bad(path, "paper.variant", "expected a non-empty name");
        setup.variant = section.at("variant").get<std::string>();
    }
    if (section.contains("links")) {
        if (!section.at("links").is_object()) bad(path, "paper.links", "expected an object of link names");
        for (const auto& [name, change] : section.at("links").items()) {
            const std::string where = "paper.links." + name;
            RobotLink* link = nullptr;
            for (RobotLink& candidate : robot.links)
                if (candidate.name == name) link = &candidate;
            if (!link) bad(path, where, "'" + name + "' is not a link of " + robot.source_path);
            const double mass = positive(change, "mass", path, where);
            if (!(link->mass > 0.0)) bad(path, where, "the robot file gives this link no mass to scale from");
            link->principal_inertia *= mass / link->mass;
            link->mass = mass;
        }
    }
    if (section.contains("joints")) {
        if (!section.at("joints").is_object()) bad(path, "paper.joints", "expected an object of joint names");
        for (const auto& [name, change] : section.at("joints").items()) {
            const std::string where = "paper.joints." + name;
            RobotJoint& joint = robot.joints[joint_index(robot, name, path, where)];
            joint.max_velocity = positive(change, "max_velocity", path, where);
        }
    }
}

void apply_real(RobotDesc& robot, const json& section, const std::string& path, DriveSetup& setup) {
    if (section.contains("base")) {
        const json& base = section.at("base");
        const std::string where = "real.base";
        const json& type = member(base, "type", path, where);
        if (!type.is_string() || type.get<std::string>() != "diff_drive")
            bad(path, where + ".type", "expected \"diff_drive\" (the one base controller modelled)");
        for (const char* key : {"left_joint", "right_joint"})
            if (!member(base, key, path, where).is_string()) bad(path, where + "." + key, "expected a joint name");
        DiffDriveBase& drive = setup.base;
        drive.left_joint = joint_index(robot, base.at("left_joint").get<std::string>(), path, where + ".left_joint");
        drive.right_joint = joint_index(robot, base.at("right_joint").get<std::string>(), path, where + ".right_joint");
        if (drive.left_joint == drive.right_joint) bad(path, where, "left_joint and right_joint are one joint");
        drive.wheel_radius = positive(base, "wheel_radius", path, where);
        drive.track = positive(base, "track", path, where);
        drive.max_linear_velocity = positive(base, "max_linear_velocity", path, where);
        drive.max_angular_velocity = positive(base, "max_angular_velocity", path, where);
        drive.max_linear_acceleration = positive(base, "max_linear_acceleration", path, where);
        drive.max_angular_acceleration = positive(base, "max_angular_acceleration", path, where);
        for (int joint : {drive.left_joint, drive.right_joint})
            if (robot.joints[joint].max_acceleration > 0.0)
                bad(path, where, "wheel joint '" + robot.joints[joint].name +
                                     "' has a <drive max_acceleration> of its own; the base's slew limits replace it");
    }
    if (section.contains("joints")) {
        if (!section.at("joints").is_object()) bad(path, "real.joints", "expected an object of joint names");
        for (const auto& [name, drive] : section.at("joints").items()) {
            const std::string where = "real.joints." + name;
            const int j = joint_index(robot, name, path, where);
            if (j == setup.base.left_joint || j == setup.base.right_joint)
                bad(path, where, "a wheel of the base is driven by real.base");
            const json& mode = member(drive, "mode", path, where);
            RobotJoint& joint = robot.joints[j];
            joint.max_velocity = positive(drive, "max_velocity", path, where);
            if (mode == "trajectory") {
                setup.modes[j] = DriveMode::Trajectory;
                joint.max_acceleration = positive(drive, "max_acceleration", path, where);
            } else if (mode == "velocity") {
                joint.max_acceleration =
                    drive.contains("max_acceleration") ? positive(drive, "max_acceleration", path, where) : 0.0;
            } else {
                bad(path, where + ".mode", "expected \"trajectory\" or \"velocity\"");
            }
        }
    }
}

}  // namespace

const char* drive_profile_name(scp_drive_profile profile) {
    switch (profile) {
        case SCP_DRIVES_URDF: return "urdf";
        case SCP_DRIVES_PAPER: return "paper";
        case SCP_DRIVES_REAL: return "real";
    }
    return "unknown";
}

std::string drive_description_path(const std::string& robot_path) {
    return std::filesystem::path(robot_path).replace_extension(".drives.json").string();
}

DriveSetup apply_drive_profile(RobotDesc& robot, scp_drive_profile profile, const std::string& robot_path,
                               scp_action_interface action_interface) {
    DriveSetup setup;
    setup.profile = profile;
    setup.modes.assign(robot.joints.size(), DriveMode::Velocity);
    if (profile == SCP_DRIVES_URDF) return setup;
    const std::string name = drive_profile_name(profile);
    const std::string path = drive_description_path(robot_path);
    const bool described = std::filesystem::is_regular_file(path);
    if (profile == SCP_DRIVES_REAL && !described)
        fail(SCP_ERR_INVALID_ARGUMENT, "drives 'real': " + robot_path + " has no description of its real "
                                       "controllers (" + path + ", docs/drives.md); this robot takes drives 'urdf' "
                                       "or 'paper'");
    if (profile == SCP_DRIVES_REAL && action_interface != SCP_ACTIONS_VELOCITY)
        fail(SCP_ERR_INVALID_ARGUMENT, "drives 'real' takes velocity actions only (the real base takes twists and the "
                                       "arm follows trajectories made from them); got position actions");
    json description;
    if (described) {
        setup.description_text = read_text_file(path, "drive description");
        try {
            description = json::parse(setup.description_text);
        } catch (const json::parse_error& error) {
            fail(SCP_ERR_PARSE, path + ": not valid JSON: " + error.what());
        }
        if (!description.is_object()) bad(path, "top level", "expected an object");
    }
    const bool has_section = described && description.contains(name);
    if (profile == SCP_DRIVES_REAL && !has_section)
        fail(SCP_ERR_INVALID_ARGUMENT, "drives 'real': " + path + " has no \"real\" section; this robot takes drives "
                                           "'urdf' or 'paper'");
    const json section = has_section ? description.at(name) : json::object();
    if (!section.is_object()) bad(path, name, "expected an object");
    for (const char* key : {"sources", "assumptions"})
        for (const std::string& line : strings(section, key, path, name))
            setup.notes.push_back(name + " " + std::string(key).substr(0, std::string(key).size() - 1) + ": " + line);
    if (profile == SCP_DRIVES_PAPER) {
        apply_variant(robot, section, path, setup);
        for (RobotJoint& joint : robot.joints) {
            if (joint.type == JointType::Fixed) continue;
            joint.max_effort = kPybulletDefaultForce;
            joint.max_acceleration = 0.0;  // no ramp: pybullet's motors jump to their targets
        }
    } else {
        apply_real(robot, section, path, setup);
    }
    return setup;
}

}  // namespace scp
