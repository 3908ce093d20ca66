#include "envs/env_batch.h"

#include <string>

#include "common/checked_size.h"
#include "common/error.h"
#include "common/random.h"

namespace scp {
namespace {

void check_buffer(const void* pointer, size_t given, size_t expected, const char* name) {
    if (!pointer) fail(SCP_ERR_INVALID_ARGUMENT, std::string("env step: ") + name + " is required");
    if (given != expected)
        fail(SCP_ERR_INVALID_ARGUMENT, std::string("env step: ") + name + ": expected " + std::to_string(expected) +
                                           " elements, got " + std::to_string(given));
}

}  // namespace

uint64_t episode_seed(uint64_t seed, uint64_t episode) {
    Random random(seed ^ (0xA0761D6478BD642FULL * (episode + 1)));
    return random.next_u64();
}

EnvBatch::EnvBatch(std::shared_ptr<const Model> model, const EnvBatchOptions& options, size_t count)
    : model_(std::move(model)), options_(options) {
    if (count == 0 || count > 65536)
        fail(SCP_ERR_INVALID_ARGUMENT, "env pool: env_count must lie in [1, 65536], got " + std::to_string(count));
    if (options_.task.dofs.empty())
        for (size_t d = 0; d < model_->dof_joints.size(); ++d) options_.task.dofs.push_back(static_cast<int>(d));
    if (options_.start_bank_size > 0)
        bank_ = std::make_unique<StartBank>(options_.start_bank_size, options_.start_bank_seed);
    for (size_t e = 0; e < count; ++e) {
        Env env;
        env.world = std::make_unique<World>(model_);
        env.task = std::make_unique<Task>(model_, options_.task);
        envs_.push_back(std::move(env));
    }
    observation_size_ = envs_.front().task->observation_size();
    PoolOptions pool_options;
    pool_options.num_threads = options_.num_threads;
    pool_options.renderer = options_.renderer;
    pool_ = std::make_unique<Pool>(model_, pool_options);
}

void EnvBatch::check_images(const uint8_t* images, size_t images_size) const {
    const size_t expected = checked_product({envs_.size(), static_cast<size_t>(options_.renderer.width),
                                             static_cast<size_t>(options_.renderer.height), 3}, "env images");
    if (!options_.images) {
        if (images || images_size)
            fail(SCP_ERR_INVALID_ARGUMENT, "env: images were not asked for when the pool was made (options.images)");
        return;
    }
    check_buffer(images, images_size, expected, "images");
}

void EnvBatch::start_episode(Env& env) {
    const uint64_t seed = episode_seed(env.seed, env.episode);
    if (!bank_) {
        env.task->reset(*env.world, seed);
    } else {
        const StartBank::Entry& entry = bank_->entry(bank_->index_of(seed), *env.world, *env.task);
        env.world->set_state(entry.state.data(), entry.state.size());
        env.task->begin(*env.world, entry.episode, seed);
    }
    env.ended = false;
}

void EnvBatch::draw_start_bank() {
    if (!bank_) fail(SCP_ERR_INVALID_ARGUMENT, "env: draw_start_bank needs a start bank (options.start_bank_size > 0)");
    pool_->for_each_world(bank_->size(), "start bank entry", [&](World& world, size_t index) {
        Task task(model_, options_.task);
        bank_->entry(index, world, task);
    });
}

void EnvBatch::compute_rewards(const double* achieved, const double* desired, size_t goal_values, double* rewards,
                              uint8_t* success, size_t count) const {
    if (options_.task.reward_type == RewardType::Shaped)
        fail(SCP_ERR_INVALID_ARGUMENT, "compute_reward: the shaped reward depends on more than the goals; make the "
                                       "environments with reward_type 'sparse' or 'dense'");
    const size_t expected = checked_product({count, kGoalSize}, "goals");
    if (count > 0) {
        check_buffer(achieved, goal_values, expected, "achieved goals");
        check_buffer(desired, goal_values, expected, "desired goals");
        check_buffer(rewards, count, count, "rewards");
    }
    goal_rewards(options_.task.reward_type, options_.task.success_radius, achieved, desired, count, rewards, success);
}

PhysicsCounters EnvBatch::physics_counters() const {
    PhysicsCounters total;
    for (const Env& env : envs_) total += env.world->physics_counters();
    return total;
}

void EnvBatch::task_objects(int32_t* out, size_t out_size) const {
    check_buffer(out, out_size, envs_.size(), "task objects");
    for (size_t e = 0; e < envs_.size(); ++e) out[e] = envs_[e].ready ? envs_[e].task->episode().object_body : 0;
}

void EnvBatch::reset_physics_counters() {
    for (Env& env : envs_) env.world->reset_physics_counters();
}

void EnvBatch::reset(const uint64_t* seeds, size_t seeds_size, double* observations, size_t observations_size,
                    uint8_t* images, size_t images_size) {
    if (seeds || seeds_size) {
        check_buffer(seeds, seeds_size, envs_.size(), "seeds");
    } else {
        for (size_t e = 0; e < envs_.size(); ++e)
            if (!envs_[e].ready)
                fail(SCP_ERR_INVALID_ARGUMENT, "env " + std::to_string(e) + ": a reset without seeds starts the next "
                                               "episode, and there was no first one (give seeds)");
    }
    check_buffer(observations, observations_size, checked_product({envs_.size(), observation_size_}, "observations"),
                 "observations");
    check_images(images, images_size);
    const size_t pixels = static_cast<size_t>(options_.renderer.width) * options_.renderer.height;
    pool_->for_each(envs_.size(), "env", [&](Renderer& renderer, size_t e) {
        Env& env = envs_[e];
        if (seeds) {
            env.seed = seeds[e];
            env.episode = 0;
        } else {
            ++env.episode;
        }
        start_episode(env);
        env.ready = true;
        env.task->observe(*env.world, observations + e * observation_size_, observation_size_);
        if (images) renderer.render(*env.world, images + e * pixels * 3, nullptr);
    });
}

void EnvBatch::step(const EnvStepSpec& s) {
    const size_t n = envs_.size(), actions = action_size();
    check_buffer(s.actions, s.actions_size, checked_product({n, actions}, "actions"), "actions");
    check_buffer(s.observations, s.observations_size, checked_product({n, observation_size_}, "observations"),
                 "observations");
    check_buffer(s.rewards, s.rewards_size, n, "rewards");
    check_buffer(s.terminated, s.terminated_size, n, "terminated");
    check_buffer(s.truncated, s.truncated_size, n, "truncated");
    check_buffer(s.success, s.success_size, n, "success");
    check_images(s.images, s.images_size);
    if (options_.autoreset == Autoreset::SameStep)
        check_buffer(s.final_observations, s.final_observations_size,
                     checked_product({n, observation_size_}, "final_observations"), "final_observations");
    else if (s.final_observations || s.final_observations_size)
        fail(SCP_ERR_INVALID_ARGUMENT, "env step: final_observations is for same-step auto-reset only");
    for (size_t e = 0; e < n; ++e)
        if (!envs_[e].ready) fail(SCP_ERR_INVALID_ARGUMENT, "env " + std::to_string(e) + ": step before reset");
    // Every action is checked before any environment moves, so a bad one leaves them all as they were.
    const size_t bad = first_bad_action(s.actions, n * actions);
    if (bad < n * actions)
        fail(SCP_ERR_INVALID_ARGUMENT, "env " + std::to_string(bad / actions) + ": action " +
                                           std::to_string(bad % actions) + " must be finite and in [-1, 1], got " +
                                           std::to_string(s.actions[bad]));
    const size_t pixels = static_cast<size_t>(options_.renderer.width) * options_.renderer.height;
    pool_->for_each(n, "env", [&](Renderer& renderer, size_t e) {
        Env& env = envs_[e];
        TaskStep result;
        if (env.ended) {
            ++env.episode;
            start_episode(env);
        } else {
            result = env.task->step(*env.world, s.actions + e * actions, actions);
            env.ended = result.terminated || result.truncated;
        }
        s.rewards[e] = result.reward;
        s.terminated[e] = result.terminated ? 1 : 0;
        s.truncated[e] = result.truncated ? 1 : 0;
        s.success[e] = result.success ? 1 : 0;
        if (env.ended && options_.autoreset == Autoreset::SameStep) {
            env.task->observe(*env.world, s.final_observations + e * observation_size_, observation_size_);
            ++env.episode;
            start_episode(env);
        }
        env.task->observe(*env.world, s.observations + e * observation_size_, observation_size_);
        if (s.images) renderer.render(*env.world, s.images + e * pixels * 3, nullptr);
    });
}

}  // namespace scp
