// libFuzzer target: batch specs into scp_pool_run. The bytes choose the experiment count, length, start
// indices, DOFs, values (any double, NaN and infinities included) and permutations (any int32), and may make
// any declared size disagree with its array, as a caller's mistake would. The arrays themselves are always as
// long as the counts the bytes chose, so every read the library is allowed to do is in bounds.
#include <vector>

#include "fuzz_support.h"

namespace {

struct Fixture {
    scp_model* model = nullptr;
    scp_pool* pool = nullptr;
    std::vector<uint8_t> starts;
    size_t state_size = 0;
    int32_t dofs = 0;
    int32_t objects = 0;

    Fixture() : model(scp::fuzz::fetch_in_the_apartment(2)) {  // 2 steps per action: many executions per second
        scp_model_info info;
        if (scp_model_get_info(model, &info) != SCP_OK) std::abort();
        state_size = info.state_size;
        dofs = info.dof_count;
        objects = info.object_count;
        scp_pool_options pool_options;
        scp_pool_options_default(&pool_options);
        pool_options.num_threads = 1;
        pool_options.renderer.width = pool_options.renderer.height = 8;
        if (scp_pool_create(model, &pool_options, &pool) != SCP_OK) std::abort();
        const uint64_t seeds[2] = {1, 2};
        starts.resize(2 * state_size);
        scp_sampler_options sampler;
        scp_sampler_options_default(&sampler);
        if (scp_pool_sample_starts(pool, seeds, 2, &sampler, starts.data(), starts.size()) != SCP_OK) std::abort();
    }
};

// The first byte chooses a batch that is well-formed in everything but its values (even), so that the fuzzer
// reaches whole runs easily, or one where any field may be a caller's mistake (odd), each with odds 1 in 8.
class Choices {
public:
    explicit Choices(scp::fuzz::Bytes& in) : in_(in), mistakes_(in.take<uint8_t>() & 1) {}
    bool mistake() { return mistakes_ && in_.take<uint8_t>() % 8 == 0; }
    // Usually the right size; sometimes off by one or wildly wrong.
    size_t size(size_t right) {
        if (!mistake()) return right;
        switch (in_.take<uint8_t>() % 3) {
            case 0: return right + 1;
            case 1: return right == 0 ? 0 : right - 1;
            default: return in_.take<uint64_t>();
        }
    }

private:
    scp::fuzz::Bytes& in_;
    bool mistakes_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static Fixture fixture;
    scp::fuzz::Bytes in(data, size);
    Choices choose(in);
    const size_t count = in.take<uint8_t>() % 4;  // 0 is a bad batch too
    const int32_t length = static_cast<int32_t>(in.take<uint8_t>() % 5);
    const size_t start_count = 1 + in.take<uint8_t>() % 2;
    const size_t cells = count * static_cast<size_t>(length);
    std::vector<int32_t> start_index(count), dofs(count), permutations(cells);
    std::vector<double> values(cells);
    for (size_t i = 0; i < count; ++i) {
        start_index[i] = choose.mistake() ? in.take<int32_t>() : static_cast<int32_t>(in.take<uint8_t>() % start_count);
        dofs[i] = choose.mistake() ? in.take<int32_t>() : static_cast<int32_t>(in.take<uint8_t>() % fixture.dofs);
        const int32_t shift = in.take<uint8_t>();  // a rotation: a permutation whatever the shift
        for (int32_t k = 0; k < length; ++k) {
            const size_t cell = i * static_cast<size_t>(length) + static_cast<size_t>(k);
            values[cell] = choose.mistake() ? in.take<double>() : (in.take<uint8_t>() / 127.5 - 1.0);
            permutations[cell] = choose.mistake() ? in.take<int32_t>() : (k + shift) % length;
        }
    }
    const size_t branches = 2 * count;
    std::vector<uint8_t> images(branches * 8 * 8 * 3), states(branches * fixture.state_size), reached(branches);
    std::vector<int32_t> body_ids(branches * 8 * 8);
    std::vector<double> base(branches * 7), object_poses(branches * static_cast<size_t>(fixture.objects) * 7),
        joints(branches * static_cast<size_t>(fixture.dofs));
    std::vector<int32_t> contact_counts(branches);
    const int32_t capacity = in.take<uint8_t>() % 4;
    std::vector<scp_contact> contacts(branches * static_cast<size_t>(capacity));
    std::vector<uint8_t> saturated(branches);

    scp_batch batch{};
    batch.experiment_count = count;
    batch.start_states = fixture.starts.data();
    batch.start_states_size = choose.size(start_count * fixture.state_size);
    batch.start_count = start_count;
    batch.state_size = choose.mistake() ? fixture.state_size - 8 : fixture.state_size;
    batch.start_index = start_index.data();
    batch.start_index_size = choose.size(count);
    batch.dofs = dofs.data();
    batch.dofs_size = choose.size(count);
    batch.length = length;
    batch.values = values.data();
    batch.values_size = choose.size(cells);
    batch.permutations = permutations.data();
    batch.permutations_size = choose.size(cells);
    batch.images = images.data();
    batch.images_size = choose.size(images.size());
    batch.body_ids = body_ids.data();
    batch.body_ids_size = choose.size(body_ids.size());
    batch.final_states = states.data();
    batch.final_states_size = choose.size(states.size());
    batch.base_poses = base.data();
    batch.base_poses_size = choose.size(base.size());
    batch.object_poses = object_poses.data();
    batch.object_poses_size = choose.size(object_poses.size());
    batch.joint_positions = joints.data();
    batch.joint_positions_size = choose.size(joints.size());
    batch.reached_limit = reached.data();
    batch.reached_limit_size = choose.size(reached.size());
    const int32_t settle = in.take<int32_t>();  // out of range is refused; in range, kept short for speed
    batch.settle_steps = choose.mistake() ? settle : std::abs(settle % 16);
    batch.contacts_per_branch = capacity;
    batch.contacts = contacts.data();
    batch.contacts_size = choose.size(contacts.size());
    batch.contact_counts = contact_counts.data();
    batch.contact_counts_size = choose.size(contact_counts.size());
    batch.effort_saturated = saturated.data();
    batch.effort_saturated_size = choose.size(saturated.size());
    // A declared size may exceed its array only when the library must refuse it: the sizes above that were made
    // larger than the arrays are never the right ones, so an accepted batch has read nothing out of bounds.
    scp::fuzz::expect_message_on_failure(scp_pool_run(fixture.pool, &batch));
    return 0;
}
