// Bit-exact determinism: the same state and actions give the same state bytes, whatever ran before and in
// whichever world of the same model. Scenarios include contacts (arm pushing a box, base bumping a table).
#include "common/random.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

std::vector<uint8_t> play_sequence(World& world, int dof_index, const std::vector<double>& values) {
    for (double value : values) play(world, dof_index, value, 1);
    return state_of(world);
}

std::vector<double> random_sequence(uint64_t seed, int length) {
    Random random(seed);
    std::vector<double> values;
    for (int i = 0; i < length; ++i) values.push_back(random.uniform(-1.0, 1.0));
    return values;
}

void scramble(World& world, uint64_t seed, int actions) {
    Random random(seed);
    std::vector<double> a(world.model().dof_joints.size());
    for (int i = 0; i < actions; ++i) {
        for (double& value : a) value = random.uniform(-1.0, 1.0);
        world.step(a.data(), a.size());
    }
}

}  // namespace

TEST(Determinism, RestoreThenReplayIsBitIdenticalWhileTheArmPushesABox) {
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path());
    World world(model);
    const std::vector<uint8_t> start = state_of(world);
    const int pan = dof(*model, "shoulder_pan_joint");
    const std::vector<double> sweep = {1.0, 1.0, 0.8, 1.0, -0.3, 1.0, 1.0, 0.5};
    const std::vector<uint8_t> first = play_sequence(world, pan, sweep);
    const int box = body(*model, "box");
    ASSERT_GT((world.body_pose(box).translation() - Eigen::Vector3d(0.85, 0.35, 0.75)).norm(), 0.02)
        << "the sweep must push the box for this test to mean anything";
    scramble(world, 11, 40);
    world.set_state(start.data(), start.size());
    EXPECT_EQ(play_sequence(world, pan, sweep), first);
}

TEST(Determinism, BaseBumpingFurnitureReplaysIdenticallyInASecondWorld) {
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path());
    World world(model);
    std::vector<double> drive(model->dof_joints.size(), 0.0);
    drive[dof(*model, "r_wheel_joint")] = 1.0;
    drive[dof(*model, "l_wheel_joint")] = 0.9;
    const std::vector<uint8_t> start = state_of(world);
    bool bumped = false;
    auto run = [&](World& w) {
        for (int i = 0; i < 12; ++i) {
            w.step(drive.data(), drive.size());
            for (const auto& [a, b] : w.contacts())
                bumped = bumped || (a <= static_cast<int>(model->robot.links.size()) && b == body(*model, "table"));
        }
        return state_of(w);
    };
    const std::vector<uint8_t> first = run(world);
    EXPECT_TRUE(bumped) << "the robot must hit the table for this test to mean anything";

    World second(model);
    scramble(second, 5, 10);
    second.set_state(start.data(), start.size());
    EXPECT_EQ(run(second), first);
}

TEST(Determinism, ContinuingAfterGetStateEqualsRestoringThatState) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World live(model);
    live.sample_start(21, SamplerOptions());
    scramble(live, 2, 15);
    const std::vector<uint8_t> middle = state_of(live);
    const std::vector<double> sequence = random_sequence(4, 10);
    const std::vector<uint8_t> continued = play_sequence(live, 4, sequence);

    World restored(model);
    restored.set_state(middle.data(), middle.size());
    EXPECT_EQ(play_sequence(restored, 4, sequence), continued);
}

TEST(Determinism, LongHistoriesAndSleepingObjectsDoNotLeakIntoReplays) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    SamplerOptions options;
    options.settle_s = 3.0;  // long enough for resting objects to fall asleep before the snapshot
    world.sample_start(8, options);
    const std::vector<uint8_t> start = state_of(world);
    const std::vector<double> sequence = random_sequence(9, 10);
    const std::vector<uint8_t> first = play_sequence(world, 0, sequence);
    scramble(world, 3, 200);  // 20 s of random motion: contacts, sleeping and waking objects
    world.set_state(start.data(), start.size());
    EXPECT_EQ(play_sequence(world, 0, sequence), first);
}

TEST(Determinism, TheSameSeedGivesTheSameStartState) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World a(model), b(model);
    scramble(b, 1, 5);
    a.sample_start(42, SamplerOptions());
    b.sample_start(42, SamplerOptions());
    EXPECT_EQ(state_of(a), state_of(b));
    b.sample_start(43, SamplerOptions());
    EXPECT_NE(state_of(a), state_of(b));
}

TEST(Determinism, BadStatesAreRefusedAndLeaveTheWorldAsItWas) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    auto other = make_model(asset("robots/fetch.urdf"), "");
    World world(model), elsewhere(other);
    const std::vector<uint8_t> good = state_of(world);
    std::vector<uint8_t> truncated(good.begin(), good.end() - 8);
    EXPECT_NE(error_message([&] { world.set_state(truncated.data(), truncated.size()); }).find("expected"),
              std::string::npos);
    const std::vector<uint8_t> foreign = state_of(elsewhere);
    EXPECT_NE(error_message([&] { world.set_state(foreign.data(), foreign.size()); }).find("another model"),
              std::string::npos);
    std::vector<uint8_t> corrupt = good;
    const double nan = std::nan("");
    std::memcpy(corrupt.data() + kStateHeaderBytes + 8, &nan, 8);
    EXPECT_NE(error_message([&] { world.set_state(corrupt.data(), corrupt.size()); }).find("checksum"),
              std::string::npos);
    World::reseal_state(corrupt.data(), corrupt.size());  // a hand-made state: the checksum fits, the value not
    EXPECT_NE(error_message([&] { world.set_state(corrupt.data(), corrupt.size()); }).find("not finite"),
              std::string::npos);
    EXPECT_EQ(state_of(world), good);
}

namespace {

// A state with one payload value replaced and the checksum resealed, as a tool that edits states would make.
std::vector<uint8_t> edited(std::vector<uint8_t> state, size_t value_index, double value) {
    std::memcpy(state.data() + kStateHeaderBytes + 8 * value_index, &value, 8);
    World::reseal_state(state.data(), state.size());
    return state;
}

}  // namespace

TEST(Determinism, RandomlyMutatedStatesAreAllRefusedByTheirChecksum) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(3, SamplerOptions());
    const std::vector<uint8_t> good = state_of(world);
    Random random(17);
    int accepted = 0;
    const int trials = 300;
    for (int t = 0; t < trials; ++t) {
        std::vector<uint8_t> mutated = good;
        const size_t at = kStateHeaderBytes + random.below(good.size() - kStateHeaderBytes);
        mutated[at] ^= static_cast<uint8_t>(1 + random.below(255));  // a byte that really changes
        if (error_message([&] { world.check_state(mutated.data(), mutated.size()); }).empty()) ++accepted;
    }
    EXPECT_EQ(accepted, 0) << "of " << trials;  // before the checksum about a third were accepted
}

TEST(Determinism, HandMadeStatesWithImpossibleValuesAreRefusedNamingTheValue) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(3, SamplerOptions());
    const std::vector<uint8_t> good = state_of(world);
    const size_t values = (good.size() - kStateHeaderBytes) / 8;
    const size_t first_object = values - 38 * model->object_elements.size();  // 38 values per object
    auto refused = [&](const std::vector<uint8_t>& state) {
        return error_message([&] { world.set_state(state.data(), state.size()); });
    };
    EXPECT_NE(refused(edited(good, 0, -1.0)).find("time"), std::string::npos);
    EXPECT_NE(refused(edited(good, 12, 1e6)).find("base velocity"), std::string::npos);
    // Activation state far outside int's range: undefined behaviour if cast before the range check.
    EXPECT_NE(refused(edited(good, first_object + 36, 1e300)).find("activation state"), std::string::npos);
    EXPECT_NE(refused(edited(good, first_object + 36, 2.5)).find("activation state"), std::string::npos);
    // A reflection: the object's basis with one row negated is orthonormal, with determinant -1.
    std::vector<uint8_t> mirrored = good;
    for (size_t k = 0; k < 3; ++k) {
        double entry = 0.0;
        std::memcpy(&entry, good.data() + kStateHeaderBytes + 8 * (first_object + k), 8);
        mirrored = edited(mirrored, first_object + k, -entry);
    }
    EXPECT_NE(refused(mirrored).find("reflection"), std::string::npos);
    EXPECT_EQ(state_of(world), good);  // every refusal left the world as it was
}
