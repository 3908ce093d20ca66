// The C ABI, world: the scp_world_* entry points of scpcore.h (see common_api.cpp for
// the conventions).
#include "capi/internal.h"

using namespace scp::capi;

extern "C" {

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
    options->reach_objects_only = defaults.reach_objects_only ? 1 : 0;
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

}  // extern "C"
