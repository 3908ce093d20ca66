// Rendering: both backends start here and draw the scene; ids name what is seen; images are reproducible.
#include <set>

#include "render/renderer.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

struct Frame {
    std::vector<uint8_t> rgb;
    std::vector<int32_t> ids;
};

Frame render(Renderer& renderer, const World& world) {
    const size_t pixels = static_cast<size_t>(renderer.options().width) * renderer.options().height;
    Frame frame{std::vector<uint8_t>(pixels * 3), std::vector<int32_t>(pixels)};
    renderer.render(world, frame.rgb.data(), frame.ids.data());
    return frame;
}

size_t distinct_colours(const std::vector<uint8_t>& rgb) {
    std::set<uint32_t> colours;
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
    return colours.size();
}

class RenderBackends : public ::testing::TestWithParam<scp_gl_backend> {};

}  // namespace

TEST_P(RenderBackends, DrawsANonBlankViewOfTheApartment) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(5, SamplerOptions());
    RendererOptions options;
    options.backend = GetParam();
    Renderer renderer(model, options);
    EXPECT_EQ(renderer.backend(), GetParam());
    const Frame frame = render(renderer, world);
    EXPECT_GT(distinct_colours(frame.rgb), 50u);
    std::set<int32_t> seen(frame.ids.begin(), frame.ids.end());
    EXPECT_GE(seen.size(), 3u);
    EXPECT_TRUE(seen.count(body(*model, "floor")));
}

TEST_P(RenderBackends, TheSameStateGivesTheSameImageBytes) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    World world(model);
    world.sample_start(6, SamplerOptions());
    const std::vector<uint8_t> start = state_of(world);
    RendererOptions options;
    options.backend = GetParam();
    Renderer renderer(model, options);
    const Frame first = render(renderer, world);
    play(world, 0, 1.0, 5);
    const Frame moved = render(renderer, world);
    EXPECT_NE(first.rgb, moved.rgb);
    world.set_state(start.data(), start.size());
    Renderer another(model, options);
    EXPECT_EQ(render(another, world).rgb, first.rgb);
    EXPECT_EQ(render(renderer, world).rgb, first.rgb);
}

TEST_P(RenderBackends, BodyIdsNameTheArmLinksAndTheObjectInView) {
    TempFile scene(".json", table_scene_json());
    auto model = make_model(asset("robots/fetch.urdf"), scene.path());
    World world(model);
    RendererOptions options;
    options.backend = GetParam();
    Renderer renderer(model, options);
    const Frame frame = render(renderer, world);
    std::set<int32_t> seen(frame.ids.begin(), frame.ids.end());
    EXPECT_TRUE(seen.count(body(*model, "table")));
    EXPECT_TRUE(seen.count(body(*model, "box")));
    EXPECT_TRUE(seen.count(body(*model, "cup")));
    EXPECT_TRUE(seen.count(body(*model, "gripper_link")));
    EXPECT_TRUE(seen.count(body(*model, "wrist_flex_link")));
    EXPECT_FALSE(seen.count(body(*model, "head_tilt_link"))) << "the camera must not see the inside of its head";
}

INSTANTIATE_TEST_SUITE_P(Backends, RenderBackends, ::testing::Values(SCP_GL_EGL, SCP_GL_OSMESA),
                         [](const auto& param_info) { return param_info.param == SCP_GL_EGL ? "egl" : "osmesa"; });

TEST(Render, BadSizesAreRejected) {
    auto model = make_model(asset("robots/fetch.urdf"), "");
    RendererOptions options;
    options.width = 0;
    EXPECT_NE(error_message([&] { Renderer renderer(model, options); }).find("width and height"), std::string::npos);
}
