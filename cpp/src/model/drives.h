// Drive profiles (scp_drive_profile): how the robot's joints are driven, from the robot file alone (urdf), as the
// simulator the SCP paper used drove them (paper), or as the real robot's controllers do (real). The last two read
// the robot's drive description, "<robot file stem>.drives.json" beside it (docs/drives.md).
#pragma once

#include <string>
#include <vector>

#include "scpcore/scpcore.h"

namespace scp {

struct RobotDesc;

// pybullet's setJointMotorControl2 force when none is given (examples/pybullet/pybullet.c): the simulator the
// paper used never gave one.
constexpr double kPybulletDefaultForce = 100000.0;

enum class DriveMode {
    Velocity,    // a velocity target (urdf, real: with the held position tracked against creep)
    Trajectory,  // real: an acceleration-limited reference trajectory, tracked with velocity feed-forward
};

// A differential-drive base as its controller drives it: wheel commands read as a twist (linear x, angular z),
// clamped and slew-limited, then turned back into wheel velocities.
struct DiffDriveBase {
    int left_joint = -1;   // robot joint indices; -1: no such base
    int right_joint = -1;
    double wheel_radius = 0.0;         // m, as the controller is configured
    double track = 0.0;                // m between the wheels
    double max_linear_velocity = 0.0;  // m/s
    double max_angular_velocity = 0.0; // rad/s
    double max_linear_acceleration = 0.0;   // m/s^2
    double max_angular_acceleration = 0.0;  // rad/s^2
    bool present() const { return left_joint >= 0; }
};

struct DriveSetup {
    scp_drive_profile profile = SCP_DRIVES_URDF;
    std::string description_text;  // its text (hashed into the fingerprint)
    std::string variant;           // paper: the robot variant named by the description, "" for none
    std::vector<DriveMode> modes;  // per robot joint
    DiffDriveBase base;
    std::vector<std::string> notes;  // the description's sources and assumptions for the profile
    // paper: no position term (pybullet's VELOCITY_CONTROL has positionGain 0).
    bool velocity_only() const { return profile == SCP_DRIVES_PAPER; }
};

// "urdf", "paper", "real".
const char* drive_profile_name(scp_drive_profile profile);

// Where a robot file's drive description is: its path with the extension replaced by ".drives.json".
std::string drive_description_path(const std::string& robot_path);

// Applies the profile to the loaded robot (the variant's masses and limits, the profile's efforts, velocity and
// acceleration limits) and returns what the world needs to drive it. Fails naming the choices where the robot
// has no description the profile needs. action_interface: real takes velocity actions only.
DriveSetup apply_drive_profile(RobotDesc& robot, scp_drive_profile profile, const std::string& robot_path,
                               scp_action_interface action_interface);

}  // namespace scp
