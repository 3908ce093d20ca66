// The C ABI, environments: the scp_env_batch_* entry points of scpcore.h (see common_api.cpp for
// the conventions).
#include "capi/internal.h"

using namespace scp::capi;

extern "C" {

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

scp_status scp_task_get_info(int32_t index, scp_task_info* out_info) {
    return guarded([&] {
        require(out_info, "out_info");
        const scp::TaskRegistration& registration = task_definition(index).registration;
        out_info->solver = registration.solver;
        out_info->starts = registration.starts;
        out_info->object_max_distance_m = registration.object_max_distance_m;
        out_info->goal_range_m[0] = registration.goal_range_min_m;
        out_info->goal_range_m[1] = registration.goal_range_max_m;
        out_info->id_name = registration.id_name;
        out_info->id_version = registration.id_version;
        out_info->id_robots = registration.id_robots;
    });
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

scp_status scp_env_batch_create(const scp_model* model, const scp_env_options* options, size_t env_count,
                               scp_env_batch** out_pool) {
    if (out_pool) *out_pool = nullptr;
    return guarded([&] {
        const scp::Model& m = model_of(model);
        require(options, "options");
        require(out_pool, "out_pool");
        scp::EnvBatchOptions parsed;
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
        *out_pool = new scp_env_batch{std::make_unique<scp::EnvBatch>(model->model, parsed, env_count)};
    });
}

void scp_env_batch_free(scp_env_batch* pool) { delete pool; }

scp_status scp_env_batch_get_info(const scp_env_batch* pool, scp_env_info* out_info) {
    return guarded([&] {
        require(pool, "pool");
        require(out_info, "out_info");
        const scp::EnvBatch& p = *pool->pool;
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

int32_t scp_env_batch_observation_field_count(const scp_env_batch* pool) {
    int32_t count = -1;
    guarded([&] {
        require(pool, "pool");
        count = static_cast<int32_t>(pool->pool->layout().observation_fields().size());
    });
    return count;
}

scp_status scp_env_batch_get_observation_field(const scp_env_batch* pool, int32_t index, const char** out_name,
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

scp_status scp_env_batch_draw_start_bank(scp_env_batch* pool) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->draw_start_bank();
    });
}

scp_status scp_env_batch_compute_reward(const scp_env_batch* pool, const double* achieved, const double* desired,
                                       size_t goals_size, size_t count, double* out_rewards, uint8_t* out_success) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->compute_rewards(achieved, desired, goals_size, out_rewards, out_success, count);
    });
}

scp_status scp_env_batch_get_physics_counters(const scp_env_batch* pool, scp_physics_counters* out_counters) {
    return guarded([&] {
        require(pool, "pool");
        require(out_counters, "out_counters");
        write_counters(pool->pool->physics_counters(), out_counters);
    });
}

scp_status scp_env_batch_get_task_objects(const scp_env_batch* pool, int32_t* out_bodies, size_t out_size) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->task_objects(out_bodies, out_size);
    });
}

void scp_env_batch_reset_physics_counters(scp_env_batch* pool) {
    if (pool) pool->pool->reset_physics_counters();
}

scp_status scp_env_batch_reset(scp_env_batch* pool, const uint64_t* seeds, size_t seeds_size, double* observations,
                              size_t observations_size, uint8_t* images, size_t images_size) {
    return guarded([&] {
        require(pool, "pool");
        pool->pool->reset(seeds, seeds_size, observations, observations_size, images, images_size);
    });
}

scp_status scp_env_batch_step(scp_env_batch* pool, const scp_env_step* step) {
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
