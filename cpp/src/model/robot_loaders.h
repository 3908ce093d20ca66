// The robot description formats a model reads, each by its own loader, chosen by the file's extension.
#pragma once

#include <string>

#include "model/model.h"

namespace scp {

struct RobotLoader {
    const char* extension;  // what the file name ends with, dot included: ".urdf"
    const char* format;     // the format's name in messages: "URDF"
    // weld_root: the root link is welded to the world even without a "world" link (pybullet's useFixedBase).
    RobotDesc (*load)(const std::string& path, bool weld_root);
};

int robot_loader_count();
// nullptr for an index outside [0, robot_loader_count()).
const RobotLoader* robot_loader_at(int index);
// The loader for path's extension; an unknown one is SCP_ERR_INVALID_ARGUMENT naming the known extensions.
const RobotLoader& robot_loader_for(const std::string& path);

}  // namespace scp
