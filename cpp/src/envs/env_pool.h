// N task environments (vector environment) stepped in one call on the pool's worker threads, EnvPool-style:
// caller buffers in and out, per-environment seeds, and gymnasium's next-step auto-reset (an environment whose
// episode ended is reset by the next step call, which returns its first observation with reward 0). Each
// environment depends only on its seed and actions, so results are the bytes of N environments stepped alone.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "batch/pool.h"
#include "envs/task.h"
#include "physics/world.h"

namespace scp {

// When an environment whose episode ended is reset: by the next step call (gymnasium's vector default), or by the
// step that ended it, which then returns the new episode's first observation and the last one apart
// (stable-baselines3's and EnvPool's convention).
enum class Autoreset { NextStep, SameStep };

struct EnvPoolOptions {
    TaskOptions task = default_task_options();
    Autoreset autoreset = Autoreset::NextStep;
    int num_threads = 0;
    RendererOptions renderer;
    bool images = false;  // observations include the camera image
};

// One step's buffers; sizes are element counts. images only with EnvPoolOptions::images.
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

class EnvPool {
public:
    EnvPool(std::shared_ptr<const Model> model, const EnvPoolOptions& options, size_t count);

    size_t count() const { return envs_.size(); }
    size_t observation_size() const { return observation_size_; }
    size_t action_size() const { return options_.task.dofs.size(); }
    const EnvPoolOptions& options() const { return options_; }
    int thread_count() const { return pool_->thread_count(); }

    // seeds[count]; observations[count * observation_size]; images[count * h * w * 3] or null.
    void reset(const uint64_t* seeds, size_t seeds_size, double* observations, size_t observations_size,
               uint8_t* images, size_t images_size);
    void step(const EnvStepSpec& spec);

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

    std::shared_ptr<const Model> model_;
    EnvPoolOptions options_;
    size_t observation_size_ = 0;
    std::vector<Env> envs_;
    std::unique_ptr<Pool> pool_;
};

}  // namespace scp
