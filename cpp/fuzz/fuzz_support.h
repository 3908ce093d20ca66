// Shared by the libFuzzer targets: the assets folder, and a reader that turns fuzz bytes into values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "scpcore/scpcore.h"

namespace scp::fuzz {

// Where robots/ and scenes/ are; set at build time, overridable for a moved checkout.
inline std::string asset(const std::string& relative) {
    const char* root = std::getenv("SCPCORE_ASSETS");
    return std::string(root ? root : SCPCORE_ASSETS) + "/" + relative;
}

// Fetch in the apartment (or the part of it scene_content keeps), with steps_per_action given (0: the default);
// aborts if it does not load.
inline scp_model* fetch_in_the_apartment(int32_t steps_per_action = 0, int32_t scene_content = SCP_SCENE_ALL) {
    scp_model_options options;
    scp_model_options_default(&options);
    const std::string urdf = asset("robots/fetch.urdf");
    const std::string scene = asset("scenes/apartment.json");
    options.robot_path = urdf.c_str();
    options.scene_path = scene.c_str();
    if (steps_per_action > 0) options.steps_per_action = steps_per_action;
    options.scene_content = scene_content;
    scp_model* model = nullptr;
    if (scp_model_create(&options, &model) != SCP_OK) std::abort();
    return model;
}

// Consumes fuzz bytes from the front; past the end every value reads as zero.
class Bytes {
public:
    Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
    template <typename T>
    T take() {
        T value{};
        const size_t n = size_ < sizeof(T) ? size_ : sizeof(T);
        std::memcpy(&value, data_, n);
        data_ += n;
        size_ -= n;
        return value;
    }
    const uint8_t* rest() const { return data_; }
    size_t rest_size() const { return size_; }

private:
    const uint8_t* data_;
    size_t size_;
};

// A failed call must leave an error message; anything else is a finding.
inline void expect_message_on_failure(scp_status status) {
    if (status != SCP_OK && (!scp_last_error() || !*scp_last_error())) std::abort();
}

}  // namespace scp::fuzz
