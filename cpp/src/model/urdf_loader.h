// Reads a URDF file (primitive geometry) into a RobotDesc; errors carry file and line.
#pragma once

#include <string>

#include "model/model.h"

namespace scp {

// weld_root: the root link is welded to the world even without a "world" link (pybullet's useFixedBase).
RobotDesc load_urdf(const std::string& path, bool weld_root = false);

}  // namespace scp
