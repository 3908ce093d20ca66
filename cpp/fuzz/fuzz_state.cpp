// libFuzzer target: state bytes into scp_world_set_state. First byte even: the bytes as they come (the header
// and checksum checks). Odd: the bytes become the payload of a state of this model with a valid header and
// checksum, as a hand-made or tool-edited state would be (the value checks, then the restore and one step).
#include <vector>

#include "fuzz_support.h"
#include "physics/world.h"

namespace {

struct Fixture {
    scp_model* model = nullptr;
    scp_world* world = nullptr;
    std::vector<uint8_t> good;

    Fixture() : model(scp::fuzz::fetch_in_the_apartment()) {
        if (scp_world_create(model, &world) != SCP_OK) std::abort();
        good.resize(scp_world_state_size(world));
        if (scp_world_get_state(world, good.data(), good.size()) != SCP_OK) std::abort();
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static Fixture fixture;
    if (size == 0) return 0;
    std::vector<uint8_t> state;
    if ((data[0] & 1) == 0) {
        state.assign(data + 1, data + size);
    } else {
        state = fixture.good;
        constexpr size_t kHeader = 32;
        const size_t payload = std::min(size - 1, state.size() - kHeader);
        std::memcpy(state.data() + kHeader, data + 1, payload);
        scp::World::reseal_state(state.data(), state.size());
    }
    const scp_status status = scp_world_set_state(fixture.world, state.data(), state.size());
    scp::fuzz::expect_message_on_failure(status);
    if (status == SCP_OK) {
        const std::vector<double> still(10, 0.0);
        scp::fuzz::expect_message_on_failure(scp_world_step(fixture.world, still.data(), still.size()));
    }
    // Every refusal must leave the world able to take a good state again.
    if (scp_world_set_state(fixture.world, fixture.good.data(), fixture.good.size()) != SCP_OK) std::abort();
    return 0;
}
