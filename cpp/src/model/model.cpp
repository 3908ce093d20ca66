// Assembles robot + scene + options into a Model: DOF selection, body table, camera, fingerprint.
#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.h"
#include "common/fnv.h"
#include "model/file_text.h"
#include "model/kinematics.h"
#include "model/model.h"
#include "model/robot_loaders.h"
#include "model/scene_loader.h"
#include "model/scene_randomizer.h"

namespace scp {
namespace {

// Drops the elements a control leaves out. Objects are placed (and randomised) first, so the elements that stay
// are exactly where the full scene has them.
void keep_scene_content(SceneDesc& scene, scp_scene_content content) {
    if (content == SCP_SCENE_ALL) return;
    auto dropped = [content](const SceneElement& element) {
        return content == SCP_SCENE_STATIC ? element.movable() : element.category != SceneCategory::Floor;
    };
    scene.elements.erase(std::remove_if(scene.elements.begin(), scene.elements.end(), dropped), scene.elements.end());
}

std::string joint_list(const RobotDesc& robot) {
    std::string list;
    for (const RobotJoint& joint : robot.joints)
        if (joint.type != JointType::Fixed) list += (list.empty() ? "" : ", ") + joint.name;
    return list;
}

// Why a movable joint cannot be a DOF (actions scale its velocity limit and its effort limit drives it), or "".
// Such joints are still simulated: held by their motor within that effort, locked where lower == upper.
std::string undrivable_reason(const RobotJoint& joint) {
    if (joint.has_limits && joint.lower == joint.upper)
        return "its <limit> has lower == upper, which locks it (as pybullet reads it)";
    if (!(joint.max_velocity > 0.0)) return "its <limit velocity> is 0 (actions are scaled by it)";
    if (!(joint.max_effort > 0.0)) return "its <limit effort> is 0 (its motor could not move it)";
    return "";
}

// Without a scene file: a 20 m x 20 m floor whose top is at z = 0.
SceneDesc bare_floor_scene() {
    SceneDesc scene;
    scene.name = "bare floor";
    SceneElement floor;
    floor.name = "floor";
    floor.category = SceneCategory::Floor;
    Shape slab;
    slab.type = ShapeType::Box;
    slab.size = Eigen::Vector3d(20.0, 20.0, 0.1);
    slab.origin.translation() = Eigen::Vector3d(0.0, 0.0, -0.05);
    slab.colour = {0.55f, 0.55f, 0.5f};
    floor.parts.push_back(slab);
    scene.elements.push_back(floor);
    return scene;
}

}  // namespace

Model load_model(const ModelOptions& options) {
    check_model_options(options);
    if (ModelOptions::text(options.grip_link).empty() &&
        std::any_of(std::begin(options.grip_offset), std::end(options.grip_offset), [](double v) { return v != 0.0; }))
        fail(SCP_ERR_INVALID_ARGUMENT, "options.grip_offset: given without grip_link (the link it is measured in)");
    const std::string robot_path = ModelOptions::text(options.robot_path);
    const std::string scene_path = ModelOptions::text(options.scene_path);
    Model model;
    model.options = options;
    // Sequential impulse keeps rigid normals (as before the option existed); the direct solver needs a little
    // compliance where contacts are redundant (its pivoting fails on a quarter of the island solves without).
    if (options.contact_stiffness == SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT)
        model.options.contact_stiffness = options.solver == SCP_SOLVER_DIRECT ? 4.8e10 : SCP_STIFFNESS_RIGID;
    const RobotLoader& loader = robot_loader_for(robot_path);
    model.robot = loader.load(robot_path, options.fixed_base == 1);
    model.drives = apply_drive_profile(model.robot, static_cast<scp_drive_profile>(options.drives), robot_path,
                                       static_cast<scp_action_interface>(options.action_interface));
    model.grip = resolve_grip_point(model.robot, robot_path, ModelOptions::text(options.grip_link),
                                    Eigen::Vector3d(options.grip_offset[0], options.grip_offset[1],
                                                    options.grip_offset[2]));
    // A link's rolling and spinning friction would be lost silently where no rows solve them: Bullet's MLCP path
    // and the generalized solver form none, and Bullet's multibody solver iterates them only with its implicit
    // cone (not with a friction box).
    std::string unsolved_by, remedy;
    if (options.solver == SCP_SOLVER_DIRECT || options.solver == SCP_SOLVER_GENERALIZED) {
        unsolved_by = std::string("solver ") + (options.solver == SCP_SOLVER_DIRECT ? "direct" : "generalized");
        remedy = "that solver does not model; use solver sequential_impulse";
    } else if (options.friction_shape == SCP_FRICTION_BOX) {
        unsolved_by = "friction_shape box";
        remedy = "Bullet solves only with its circular friction limit; use friction_shape solver_default";
    }
    if (!unsolved_by.empty())
        for (const RobotLink& link : model.robot.links)
            if (link.rolling_friction != 0.0 || link.spinning_friction != 0.0)
                fail(SCP_ERR_INVALID_ARGUMENT, unsolved_by + ": link " + link.name + " of " + robot_path +
                                                   " has rolling or spinning friction, which " + remedy);
    const bool pose_given =
        std::any_of(std::begin(options.base_pose), std::end(options.base_pose), [](double v) { return v != 0.0; });
    if (pose_given && !model.robot.fixed_base)
        fail(SCP_ERR_INVALID_ARGUMENT, "base_pose: only for a fixed-base robot (" + robot_path +
                                           " is mobile; set fixed_base to weld its root)");
    Eigen::Isometry3d base_frame = Eigen::Isometry3d::Identity();
    base_frame.translation() = Eigen::Vector3d(options.base_pose[0], options.base_pose[1], options.base_pose[2]);
    base_frame.linear() = Eigen::AngleAxisd(options.base_pose[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    model.robot.fixed_base_origin = base_frame * model.robot.fixed_base_origin;
    model.carried = combine_carried_links(model.robot);
    if (!scene_path.empty()) {
        model.scene = load_scene(scene_path);
        if (options.scene_seed != 0) randomize_objects(model.scene, options.scene_seed);
    } else {
        model.scene = bare_floor_scene();
    }
    keep_scene_content(model.scene, static_cast<scp_scene_content>(options.scene_content));

    const RobotDesc& robot = model.robot;
    model.warnings = robot.warnings;
    const RobotLink& root = robot.links[robot.root_link];
    // A ROS base_footprint root weighs nothing and rides with base_link on a fixed joint: the multibody base is
    // what they weigh together.
    if (!robot.fixed_base && !(model.carried.combined_mass[robot.root_link] > 0.0))
        fail(SCP_ERR_PARSE, robot.source_path + ":" + std::to_string(root.line) + ": root link '" + root.name +
                                "' of a mobile robot needs an <inertial> with positive mass, on it or on a link fixed "
                                "to it (or load an arm with fixed_base, pybullet's useFixedBase, to weld it to the "
                                "world)");
    std::map<std::string, int> joint_by_name;
    for (size_t j = 0; j < robot.joints.size(); ++j) joint_by_name[robot.joints[j].name] = static_cast<int>(j);
    auto at = [&](const RobotJoint& joint) {
        return robot.source_path + ":" + std::to_string(joint.line) + ": joint '" + joint.name + "'";
    };
    const std::vector<std::string> dof_names = options.dof_names();
    if (dof_names.empty()) {
        for (size_t j = 0; j < robot.joints.size(); ++j) {
            const RobotJoint& joint = robot.joints[j];
            if (joint.type == JointType::Fixed) continue;
            const std::string why = undrivable_reason(joint);
            if (why.empty())
                model.dof_joints.push_back(static_cast<int>(j));
            else
                model.warnings.push_back(at(joint) + " is not a DOF: " + why);
        }
    } else {
        for (const std::string& name : dof_names) {
            auto found = joint_by_name.find(name);
            if (found == joint_by_name.end() || robot.joints[found->second].type == JointType::Fixed)
                fail(SCP_ERR_INVALID_ARGUMENT, "unknown DOF '" + name + "' in " + robot.source_path +
                                                   " (movable joints: " + joint_list(robot) + ")");
            for (int existing : model.dof_joints)
                if (existing == found->second) fail(SCP_ERR_INVALID_ARGUMENT, "DOF '" + name + "' is listed twice");
            const std::string why = undrivable_reason(robot.joints[found->second]);
            if (!why.empty())
                fail(SCP_ERR_INVALID_ARGUMENT, "DOF '" + name + "': " + at(robot.joints[found->second]) +
                                                   " cannot be a DOF: " + why);
            model.dof_joints.push_back(found->second);
        }
    }
    if (model.dof_joints.empty())
        fail(SCP_ERR_INVALID_ARGUMENT, robot.source_path + ": the robot has no actuated joint that can be driven (movable "
                                                           "joints: " + joint_list(robot) + ")");
    for (const RobotJoint& joint : robot.joints) {
        if (joint.type == JointType::Fixed) continue;
        // Bullet needs mass on every moving multibody link; a massless link may ride on one through fixed joints.
        if (!(model.carried.combined_mass[joint.child_link] > 0.0))
            fail(SCP_ERR_PARSE, at(joint) + " moves link '" + robot.links[joint.child_link].name +
                                    "', which needs an <inertial> with positive mass (on it or on a link fixed to it)");
    }

    for (size_t i = 0; i < robot.links.size(); ++i)
        model.bodies.push_back({robot.links[i].name, SCP_BODY_ROBOT_LINK, static_cast<int>(i)});
    std::map<std::string, int> body_by_name;
    for (const Body& body : model.bodies) body_by_name[body.name] = 1;
    for (size_t e = 0; e < model.scene.elements.size(); ++e) {
        const SceneElement& element = model.scene.elements[e];
        if (body_by_name.count(element.name))
            fail(SCP_ERR_PARSE, model.scene.source_path + ": element '" + element.name +
                                    "' has the name of a robot link; body names must be unique");
        model.bodies.push_back({element.name, element.movable() ? SCP_BODY_MOVABLE : SCP_BODY_STATIC,
                                static_cast<int>(e)});
        if (element.movable()) {
            model.object_elements.push_back(static_cast<int>(e));
            model.object_body_ids.push_back(model.element_body_id(static_cast<int>(e)));
        }
        if (element.scheduled()) {
            model.scheduled_body_ids.push_back(model.element_body_id(static_cast<int>(e)));
            model.longest_schedule_period = std::max(model.longest_schedule_period, element.schedule.period);
        }
    }

    const std::string given_camera = ModelOptions::text(options.camera_link);
    const std::string camera = given_camera.empty() ? "eyes" : given_camera;
    model.options.set_text(&scp_model_options::camera_link, camera);
    model.camera_link = link_named(robot, camera, "camera link");
    model.camera_body_id = model.robot_body_id(model.camera_link);
    const auto& offset = options.camera_offset;
    model.camera_offset.translation() = Eigen::Vector3d(offset[0], offset[1], offset[2]);
    model.camera_offset.linear() = (Eigen::AngleAxisd(offset[5], Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(offset[4], Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(offset[3], Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();

    // Same robot + same physics = same robot fingerprint: robot states move between such models (a scene and
    // its controls). Same files + same options = same model: whole states move freely, in any process.
    Fnv1a64 robot_hash;
    robot_hash.add(read_text_file(robot_path, loader.format));
    for (int joint : model.dof_joints) robot_hash.add_value(joint);
    hash_model_options(robot_hash, model.options, OptionHash::Robot);
    // A drive profile's behaviour lives in its description: its text too (the profile's number was hashed above).
    if (options.drives != SCP_DRIVES_URDF) robot_hash.add(model.drives.description_text);
    for (const RobotLink& link : robot.links)  // mesh files are not in the robot file's text
        for (const auto* shapes : {&link.visuals, &link.collisions})
            for (const Shape& shape : *shapes)
                if (shape.mesh)
                    for (const Eigen::Vector3d& vertex : shape.mesh->vertices) robot_hash.add_value(vertex);
    model.robot_fingerprint = robot_hash.value();
    Fnv1a64 hash;
    hash.add_value(model.robot_fingerprint);
    if (!scene_path.empty()) hash.add(read_text_file(scene_path, "scene"));
    hash_model_options(hash, model.options, OptionHash::Scene);
    model.fingerprint = hash.value();
    return model;
}

}  // namespace scp
