// The C ABI: the only extern "C" code. Each entry point checks its arguments, runs the C++ engine inside a
// try/catch, and turns any failure into an scp_status plus a thread-local message. Nothing throws, aborts or
// exits across this boundary.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <sstream>
#include <string>

#include "batch/pool.h"
#include "envs/env_pool.h"
#include "envs/task_registry.h"
#include "common/error.h"
#include "common/pose_array.h"
#include "model/kinematics.h"
#include "model/model.h"
#include "model/robot_loaders.h"
#include "physics/world.h"
#include "render/renderer.h"
#include "scpcore/scpcore.h"

struct scp_model {
    std::shared_ptr<const scp::Model> model;
};
struct scp_world {
    std::unique_ptr<scp::World> world;
};
struct scp_renderer {
    std::unique_ptr<scp::Renderer> renderer;
};
struct scp_pool {
    std::unique_ptr<scp::Pool> pool;
};

struct scp_env_pool {
    std::unique_ptr<scp::EnvPool> pool;
};

namespace {

constexpr const char* kVersion = SCPCORE_VERSION;  // CMakeLists.txt project(VERSION)

thread_local std::string last_error;

template <typename Body>
scp_status guarded(Body&& body) noexcept {
    try {
        body();
        return SCP_OK;
    } catch (const scp::Error& error) {
        last_error = error.what();
        return error.status();
    } catch (const std::bad_alloc&) {
        last_error = "out of memory";
        return SCP_ERR_OUT_OF_MEMORY;
    } catch (const std::exception& error) {
        last_error = std::string("internal error: ") + error.what();
        return SCP_ERR_INTERNAL;
    } catch (...) {
        last_error = "internal error: unknown exception";
        return SCP_ERR_INTERNAL;
    }
}

void require(const void* pointer, const char* name) {
    if (!pointer) scp::fail(SCP_ERR_INVALID_ARGUMENT, std::string(name) + ": NULL pointer");
}

void require_count(size_t given, size_t expected, const char* name) {
    if (given != expected)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, std::string(name) + ": expected " + std::to_string(expected) +
                                                " elements, got " + std::to_string(given));
}

void require_dof_index(const scp::Model& m, int32_t dof_index) {
    if (dof_index < 0 || dof_index >= static_cast<int32_t>(m.dof_joints.size()))
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "dof index " + std::to_string(dof_index) + " is outside [0, " +
                                                std::to_string(m.dof_joints.size()) + ")");
}

void require_body_id(const scp::Model& m, int32_t body_id) {
    if (body_id < 1 || body_id > static_cast<int32_t>(m.bodies.size()))
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "body id " + std::to_string(body_id) + " is outside [1, " +
                                                std::to_string(m.bodies.size()) + "]");
}

const scp::Model& model_of(const scp_model* model) {
    require(model, "model");
    return *model->model;
}

scp::World& world_of(const scp_world* world) {
    require(world, "world");
    return *world->world;
}

std::vector<std::string> split_names(const char* text) {
    std::vector<std::string> names;
    if (!text) return names;
    std::stringstream stream(text);
    std::string name;
    while (std::getline(stream, name, ',')) {
        const size_t first = name.find_first_not_of(" \t");
        const size_t last = name.find_last_not_of(" \t");
        if (first == std::string::npos) continue;
        names.push_back(name.substr(first, last - first + 1));
    }
    return names;
}

void copy_text(char* out, size_t size, const std::string& text) {
    std::strncpy(out, text.c_str(), size - 1);
    out[size - 1] = '\0';
}


scp::SamplerOptions parse_sampler_options(const scp_sampler_options* options) {
    require(options, "options");
    if (options->near_furniture != 0 && options->near_furniture != 1)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "sampler options.near_furniture: expected 0 or 1");
    scp::SamplerOptions parsed;
    parsed.near_furniture = options->near_furniture == 1;
    parsed.min_gap = options->min_gap;
    parsed.max_gap = options->max_gap;
    parsed.yaw_noise_deg = options->yaw_noise_deg;
    parsed.joint_limit_margin_s = options->joint_limit_margin_s;
    parsed.settle_s = options->settle_s;
    parsed.max_attempts = options->max_attempts;
    if (options->reach != 0 && options->reach != 1)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "sampler options.reach: expected 0 or 1");
    parsed.reach = options->reach == 1;
    parsed.reach_min = options->reach_min_m;
    parsed.reach_max = options->reach_max_m;
    return parsed;
}

scp::RendererOptions parse_renderer_options(const scp_renderer_options* options) {
    require(options, "options");
    scp::RendererOptions parsed;
    parsed.width = options->width;
    parsed.height = options->height;
    parsed.fov_y_deg = options->fov_y_deg;
    parsed.near_clip = options->near_clip;
    parsed.far_clip = options->far_clip;
    parsed.backend = options->backend;
    return parsed;
}

void write_counters(const scp::PhysicsCounters& counters, scp_physics_counters* out) {
    out->steps = counters.steps;
    out->island_solves = counters.island_solves;
    out->iterations = counters.iterations;
    out->contact_rows = counters.contact_rows;
    out->friction_rows = counters.friction_rows;
    out->joint_rows = counters.joint_rows;
    out->collision_s = counters.collision_s;
    out->setup_s = counters.setup_s;
    out->iterate_s = counters.iterate_s;
    out->step_s = counters.step_s;
    out->solver_fallbacks = counters.solver_fallbacks;
}

const scp::TaskDefinition& task_definition(int32_t index) {
    const scp::TaskDefinition* task = scp::task_at(index);
    if (!task)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "task index " + std::to_string(index) + " is outside [0, " +
                                                std::to_string(scp::task_count()) + ")");
    return *task;
}

}  // namespace

extern "C" {

const char* scp_version(void) { return kVersion; }

const char* scp_last_error(void) { return last_error.c_str(); }

const char* scp_status_name(scp_status status) {
    switch (status) {
        case SCP_OK: return "SCP_OK";
        case SCP_ERR_INVALID_ARGUMENT: return "SCP_ERR_INVALID_ARGUMENT";
        case SCP_ERR_IO: return "SCP_ERR_IO";
        case SCP_ERR_PARSE: return "SCP_ERR_PARSE";
        case SCP_ERR_GL: return "SCP_ERR_GL";
        case SCP_ERR_STATE: return "SCP_ERR_STATE";
        case SCP_ERR_OUT_OF_MEMORY: return "SCP_ERR_OUT_OF_MEMORY";
        case SCP_ERR_INTERNAL: return "SCP_ERR_INTERNAL";
    }
    return "SCP_ERR_UNKNOWN";
}

// ------------------------------------------------------------------------------------------------ model

int32_t scp_robot_format_count(void) { return scp::robot_loader_count(); }

const char* scp_robot_format_extension(int32_t index) {
    const char* extension = nullptr;
    guarded([&] {
        const scp::RobotLoader* loader = scp::robot_loader_at(index);
        if (!loader)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "robot format index " + std::to_string(index) + " is outside [0, " +
                                                    std::to_string(scp::robot_loader_count()) + ")");
        extension = loader->extension;
    });
    return extension;
}

void scp_model_options_default(scp_model_options* options) {
    if (!options) return;
    const scp::ModelOptions defaults;
    options->robot_path = nullptr;
    options->scene_path = nullptr;
    options->camera_link = "eyes";
    options->dofs = nullptr;
    options->physics_dt = defaults.physics_dt;
    options->steps_per_action = defaults.steps_per_action;
    options->solver_iterations = defaults.solver_iterations;
    options->solver_residual = defaults.solver_residual;
    options->solver_warm_start = defaults.solver_warm_start;
    options->solver_motor_sweeps = defaults.solver_motor_sweeps;
    options->solver = defaults.solver;
    options->friction_cfm = defaults.friction_cfm;
    options->contact_cfm = defaults.contact_cfm;
    options->gravity = defaults.gravity;
    options->motor_effort_scale = defaults.motor_effort_scale;
    options->self_collision = defaults.self_collision ? 1 : 0;
    options->scene_seed = defaults.scene_seed;
    options->fixed_base = defaults.fixed_base ? 1 : 0;
    for (int i = 0; i < 4; ++i) options->base_pose[i] = defaults.base_pose[i];
    options->scene_content = defaults.scene_content;
    options->action_interface = defaults.action_interface;
    for (int i = 0; i < 6; ++i) options->camera_offset[i] = defaults.camera_offset[i];
    options->drives = defaults.drives;
    options->grip_link = nullptr;
    for (int i = 0; i < 3; ++i) options->grip_offset[i] = defaults.grip_offset[i];
}

scp_status scp_model_create(const scp_model_options* options, scp_model** out_model) {
    if (out_model) *out_model = nullptr;
    return guarded([&] {
        require(options, "options");
        require(out_model, "out_model");
        if (!options->robot_path || !*options->robot_path)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.robot_path: a robot file is required");
        scp::ModelOptions parsed;
        parsed.robot_path = options->robot_path;
        parsed.scene_path = options->scene_path ? options->scene_path : "";
        parsed.camera_link = options->camera_link ? options->camera_link : "";
        parsed.dof_names = split_names(options->dofs);
        parsed.physics_dt = options->physics_dt;
        parsed.steps_per_action = options->steps_per_action;
        if (options->solver != SCP_SOLVER_SEQUENTIAL_IMPULSE && options->solver != SCP_SOLVER_DIRECT)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.solver: expected SCP_SOLVER_SEQUENTIAL_IMPULSE (0) or "
                                                "SCP_SOLVER_DIRECT (1), got " + std::to_string(options->solver));
        parsed.solver = static_cast<scp_solver_kind>(options->solver);
        parsed.solver_iterations = options->solver_iterations;
        parsed.solver_residual = options->solver_residual;
        parsed.solver_warm_start = options->solver_warm_start;
        parsed.solver_motor_sweeps = options->solver_motor_sweeps;
        parsed.friction_cfm = options->friction_cfm;
        parsed.contact_cfm = options->contact_cfm;
        parsed.gravity = options->gravity;
        parsed.motor_effort_scale = options->motor_effort_scale;
        if (options->self_collision != 0 && options->self_collision != 1)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.self_collision: expected 0 or 1");
        parsed.self_collision = options->self_collision == 1;
        parsed.scene_seed = options->scene_seed;
        if (options->fixed_base != 0 && options->fixed_base != 1)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.fixed_base: expected 0 or 1");
        parsed.fixed_base = options->fixed_base == 1;
        for (int i = 0; i < 4; ++i) parsed.base_pose[i] = options->base_pose[i];
        if (options->scene_content < SCP_SCENE_ALL || options->scene_content > SCP_SCENE_FLOOR)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.scene_content: expected SCP_SCENE_ALL (0), SCP_SCENE_STATIC "
                                                "(1) or SCP_SCENE_FLOOR (2), got " +
                                                    std::to_string(options->scene_content));
        parsed.scene_content = static_cast<scp_scene_content>(options->scene_content);
        if (options->action_interface != SCP_ACTIONS_VELOCITY && options->action_interface != SCP_ACTIONS_POSITION)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.action_interface: expected SCP_ACTIONS_VELOCITY (0) or "
                                                "SCP_ACTIONS_POSITION (1), got " +
                                                    std::to_string(options->action_interface));
        parsed.action_interface = static_cast<scp_action_interface>(options->action_interface);
        for (int i = 0; i < 6; ++i) parsed.camera_offset[i] = options->camera_offset[i];
        if (options->drives < SCP_DRIVES_URDF || options->drives > SCP_DRIVES_REAL)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.drives: expected SCP_DRIVES_URDF (0, 'urdf'), "
                                                "SCP_DRIVES_PAPER (1, 'paper') or SCP_DRIVES_REAL (2, 'real'), got " +
                                                    std::to_string(options->drives));
        parsed.drives = static_cast<scp_drive_profile>(options->drives);
        parsed.grip_link = options->grip_link ? options->grip_link : "";
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(options->grip_offset[i]))
                scp::fail(SCP_ERR_INVALID_ARGUMENT, "options.grip_offset: expected finite numbers (m)");
            parsed.grip_offset[i] = options->grip_offset[i];
        }
        auto model = std::make_shared<scp::Model>(scp::load_model(parsed));
        scp::finish_model_physics(*model);
        *out_model = new scp_model{std::move(model)};
    });
}

void scp_model_free(scp_model* model) { delete model; }

scp_status scp_model_get_info(const scp_model* model, scp_model_info* out_info) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_info, "out_info");
        out_info->dof_count = static_cast<int32_t>(m.dof_joints.size());
        out_info->body_count = static_cast<int32_t>(m.bodies.size());
        out_info->robot_link_count = static_cast<int32_t>(m.robot.links.size());
        out_info->object_count = static_cast<int32_t>(m.object_elements.size());
        out_info->static_count = static_cast<int32_t>(m.scene.elements.size() - m.object_elements.size());
        out_info->fixed_base = m.robot.fixed_base ? 1 : 0;
        out_info->camera_body_id = m.camera_body_id;
        out_info->state_size = m.state_size;
        out_info->room_count = static_cast<int32_t>(m.scene.rooms.size());
        out_info->root_body_id = m.robot_body_id(m.robot.root_link);
        out_info->fingerprint = m.fingerprint;
        out_info->gripper_body_id = m.robot_body_id(scp::deepest_link(m.robot));
        out_info->robot_fingerprint = m.robot_fingerprint;
        out_info->warning_count = static_cast<int32_t>(m.warnings.size());
        out_info->grip_body_id = m.robot_body_id(m.grip.link);
        for (int a = 0; a < 3; ++a) out_info->grip_offset[a] = m.grip.offset[a];
    });
}

const char* scp_model_grip_source(const scp_model* model) {
    const char* text = nullptr;
    guarded([&] { text = model_of(model).grip.source.c_str(); });
    return text;
}

scp_status scp_model_grip_point(const scp_model* model, const double* dof_positions, size_t dof_positions_size,
                                double* out_xyz) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(dof_positions, "dof_positions");
        require(out_xyz, "out_xyz");
        if (dof_positions_size != m.dof_joints.size())
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "dof_positions: expected " + std::to_string(m.dof_joints.size()) +
                                                    " (one per DOF), got " + std::to_string(dof_positions_size));
        for (size_t d = 0; d < dof_positions_size; ++d)
            if (!std::isfinite(dof_positions[d]))
                scp::fail(SCP_ERR_INVALID_ARGUMENT, "dof_positions[" + std::to_string(d) + "] must be finite");
        const Eigen::Vector3d point = scp::grip_point_in_root(m, dof_positions);
        for (int a = 0; a < 3; ++a) out_xyz[a] = point[a];
    });
}

const char* scp_model_dof_name(const scp_model* model, int32_t dof_index) {
    const char* name = nullptr;
    guarded([&] {
        const scp::Model& m = model_of(model);
        require_dof_index(m, dof_index);
        name = m.robot.joints[m.dof_joints[dof_index]].name.c_str();
    });
    return name;
}

const char* scp_model_warning(const scp_model* model, int32_t index) {
    const char* text = nullptr;
    guarded([&] {
        const scp::Model& m = model_of(model);
        if (index < 0 || index >= static_cast<int32_t>(m.warnings.size()))
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "warning index " + std::to_string(index) + " out of range [0, " +
                                                    std::to_string(m.warnings.size()) + ")");
        text = m.warnings[index].c_str();
    });
    return text;
}

const char* scp_model_robot_variant(const scp_model* model) {
    const char* text = nullptr;
    guarded([&] { text = model_of(model).drives.variant.c_str(); });
    return text;
}

int32_t scp_model_drive_note_count(const scp_model* model) {
    int32_t count = 0;
    guarded([&] { count = static_cast<int32_t>(model_of(model).drives.notes.size()); });
    return count;
}

const char* scp_model_drive_note(const scp_model* model, int32_t index) {
    const char* text = nullptr;
    guarded([&] {
        const std::vector<std::string>& notes = model_of(model).drives.notes;
        if (index < 0 || index >= static_cast<int32_t>(notes.size()))
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "drive note index " + std::to_string(index) + " out of range [0, " +
                                                    std::to_string(notes.size()) + ")");
        text = notes[index].c_str();
    });
    return text;
}

const char* scp_model_body_name(const scp_model* model, int32_t body_id) {
    const char* name = nullptr;
    guarded([&] {
        const scp::Model& m = model_of(model);
        require_body_id(m, body_id);
        name = m.bodies[body_id - 1].name.c_str();
    });
    return name;
}

const char* scp_model_body_category(const scp_model* model, int32_t body_id) {
    const char* category = nullptr;
    guarded([&] {
        const scp::Model& m = model_of(model);
        require_body_id(m, body_id);
        const scp::Body& body = m.bodies[body_id - 1];
        if (body.kind == SCP_BODY_ROBOT_LINK) {
            category = "robot_link";
            return;
        }
        switch (m.scene.elements[body.index].category) {
            case scp::SceneCategory::Floor: category = "floor"; break;
            case scp::SceneCategory::Wall: category = "wall"; break;
            case scp::SceneCategory::Furniture: category = "furniture"; break;
            case scp::SceneCategory::Fixture: category = "fixture"; break;
            case scp::SceneCategory::Object: category = "object"; break;
        }
    });
    return category;
}

scp_status scp_model_get_dof_info(const scp_model* model, int32_t dof_index, scp_dof_info* out_info) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_info, "out_info");
        require_dof_index(m, dof_index);
        const scp::RobotJoint& joint = m.robot.joints[m.dof_joints[dof_index]];
        out_info->type = joint.type == scp::JointType::Prismatic   ? SCP_JOINT_PRISMATIC
                         : joint.type == scp::JointType::Continuous ? SCP_JOINT_CONTINUOUS
                                                                    : SCP_JOINT_REVOLUTE;
        out_info->has_limits = joint.has_limits ? 1 : 0;
        out_info->lower = joint.lower;
        out_info->upper = joint.upper;
        out_info->max_velocity = joint.max_velocity;
        out_info->max_effort = joint.max_effort * m.options.motor_effort_scale;
        out_info->body_id = m.robot_body_id(joint.child_link);
    });
}

scp_status scp_model_get_body_kind(const scp_model* model, int32_t body_id, scp_body_kind* out_kind) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_kind, "out_kind");
        require_body_id(m, body_id);
        *out_kind = m.bodies[body_id - 1].kind;
    });
}

scp_status scp_model_get_body_mass(const scp_model* model, int32_t body_id, double* out_mass) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_mass, "out_mass");
        require_body_id(m, body_id);
        const scp::Body& body = m.bodies[body_id - 1];
        *out_mass = body.kind == SCP_BODY_ROBOT_LINK ? m.robot.links[body.index].mass
                                                     : m.scene.elements[body.index].mass;
    });
}

scp_status scp_model_get_dof_links(const scp_model* model, int32_t dof_index, int32_t* out_body_ids,
                                   size_t max_links, size_t* out_count) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_count, "out_count");
        if (max_links > 0) require(out_body_ids, "out_body_ids");
        require_dof_index(m, dof_index);
        const std::vector<int> links = scp::links_below(m.robot, m.robot.joints[m.dof_joints[dof_index]].child_link);
        *out_count = links.size();
        for (size_t i = 0; i < links.size() && i < max_links; ++i) out_body_ids[i] = m.robot_body_id(links[i]);
    });
}

scp_status scp_model_object_body_id(const scp_model* model, int32_t object_index, int32_t* out_body_id) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_body_id, "out_body_id");
        if (object_index < 0 || object_index >= static_cast<int32_t>(m.object_body_ids.size()))
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "object index " + std::to_string(object_index) +
                                                    " is outside [0, " + std::to_string(m.object_body_ids.size()) + ")");
        *out_body_id = m.object_body_ids[object_index];
    });
}

scp_status scp_model_find_dof(const scp_model* model, const char* joint_name, int32_t* out_dof_index) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(joint_name, "joint_name");
        require(out_dof_index, "out_dof_index");
        std::string names;
        for (size_t d = 0; d < m.dof_joints.size(); ++d) {
            const std::string& name = m.robot.joints[m.dof_joints[d]].name;
            if (name == joint_name) {
                *out_dof_index = static_cast<int32_t>(d);
                return;
            }
            names += (names.empty() ? "" : ", ") + name;
        }
        scp::fail(SCP_ERR_INVALID_ARGUMENT, std::string("unknown DOF '") + joint_name + "' (DOFs: " + names + ")");
    });
}

scp_status scp_model_find_body(const scp_model* model, const char* name, int32_t* out_body_id) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(name, "name");
        require(out_body_id, "out_body_id");
        for (size_t b = 0; b < m.bodies.size(); ++b) {
            if (m.bodies[b].name == name) {
                *out_body_id = static_cast<int32_t>(b + 1);
                return;
            }
        }
        scp::fail(SCP_ERR_INVALID_ARGUMENT, std::string("no body named '") + name + "'");
    });
}

scp_status scp_model_get_never_colliding_pairs(const scp_model* model, int32_t* out_pairs, size_t max_pairs,
                                               size_t* out_count) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_count, "out_count");
        if (max_pairs > 0) require(out_pairs, "out_pairs");
        *out_count = m.never_colliding_link_pairs.size();
        for (size_t i = 0; i < m.never_colliding_link_pairs.size() && i < max_pairs; ++i) {
            out_pairs[2 * i] = m.never_colliding_link_pairs[i].first;
            out_pairs[2 * i + 1] = m.never_colliding_link_pairs[i].second;
        }
    });
}

scp_status scp_model_get_scheduled_bodies(const scp_model* model, int32_t* out_body_ids, size_t max_bodies,
                                          size_t* out_count) {
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(out_count, "out_count");
        if (max_bodies > 0) require(out_body_ids, "out_body_ids");
        *out_count = m.scheduled_body_ids.size();
        for (size_t i = 0; i < m.scheduled_body_ids.size() && i < max_bodies; ++i)
            out_body_ids[i] = m.scheduled_body_ids[i];
    });
}

const char* scp_model_body_schedule(const scp_model* model, int32_t body_id) {
    const char* kind = nullptr;
    guarded([&] {
        const scp::Model& m = model_of(model);
        require_body_id(m, body_id);
        const scp::Body& body = m.bodies[body_id - 1];
        kind = "none";
        if (body.kind == SCP_BODY_ROBOT_LINK) return;
        switch (m.scene.elements[body.index].schedule.kind) {
            case scp::ScheduleKind::None: break;
            case scp::ScheduleKind::Recolour: kind = "colour"; break;
            case scp::ScheduleKind::Slide: kind = "slide"; break;
            case scp::ScheduleKind::Swing: kind = "swing"; break;
        }
    });
    return kind;
}

// ------------------------------------------------------------------------------------------------ world

scp_status scp_world_create(const scp_model* model, scp_world** out_world) {
    if (out_world) *out_world = nullptr;
    return guarded([&] {
        model_of(model);
        require(out_world, "out_world");
        *out_world = new scp_world{std::make_unique<scp::World>(model->model)};
    });
}

void scp_world_free(scp_world* world) { delete world; }

scp_status scp_world_reset(scp_world* world) {
    return guarded([&] { world_of(world).reset(); });
}

scp_status scp_world_step(scp_world* world, const double* actions, size_t action_count) {
    return guarded([&] {
        scp::World& w = world_of(world);
        require(actions, "actions");
        w.step(actions, action_count);
    });
}

size_t scp_world_state_size(const scp_world* world) { return world ? world->world->state_size() : 0; }

scp_status scp_world_get_state(scp_world* world, uint8_t* buffer, size_t buffer_size) {
    return guarded([&] {
        scp::World& w = world_of(world);
        require(buffer, "buffer");
        w.get_state(buffer, buffer_size);
    });
}

scp_status scp_world_set_state(scp_world* world, const uint8_t* buffer, size_t buffer_size) {
    return guarded([&] {
        scp::World& w = world_of(world);
        require(buffer, "buffer");
        w.set_state(buffer, buffer_size);
    });
}

scp_status scp_world_set_robot_state(scp_world* world, const scp_model* source_model, const uint8_t* buffer,
                                     size_t buffer_size) {
    return guarded([&] {
        scp::World& w = world_of(world);
        const scp::Model& source = model_of(source_model);
        require(buffer, "buffer");
        w.set_robot_state(source, buffer, buffer_size);
    });
}

void scp_sampler_options_default(scp_sampler_options* options) {
    if (!options) return;
    const scp::SamplerOptions defaults;
    options->near_furniture = defaults.near_furniture ? 1 : 0;
    options->min_gap = defaults.min_gap;
    options->max_gap = defaults.max_gap;
    options->yaw_noise_deg = defaults.yaw_noise_deg;
    options->joint_limit_margin_s = defaults.joint_limit_margin_s;
    options->settle_s = defaults.settle_s;
    options->max_attempts = defaults.max_attempts;
    options->reach = defaults.reach ? 1 : 0;
    options->reach_min_m = defaults.reach_min;
    options->reach_max_m = defaults.reach_max;
}

scp_status scp_world_sample_start(scp_world* world, uint64_t seed, const scp_sampler_options* options) {
    return guarded([&] {
        scp::World& w = world_of(world);
        w.sample_start(seed, parse_sampler_options(options));
    });
}

scp_status scp_world_get_joint_positions(const scp_world* world, double* out, size_t count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out, "out");
        require_count(count, w.model().dof_joints.size(), "joint positions");
        w.joint_positions(out);
    });
}

scp_status scp_world_get_joint_velocities(const scp_world* world, double* out, size_t count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out, "out");
        require_count(count, w.model().dof_joints.size(), "joint velocities");
        w.joint_velocities(out);
    });
}

scp_status scp_world_get_body_pose(const scp_world* world, int32_t body_id, double* out, size_t count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out, "out");
        require_count(count, 7, "body pose");
        scp::write_pose(w.body_pose(body_id), out);
    });
}

scp_status scp_world_get_object_poses(const scp_world* world, double* out, size_t count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out, "out");
        const auto& ids = w.model().object_body_ids;
        require_count(count, ids.size() * 7, "object poses");
        for (size_t i = 0; i < ids.size(); ++i) scp::write_pose(w.body_pose(ids[i]), out + 7 * i);
    });
}

scp_status scp_world_get_contacts(const scp_world* world, int32_t* out_pairs, size_t max_pairs,
                                  size_t* out_pair_count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out_pair_count, "out_pair_count");
        if (max_pairs > 0) require(out_pairs, "out_pairs");
        const auto pairs = w.contacts();
        *out_pair_count = pairs.size();
        for (size_t i = 0; i < pairs.size() && i < max_pairs; ++i) {
            out_pairs[2 * i] = pairs[i].first;
            out_pairs[2 * i + 1] = pairs[i].second;
        }
    });
}

scp_status scp_world_get_deepest_penetration(const scp_world* world, int32_t include_support, double* out_depth,
                                             int32_t* out_body_a, int32_t* out_body_b) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        if (include_support != 0 && include_support != 1)
            scp::fail(SCP_ERR_INVALID_ARGUMENT,
                      "include_support: expected 0 or 1, got " + std::to_string(include_support));
        require(out_depth, "out_depth");
        require(out_body_a, "out_body_a");
        require(out_body_b, "out_body_b");
        const scp::Penetration deepest = w.deepest_penetration(include_support == 1);
        *out_depth = deepest.depth;
        *out_body_a = deepest.body_a;
        *out_body_b = deepest.body_b;
    });
}

double scp_world_time(const scp_world* world) { return world ? world->world->time() : 0.0; }

scp_status scp_world_get_physics_counters(const scp_world* world, scp_physics_counters* out_counters) {
    return guarded([&] {
        require(world, "world");
        require(out_counters, "out_counters");
        write_counters(world->world->physics_counters(), out_counters);
    });
}

void scp_world_reset_physics_counters(scp_world* world) {
    if (world) world->world->reset_physics_counters();
}

scp_status scp_world_settle(scp_world* world, int32_t max_steps, int32_t* out_steps) {
    if (out_steps) *out_steps = 0;
    return guarded([&] {
        const int steps = world_of(world).settle(max_steps);
        if (out_steps) *out_steps = steps;
    });
}

scp_status scp_world_get_contact_log(const scp_world* world, scp_contact* out, size_t max_contacts,
                                     size_t* out_count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out_count, "out_count");
        if (max_contacts > 0) require(out, "out");
        const std::vector<scp::ContactRecord> log = w.contact_log();
        *out_count = log.size();
        for (size_t i = 0; i < log.size() && i < max_contacts; ++i)
            out[i] = scp_contact{log[i].body_a, log[i].body_b, log[i].first_step, log[i].support ? 1 : 0,
                                 log[i].max_impulse};
    });
}

scp_status scp_world_clear_contact_log(scp_world* world) {
    return guarded([&] { world_of(world).clear_contact_log(); });
}

scp_status scp_world_get_effort_saturated(const scp_world* world, uint8_t* out, size_t count) {
    return guarded([&] {
        const scp::World& w = world_of(world);
        require(out, "out");
        require_count(count, w.model().dof_joints.size(), "effort saturated flags");
        for (size_t d = 0; d < count; ++d) out[d] = w.effort_saturated(static_cast<int>(d)) ? 1 : 0;
    });
}

// ------------------------------------------------------------------------------------------------ renderer

void scp_renderer_options_default(scp_renderer_options* options) {
    if (!options) return;
    const scp::RendererOptions defaults;
    options->width = defaults.width;
    options->height = defaults.height;
    options->fov_y_deg = defaults.fov_y_deg;
    options->near_clip = defaults.near_clip;
    options->far_clip = defaults.far_clip;
    options->backend = defaults.backend;
}

scp_status scp_renderer_create(const scp_model* model, const scp_renderer_options* options,
                               scp_renderer** out_renderer) {
    if (out_renderer) *out_renderer = nullptr;
    return guarded([&] {
        model_of(model);
        require(options, "options");
        require(out_renderer, "out_renderer");
        *out_renderer = new scp_renderer{std::make_unique<scp::Renderer>(model->model, parse_renderer_options(options))};
    });
}

void scp_renderer_free(scp_renderer* renderer) { delete renderer; }

scp_status scp_renderer_get_info(const scp_renderer* renderer, scp_renderer_info* out_info) {
    return guarded([&] {
        require(renderer, "renderer");
        require(out_info, "out_info");
        const scp::Renderer& r = *renderer->renderer;
        out_info->backend = r.backend();
        out_info->width = r.options().width;
        out_info->height = r.options().height;
        copy_text(out_info->gl_vendor, sizeof out_info->gl_vendor, r.gl_vendor());
        copy_text(out_info->gl_renderer, sizeof out_info->gl_renderer, r.gl_renderer());
        copy_text(out_info->gl_version, sizeof out_info->gl_version, r.gl_version());
    });
}

scp_status scp_render(scp_renderer* renderer, const scp_world* world, uint8_t* rgb, size_t rgb_size,
                      int32_t* body_ids, size_t body_ids_size) {
    return guarded([&] {
        require(renderer, "renderer");
        const scp::World& w = world_of(world);
        require(rgb, "rgb");
        scp::Renderer& r = *renderer->renderer;
        const size_t pixels = static_cast<size_t>(r.options().width) * r.options().height;
        require_count(rgb_size, pixels * 3, "rgb (height * width * 3)");
        if (body_ids) require_count(body_ids_size, pixels, "body_ids (height * width)");
        r.render(w, rgb, body_ids);
    });
}

// ------------------------------------------------------------------------------------------------ pool

void scp_pool_options_default(scp_pool_options* options) {
    if (!options) return;
    options->num_threads = 0;
    scp_renderer_options_default(&options->renderer);
}

scp_status scp_pool_create(const scp_model* model, const scp_pool_options* options, scp_pool** out_pool) {
    if (out_pool) *out_pool = nullptr;
    return guarded([&] {
        model_of(model);
        require(options, "options");
        require(out_pool, "out_pool");
        scp::PoolOptions parsed;
        parsed.num_threads = options->num_threads;
        parsed.renderer = parse_renderer_options(&options->renderer);
        *out_pool = new scp_pool{std::make_unique<scp::Pool>(model->model, parsed)};
    });
}

void scp_pool_free(scp_pool* pool) { delete pool; }

int32_t scp_pool_thread_count(const scp_pool* pool) { return pool ? pool->pool->thread_count() : 0; }

scp_status scp_pool_run(scp_pool* pool, const scp_batch* batch) {
    return guarded([&] {
        require(pool, "pool");
        require(batch, "batch");
        scp::BatchSpec spec;
        spec.count = batch->experiment_count;
        spec.start_states = batch->start_states;
        spec.start_states_size = batch->start_states_size;
        spec.start_count = batch->start_count;
        spec.state_size = batch->state_size;
        spec.start_index = batch->start_index;
        spec.start_index_size = batch->start_index_size;
        spec.dofs = batch->dofs;
        spec.dofs_size = batch->dofs_size;
        spec.length = batch->length;
        spec.values = batch->values;
        spec.values_size = batch->values_size;
        spec.permutations = batch->permutations;
        spec.permutations_size = batch->permutations_size;
        spec.images = batch->images;
        spec.images_size = batch->images_size;
        spec.body_ids = batch->body_ids;
        spec.body_ids_size = batch->body_ids_size;
        spec.final_states = batch->final_states;
        spec.final_states_size = batch->final_states_size;
        spec.base_poses = batch->base_poses;
        spec.base_poses_size = batch->base_poses_size;
        spec.object_poses = batch->object_poses;
        spec.object_poses_size = batch->object_poses_size;
        spec.joint_positions = batch->joint_positions;
        spec.joint_positions_size = batch->joint_positions_size;
        spec.reached_limit = batch->reached_limit;
        spec.reached_limit_size = batch->reached_limit_size;
        spec.settle_steps = batch->settle_steps;
        spec.contacts_per_branch = batch->contacts_per_branch;
        spec.contacts = batch->contacts;
        spec.contacts_size = batch->contacts_size;
        spec.contact_counts = batch->contact_counts;
        spec.contact_counts_size = batch->contact_counts_size;
        spec.effort_saturated = batch->effort_saturated;
        spec.effort_saturated_size = batch->effort_saturated_size;
        spec.action_images = batch->action_images;
        spec.action_images_size = batch->action_images_size;
        spec.action_body_ids = batch->action_body_ids;
        spec.action_body_ids_size = batch->action_body_ids_size;
        spec.action_effort_saturated = batch->action_effort_saturated;
        spec.action_effort_saturated_size = batch->action_effort_saturated_size;
        spec.action_joint_positions = batch->action_joint_positions;
        spec.action_joint_positions_size = batch->action_joint_positions_size;
        pool->pool->run(spec);
    });
}

scp_status scp_pool_sample_starts(scp_pool* pool, const uint64_t* seeds, size_t count,
                                  const scp_sampler_options* options, uint8_t* out_states, size_t out_size) {
    return guarded([&] {
        require(pool, "pool");
        require(seeds, "seeds");
        require(out_states, "out_states");
        pool->pool->sample_starts(seeds, count, parse_sampler_options(options), out_states, out_size);
    });
}

scp_status scp_pool_get_stage_times(const scp_pool* pool, scp_stage_times* out_times) {
    return guarded([&] {
        require(pool, "pool");
        require(out_times, "out_times");
        const scp::StageTimes times = pool->pool->stage_times();
        out_times->restore_s = times.restore;
        out_times->physics_s = times.physics;
        out_times->render_s = times.render;
        out_times->readout_s = times.readout;
        out_times->experiments = times.experiments;
    });
}

scp_status scp_pool_get_physics_counters(const scp_pool* pool, scp_physics_counters* out_counters) {
    return guarded([&] {
        require(pool, "pool");
        require(out_counters, "out_counters");
        write_counters(pool->pool->physics_counters(), out_counters);
    });
}

void scp_pool_reset_stage_times(scp_pool* pool) {
    if (pool) pool->pool->reset_stage_times();
}

// ------------------------------------------------------------------------------------------------ environments

int32_t scp_task_count(void) { return scp::task_count(); }

const char* scp_task_name(int32_t index) {
    const char* name = nullptr;
    guarded([&] { name = task_definition(index).name; });
    return name;
}

const char* scp_task_description(int32_t index) {
    const char* description = nullptr;
    guarded([&] { description = task_definition(index).description; });
    return description;
}

int32_t scp_task_goal_conditioned(int32_t index) {
    int32_t goal_conditioned = -1;
    guarded([&] { goal_conditioned = task_definition(index).goal_conditioned ? 1 : 0; });
    return goal_conditioned;
}

void scp_env_options_default(scp_env_options* options) {
    if (!options) return;
    const scp::TaskOptions defaults = scp::default_task_options();
    options->task = scp::find_task(defaults.name).name;
    options->dofs = nullptr;
    options->max_steps = defaults.max_steps;
    options->goal_min_m = defaults.goal_min;
    options->goal_max_m = defaults.goal_max;
    options->success_radius_m = defaults.success_radius;
    options->object_max_distance_m = defaults.object_max_distance;
    options->fall_drop_m = defaults.fall_drop;
    scp_sampler_options_default(&options->sampler);
    options->sampler.reach = defaults.sampler.reach ? 1 : 0;
    options->max_start_draws = defaults.max_start_draws;
    options->num_threads = 0;
    scp_renderer_options_default(&options->renderer);
    options->images = 0;
    options->autoreset = SCP_AUTORESET_NEXT_STEP;
    options->reward_type = scp::reward_type_name(defaults.reward_type);
    options->start_bank_size = 0;
    options->start_bank_seed = 0;
    options->action_scales = nullptr;
    options->action_scales_size = 0;
}

scp_status scp_env_pool_create(const scp_model* model, const scp_env_options* options, size_t env_count,
                               scp_env_pool** out_pool) {
    if (out_pool) *out_pool = nullptr;
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(options, "options");
        require(out_pool, "out_pool");
        scp::EnvPoolOptions parsed;
        require(options->task, "env options.task");
        parsed.task.name = options->task;  // checked against the registry by the tasks
        if (options->dofs && *options->dofs) {
            std::stringstream names(options->dofs);
            std::string name;
            while (std::getline(names, name, ',')) {
                int found = -1;
                for (size_t d = 0; d < m.dof_joints.size(); ++d)
                    if (m.robot.joints[m.dof_joints[d]].name == name) found = static_cast<int>(d);
                if (found < 0) scp::fail(SCP_ERR_INVALID_ARGUMENT, "env options.dofs: unknown DOF '" + name + "'");
                for (int chosen : parsed.task.dofs)
                    if (chosen == found) scp::fail(SCP_ERR_INVALID_ARGUMENT, "env options.dofs: '" + name + "' twice");
                parsed.task.dofs.push_back(found);
            }
        }
        parsed.task.max_steps = options->max_steps;
        parsed.task.goal_min = options->goal_min_m;
        parsed.task.goal_max = options->goal_max_m;
        parsed.task.success_radius = options->success_radius_m;
        parsed.task.object_max_distance = options->object_max_distance_m;
        parsed.task.fall_drop = options->fall_drop_m;
        parsed.task.sampler = parse_sampler_options(&options->sampler);
        parsed.task.max_start_draws = options->max_start_draws;
        parsed.num_threads = options->num_threads;
        parsed.renderer = parse_renderer_options(&options->renderer);
        if (options->images != 0 && options->images != 1)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "env options.images: expected 0 or 1");
        parsed.images = options->images == 1;
        if (options->autoreset != SCP_AUTORESET_NEXT_STEP && options->autoreset != SCP_AUTORESET_SAME_STEP)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "env options.autoreset: expected SCP_AUTORESET_NEXT_STEP or "
                                                "SCP_AUTORESET_SAME_STEP");
        parsed.autoreset = options->autoreset == SCP_AUTORESET_SAME_STEP ? scp::Autoreset::SameStep
                                                                         : scp::Autoreset::NextStep;
        require(options->reward_type, "env options.reward_type");
        parsed.task.reward_type = scp::parse_reward_type(options->reward_type);
        if (options->start_bank_size < 0)
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "env options.start_bank_size: expected 0 (no bank) or more, got " +
                                                    std::to_string(options->start_bank_size));
        parsed.start_bank_size = static_cast<size_t>(options->start_bank_size);
        parsed.start_bank_seed = options->start_bank_seed;
        if (options->action_scales_size > 0) {
            require(options->action_scales, "env options.action_scales");
            parsed.task.action_scales.assign(options->action_scales,
                                             options->action_scales + options->action_scales_size);
        } else if (options->action_scales) {
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "env options.action_scales: given with action_scales_size 0");
        }
        *out_pool = new scp_env_pool{std::make_unique<scp::EnvPool>(model->model, parsed, env_count)};
    });
}

void scp_env_pool_free(scp_env_pool* pool) { delete pool; }

scp_status scp_env_pool_get_info(const scp_env_pool* pool, scp_env_info* out_info) {
    return guarded([&] {
        require(pool, "pool");
        require(out_info, "out_info");
        const scp::EnvPool& p = *pool->pool;
        out_info->env_count = p.count();
        out_info->observation_size = p.observation_size();
        out_info->action_size = p.action_size();
        out_info->thread_count = p.thread_count();
        out_info->width = p.options().renderer.width;
        out_info->height = p.options().renderer.height;
        const bool goals = p.options().task.reward_type != scp::RewardType::Shaped;
        out_info->goal_size = goals ? scp::kGoalSize : 0;
        out_info->achieved_goal_offset = p.layout().achieved_goal_offset();
        out_info->desired_goal_offset = p.layout().desired_goal_offset();
    });
}

int32_t scp_env_pool_observation_field_count(const scp_env_pool* pool) {
    int32_t count = -1;
    guarded([&] {
        require(pool, "pool");
        count = static_cast<int32_t>(pool->pool->layout().observation_fields().size());
    });
    return count;
}

scp_status scp_env_pool_get_observation_field(const scp_env_pool* pool, int32_t index, const char** out_name,
                                              size_t* out_offset, size_t* out_size) {
    return guarded([&] {
        require(pool, "pool");
        require(out_name, "out_name");
        require(out_offset, "out_offset");
        require(out_size, "out_size");
        const std::vector<scp::ObservationField>& fields = pool->pool->layout().observation_fields();
        if (index < 0 || index >= static_cast<int32_t>(fields.size()))
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "observation field index " + std::to_string(index) +
                                                    " out of range [0, " + std::to_string(fields.size()) + ")");
        *out_name = fields[index].name;
        *out_offset = fields[index].offset;
        *out_size = fields[index].size;
    });
}

scp_status scp_env_pool_draw_start_bank(scp_env_pool* pool) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->draw_start_bank();
    });
}

scp_status scp_env_pool_compute_reward(const scp_env_pool* pool, const double* achieved, const double* desired,
                                       size_t goals_size, size_t count, double* out_rewards, uint8_t* out_success) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->compute_rewards(achieved, desired, goals_size, out_rewards, out_success, count);
    });
}

scp_status scp_env_pool_reset(scp_env_pool* pool, const uint64_t* seeds, size_t seeds_size, double* observations,
                              size_t observations_size, uint8_t* images, size_t images_size) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->reset(seeds, seeds_size, observations, observations_size, images, images_size);
    });
}

scp_status scp_env_pool_step(scp_env_pool* pool, const scp_env_step* step) {
    return guarded([&] {
        require(pool, "pool");
        require(step, "step");
        scp::EnvStepSpec spec;
        spec.actions = step->actions;
        spec.actions_size = step->actions_size;
        spec.observations = step->observations;
        spec.observations_size = step->observations_size;
        spec.rewards = step->rewards;
        spec.rewards_size = step->rewards_size;
        spec.terminated = step->terminated;
        spec.terminated_size = step->terminated_size;
        spec.truncated = step->truncated;
        spec.truncated_size = step->truncated_size;
        spec.success = step->success;
        spec.success_size = step->success_size;
        spec.images = step->images;
        spec.images_size = step->images_size;
        spec.final_observations = step->final_observations;
        spec.final_observations_size = step->final_observations_size;
        pool->pool->step(spec);
    });
}

}  // extern "C"
