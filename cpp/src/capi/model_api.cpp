// The C ABI, model: the scp_model_* entry points of scpcore.h (see common_api.cpp for
// the conventions).
#include "capi/internal.h"

using namespace scp::capi;

extern "C" {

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
    if (options) scp::fill_model_option_defaults(*options);
}

int32_t scp_model_option_count(void) { return static_cast<int32_t>(scp::model_option_table().size()); }

scp_status scp_model_option_get_info(int32_t index, scp_model_option_info* out_info) {
    return guarded([&] {
        require(out_info, "out_info");
        const auto& table = scp::model_option_table();
        if (index < 0 || index >= static_cast<int32_t>(table.size()))
            scp::fail(SCP_ERR_INVALID_ARGUMENT, "model option index " + std::to_string(index) + " is outside [0, " +
                                                    std::to_string(table.size()) + ")");
        const scp::ModelOptionField& field = table[static_cast<size_t>(index)];
        out_info->name = field.name;
        out_info->kind = field.kind;
        out_info->length = field.length;
        out_info->minimum = field.range.minimum;
        out_info->maximum = field.range.maximum;
        out_info->minimum_open = field.range.minimum_open ? 1 : 0;
        out_info->split = field.kind == SCP_OPTION_REALS ? field.split : 0;
        out_info->rest_minimum = field.rest_range.minimum;
        out_info->rest_maximum = field.rest_range.maximum;
        out_info->has_sentinel = field.has_sentinel ? 1 : 0;
        out_info->sentinel = field.sentinel;
        out_info->enum_type = field.enum_type;
        out_info->enum_prefix = field.enum_prefix;
        out_info->unit = field.unit;
        out_info->required = field.required ? 1 : 0;
        static_assert(static_cast<int>(scp::OptionHash::Scene) == SCP_OPTION_HASHED_SCENE, "one numbering");
        out_info->fingerprint = static_cast<int32_t>(field.hash);
        out_info->hashed_since_start = field.hashed_since_start ? 1 : 0;
        out_info->before = field.before;
    });
}

scp_status scp_model_create(const scp_model_options* options, scp_model** out_model) {
    if (out_model) *out_model = nullptr;
    return guarded([&] {
        require(options, "options");
        require(out_model, "out_model");
        auto model = std::make_shared<scp::Model>(scp::load_model(scp::ModelOptions(*options)));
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

}  // extern "C"
