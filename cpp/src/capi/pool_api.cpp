// The C ABI, pool: the scp_pool_* entry points of scpcore.h (see common_api.cpp for
// the conventions).
#include "capi/internal.h"

using namespace scp::capi;

extern "C" {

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

}  // extern "C"
