#include "envs/start_bank.h"

#include <string>

#include "common/error.h"
#include "common/random.h"
#include "envs/env_batch.h"

namespace scp {

StartBank::StartBank(size_t size, uint64_t seed) : size_(size), seed_(seed), slots_(new Slot[size]) {
    if (size == 0 || size > (1u << 20))
        fail(SCP_ERR_INVALID_ARGUMENT, "start bank: size must lie in [1, 1048576], got " + std::to_string(size));
}

uint64_t StartBank::entry_seed(size_t index) const { return episode_seed(seed_ + index, 0); }

size_t StartBank::index_of(uint64_t episode_seed_value) const {
    Random random(episode_seed_value ^ 0x2545F4914F6CDD1DULL);
    return static_cast<size_t>(random.next_u64() % size_);
}

const StartBank::Entry& StartBank::entry(size_t index, World& world, Task& task) {
    Slot& slot = slots_[index];
    std::call_once(slot.drawn, [&] {
        task.reset(world, entry_seed(index));
        slot.entry.state.resize(world.state_size());
        world.get_state(slot.entry.state.data(), slot.entry.state.size());
        slot.entry.episode = task.episode();
    });
    return slot.entry;
}

}  // namespace scp
