// libFuzzer target: URDF and scene text into model loading (scp_model_create). First byte even: the rest is a
// URDF, loaded on a bare floor. Odd: the rest is a scene file, loaded with Fetch. A loaded model also gets a
// world that takes one step.
#include <unistd.h>

#include <cstdio>
#include <vector>

#include "fuzz_support.h"

namespace {

std::string write_temporary(const uint8_t* data, size_t size, const char* suffix) {
    const std::string path = "/tmp/scpcore_fuzz_" + std::to_string(getpid()) + suffix;
    FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) std::abort();
    std::fwrite(data, 1, size, file);
    std::fclose(file);
    return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    const bool scene_text = data[0] & 1;
    const std::string path = write_temporary(data + 1, size - 1, scene_text ? ".json" : ".urdf");
    const std::string fetch = scp::fuzz::asset("robots/fetch.urdf");
    scp_model_options options;
    scp_model_options_default(&options);
    options.robot_path = scene_text ? fetch.c_str() : path.c_str();
    options.scene_path = scene_text ? path.c_str() : nullptr;
    // camera_link stays the default "eyes": the seed URDFs have such a link, so mutants reach the physics.
    scp_model* model = nullptr;
    const scp_status status = scp_model_create(&options, &model);
    scp::fuzz::expect_message_on_failure(status);
    if (status == SCP_OK) {
        scp_world* world = nullptr;
        if (scp_world_create(model, &world) == SCP_OK) {
            scp_model_info info;
            if (scp_model_get_info(model, &info) != SCP_OK) std::abort();
            const std::vector<double> still(static_cast<size_t>(info.dof_count), 0.0);
            scp::fuzz::expect_message_on_failure(scp_world_step(world, still.data(), still.size()));
        }
        scp_world_free(world);
    }
    scp_model_free(model);
    std::remove(path.c_str());
    return 0;
}
