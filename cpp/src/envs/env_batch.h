// N task environments (vector environment) stepped in one call on the pool's worker threads, as sail-sg/envpool does
// it: caller buffers in and out, per-environment seeds, and gymnasium's next-step auto-reset (an environment whose
// episode ended is reset by the next step call, which returns its first observation with reward 0). Each environment
// depends only on its seed and actions, so results are the bytes of N environments stepped alone.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "batch/pool.h"
#include "envs/start_bank.h"
#include "envs/task.h"
#include "physics/world.h"

namespace scp {

// When an environment whose episode ended is reset: by the next step call (gymnasium's vector default), or by the
// step that ended it, which then returns the new episode's first observation and the last one apart
// (stable-baselines3's and sail-sg/envpool's convention).
enum class Autoreset { NextStep, SameStep };

struct EnvBatchOptions {
    TaskOptions task = default_task_options();
    Autoreset autoreset = Autoreset::NextStep;
    int num_threads = 0;
    RendererOptions renderer;
    bool images = false;  // observations include the camera image
    // 0: every episode draws a fresh start (a sampled state and its settle). B > 0: episodes start from a bank of B
    // starts, entry j being the fresh start of an environment seeded start_bank_seed + j, each episode picking an
    // entry from its episode seed and drawing its goal afresh from it; a reset then costs a restore.
    size_t start_bank_size = 0;
    uint64_t start_bank_seed = 0;
};

// One step's buffers; sizes are element counts. images only with EnvBatchOptions::images.
struct EnvStepSpec {
    const double* actions = nullptr;   // [count * action_size]
    size_t actions_size = 0;
    double* observations = nullptr;    // [count * observation_size]
    size_t observations_size = 0;
    double* rewards = nullptr;         // [count]
    size_t rewards_size = 0;
    uint8_t* terminated = nullptr;     // [count]
    size_t terminated_size = 0;
    uint8_t* truncated = nullptr;      // [count]
    size_t truncated_size = 0;
    uint8_t* success = nullptr;        // [count]
    size_t success_size = 0;
    uint8_t* images = nullptr;         // [count * height * width * 3] or null
    size_t images_size = 0;
    double* final_observations = nullptr;  // [count * observation_size], same-step auto-reset only: the last
    size_t final_observations_size = 0;    // observation of an episode that ended in this step (others untouched)
};

// The seed of an environment's episode k (0 at reset): what its start state and goal are drawn from.
uint64_t episode_seed(uint64_t seed, uint64_t episode);

class EnvBatch {
public:
    EnvBatch(std::shared_ptr<const Model> model, const EnvBatchOptions& options, size_t count);

    size_t count() const { return envs_.size(); }
    // The observation layout (envs/task.h), the same for every environment of the pool.
    const Task& layout() const { return *envs_.front().task; }
    size_t observation_size() const { return observation_size_; }
    size_t action_size() const { return options_.task.dofs.size(); }
    const EnvBatchOptions& options() const { return options_; }
    int thread_count() const { return pool_->thread_count(); }

    // seeds[count]: episode 0 of each seed; seeds null (seeds_size 0): each environment's next episode of the seed
    // it has (what an auto-reset would start). observations[count * observation_size]; images[count*h*w*3] or null.
    void reset(const uint64_t* seeds, size_t seeds_size, double* observations, size_t observations_size,
               uint8_t* images, size_t images_size);
    void step(const EnvStepSpec& spec);
    // Draws every entry of the start bank not drawn yet, on the pool's threads (otherwise each is drawn when an
    // episode first picks it); the environments are left as they are. Refused without a bank.
    void draw_start_bank();
    // The goal-conditioned reward and success of count (achieved, desired) pairs (kGoalSize doubles each), as a
    // step computes them; refused under the shaped reward, which depends on more than the goals.
    void compute_rewards(const double* achieved, const double* desired, size_t goal_values, double* rewards,
                         uint8_t* success, size_t count) const;
    // The environments' worlds' physics counters, summed (start-bank draws on the pool's workers not counted), so
    // that a caller can tell the physics from the rest of a step (observations, rewards, resets).
    PhysicsCounters physics_counters() const;
    void reset_physics_counters();
    // out[count]: each environment's task object in its current episode (a body id; 0 before its first reset).
    void task_objects(int32_t* out, size_t out_size) const;

private:
    struct Env {
        std::unique_ptr<World> world;
        std::unique_ptr<Task> task;
        uint64_t seed = 0;
        uint64_t episode = 0;
        bool ended = false;  // the last step ended the episode: the next one resets
        bool ready = false;  // reset at least once
    };

    void check_images(const uint8_t* images, size_t images_size) const;
    // Starts env's episode env.episode of env.seed: a fresh draw, or a bank entry and a fresh goal.
    void start_episode(Env& env);

    std::shared_ptr<const Model> model_;
    EnvBatchOptions options_;
    size_t observation_size_ = 0;
    std::vector<Env> envs_;
    std::unique_ptr<StartBank> bank_;
    std::unique_ptr<Pool> pool_;
};

}  // namespace scp
