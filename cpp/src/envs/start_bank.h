// A bank of episode starts: `size` start states drawn once, each exactly as a fresh reset would draw it, kept as
// state bytes with its episode and restored when an episode picks it. A reset then costs a restore instead of a
// sampled start and its settle. Entries are drawn on first use (on whichever thread needs one first); an entry
// depends only on the bank's seed and its index, so which thread draws it never shows.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "envs/task.h"
#include "physics/world.h"

namespace scp {

class StartBank {
public:
    struct Entry {
        std::vector<uint8_t> state;
        Episode episode;
    };

    StartBank(size_t size, uint64_t seed);

    size_t size() const { return size_; }
    // The seed whose fresh reset entry index is: the first episode of an environment seeded seed + index.
    uint64_t entry_seed(size_t index) const;
    // The entry an episode drawn from episode_seed starts from: uniform over the bank.
    size_t index_of(uint64_t episode_seed) const;
    // Entry index, drawn with world and task if no thread has drawn it yet (world is then left in its start).
    const Entry& entry(size_t index, World& world, Task& task);

private:
    struct Slot {
        std::once_flag drawn;
        Entry entry;
    };

    size_t size_;
    uint64_t seed_;
    std::unique_ptr<Slot[]> slots_;
};

}  // namespace scp
