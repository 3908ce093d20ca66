// The C ABI's shared internals: the opaque handles behind the public header's types, the guard that turns every
// failure into an scp_status plus a thread-local message, and the argument checks every section uses. Included
// only by the capi sources (one per section of scpcore.h: common, model, world, renderer, pool, environments).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <sstream>
#include <string>

#include "batch/pool.h"
#include "envs/env_batch.h"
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

struct scp_env_batch {
    std::unique_ptr<scp::EnvBatch> pool;
};

namespace scp::capi {

// This thread's last error message (scp_last_error).
std::string& last_error();

template <typename Body>
scp_status guarded(Body&& body) noexcept {
    try {
        body();
        return SCP_OK;
    } catch (const scp::Error& error) {
        last_error() = error.what();
        return error.status();
    } catch (const std::bad_alloc&) {
        last_error() = "out of memory";
        return SCP_ERR_OUT_OF_MEMORY;
    } catch (const std::exception& error) {
        last_error() = std::string("internal error: ") + error.what();
        return SCP_ERR_INTERNAL;
    } catch (...) {
        last_error() = "internal error: unknown exception";
        return SCP_ERR_INTERNAL;
    }
}

inline void require(const void* pointer, const char* name) {
    if (!pointer) scp::fail(SCP_ERR_INVALID_ARGUMENT, std::string(name) + ": NULL pointer");
}

inline void require_count(size_t given, size_t expected, const char* name) {
    if (given != expected)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, std::string(name) + ": expected " + std::to_string(expected) +
                                                " elements, got " + std::to_string(given));
}

inline void require_dof_index(const scp::Model& m, int32_t dof_index) {
    if (dof_index < 0 || dof_index >= static_cast<int32_t>(m.dof_joints.size()))
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "dof index " + std::to_string(dof_index) + " is outside [0, " +
                                                std::to_string(m.dof_joints.size()) + ")");
}

inline void require_body_id(const scp::Model& m, int32_t body_id) {
    if (body_id < 1 || body_id > static_cast<int32_t>(m.bodies.size()))
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "body id " + std::to_string(body_id) + " is outside [1, " +
                                                std::to_string(m.bodies.size()) + "]");
}

inline const scp::Model& model_of(const scp_model* model) {
    require(model, "model");
    return *model->model;
}

inline scp::World& world_of(const scp_world* world) {
    require(world, "world");
    return *world->world;
}

inline void copy_text(char* out, size_t size, const std::string& text) {
    std::strncpy(out, text.c_str(), size - 1);
    out[size - 1] = '\0';
}


inline scp::SamplerOptions parse_sampler_options(const scp_sampler_options* options) {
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
    if (options->reach_objects_only != 0 && options->reach_objects_only != 1)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "sampler options.reach_objects_only: expected 0 or 1");
    parsed.reach_objects_only = options->reach_objects_only == 1;
    return parsed;
}

inline scp::RendererOptions parse_renderer_options(const scp_renderer_options* options) {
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

inline void write_counters(const scp::PhysicsCounters& counters, scp_physics_counters* out) {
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
    out->unconverged_solves = counters.unconverged_solves;
}

inline const scp::TaskDefinition& task_definition(int32_t index) {
    const scp::TaskDefinition* task = scp::task_at(index);
    if (!task)
        scp::fail(SCP_ERR_INVALID_ARGUMENT, "task index " + std::to_string(index) + " is outside [0, " +
                                                std::to_string(scp::task_count()) + ")");
    return *task;
}


}  // namespace scp::capi
