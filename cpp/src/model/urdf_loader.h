// Reads a URDF file (primitive geometry) into a RobotDesc; errors carry file and line.
#pragma once

#include <string>

#include "model/model.h"

namespace scp {

RobotDesc load_urdf(const std::string& path);

}  // namespace scp
