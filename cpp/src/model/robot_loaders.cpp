#include "model/robot_loaders.h"

#include <iterator>

#include "common/error.h"
#include "model/urdf_loader.h"

namespace scp {
namespace {

// One entry per format, its loader in model/<format>_loader.cpp.
const RobotLoader kLoaders[] = {{".urdf", "URDF", load_urdf}};

bool ends_with(const std::string& text, const std::string& end) {
    return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

}  // namespace

int robot_loader_count() { return static_cast<int>(std::size(kLoaders)); }

const RobotLoader* robot_loader_at(int index) {
    return index >= 0 && index < robot_loader_count() ? &kLoaders[index] : nullptr;
}

const RobotLoader& robot_loader_for(const std::string& path) {
    std::string known;
    for (const RobotLoader& loader : kLoaders) {
        if (ends_with(path, loader.extension)) return loader;
        known += (known.empty() ? "" : ", ") + std::string(loader.extension);
    }
    fail(SCP_ERR_INVALID_ARGUMENT, "robot file '" + path + "': no loader for its extension (known: " + known + ")");
}

}  // namespace scp
