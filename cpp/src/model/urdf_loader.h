// Reads a URDF file into a RobotDesc; errors carry file and line, and defaults it fills in for what the file
// leaves out are in RobotDesc::warnings.
#pragma once

#include <string>

#include "model/model.h"

namespace scp {

// What a continuous joint without <limit> gets (the URDF format makes <limit> optional for it): a wheel of 10 cm
// radius at 1 m/s, with the torque to push a 40 kg robot at 2.5 m/s^2 on it. Each use is a model warning.
constexpr double kDefaultContinuousVelocity = 10.0;  // rad/s
constexpr double kDefaultContinuousEffort = 100.0;   // N m

// weld_root: the root link is welded to the world even without a "world" link (pybullet's useFixedBase).
RobotDesc load_urdf(const std::string& path, bool weld_root = false);

}  // namespace scp
