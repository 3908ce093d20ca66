#include "model/grip_point.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

#include "common/error.h"
#include "model/file_text.h"
#include "model/kinematics.h"
#include "model/model.h"

namespace scp {
namespace {

using json = nlohmann::json;

GripPoint read_description(const RobotDesc& robot, const std::string& path) {
    const std::string text = read_text_file(path, "grip description");
    json description;
    try {
        description = json::parse(text);
    } catch (const json::parse_error& error) {
        fail(SCP_ERR_PARSE, path + ": not valid JSON: " + error.what());
    }
    auto bad = [&](const std::string& what) { fail(SCP_ERR_PARSE, path + ": " + what); };
    if (!description.is_object()) bad("expected an object at the top level");
    if (!description.contains("link") || !description.at("link").is_string())
        bad("\"link\": expected the name of a robot link");
    GripPoint grip;
    grip.link = link_named(robot, description.at("link").get<std::string>(), path + ": grip link");
    if (description.contains("offset_m")) {
        const json& offset = description.at("offset_m");
        if (!offset.is_array() || offset.size() != 3) bad("\"offset_m\": expected [x, y, z] in the link's frame");
        for (int a = 0; a < 3; ++a) {
            if (!offset[a].is_number()) bad("\"offset_m\": expected numbers");
            grip.offset[a] = offset[a].get<double>();
        }
    }
    if (description.contains("source")) {
        if (!description.at("source").is_string()) bad("\"source\": expected a string");
        grip.source = description.at("source").get<std::string>();
    }
    grip.source = std::filesystem::path(path).filename().string() + (grip.source.empty() ? "" : ": " + grip.source);
    return grip;
}

}  // namespace

std::string grip_description_path(const std::string& robot_path) {
    return std::filesystem::path(robot_path).replace_extension(".grip.json").string();
}

GripPoint resolve_grip_point(const RobotDesc& robot, const std::string& robot_path, const std::string& link_name,
                             const Eigen::Vector3d& offset) {
    if (!link_name.empty()) {
        GripPoint grip;
        grip.link = link_named(robot, link_name, "grip_link: grip link");
        grip.offset = offset;
        grip.source = "model options";
        return grip;
    }
    const std::string path = grip_description_path(robot_path);
    if (std::filesystem::is_regular_file(path)) return read_description(robot, path);
    GripPoint grip;
    grip.link = deepest_link(robot);
    grip.source = "the origin of the deepest link (no " + std::filesystem::path(path).filename().string() + ")";
    return grip;
}

Eigen::Vector3d grip_point_in_root(const Model& model, const double* dof_positions) {
    std::vector<double> joints = zero_joint_positions(model.robot);
    for (size_t d = 0; d < model.dof_joints.size(); ++d) joints[model.dof_joints[d]] = dof_positions[d];
    const std::vector<Eigen::Isometry3d> frames =
        link_frames(model.robot, Eigen::Isometry3d::Identity(), joints);
    return frames[model.grip.link] * model.grip.offset;
}

}  // namespace scp
