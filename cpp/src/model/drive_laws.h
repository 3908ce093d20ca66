// The drives' control laws: what each joint's motor is told in one physics step, from its joint's limits, its
// command and the drive's state (the position it tracks and its reference velocity, both part of the world state).
// Pure functions of their arguments, beside the drive descriptions they read (model/drives.h); the world applies
// the commands to its motors (physics/world.cpp).
#pragma once

#include <vector>

#include "model/model.h"
#include "model/row_constants.h"

namespace scp {

// Motors track the integral of their velocity target (so a joint told to hold still does not creep under
// gravity): velocity goal = target + tracking_gain(dt) * (tracked - q) / dt, the lag taken back with the time
// constant kTrackingTimeConstant whatever the step (0.2 of it per step at 1/240 s, the gain of 0.21 and before).
// The tracked position stays within max_velocity * kTrackingWindow of q so a blocked joint does not wind up and
// lunge when released.
constexpr double kTrackingTimeConstant = 1.0 / 60.0;  // s
constexpr double kTrackingWindow = 0.05;              // s
inline double tracking_gain(double dt) { return error_reduction(dt, kTrackingTimeConstant); }

// What a joint motor is set to for one physics step: a position target with its gain, and a velocity target
// (gain 1).
struct MotorCommand {
    double position_target = 0.0;
    double position_gain = 0.0;
    double velocity_target = 0.0;
};

// A drive's state: the position it tracks (velocity actions: the integral of its targets within a bounded lag;
// position actions: the commanded position) and its reference velocity.
struct DriveState {
    double tracked_position = 0.0;
    double velocity = 0.0;
};

// Largest lag behind the commanded position that a drive keeps (and later makes up).
double tracking_window(const RobotJoint& joint);

// pybullet's VELOCITY_CONTROL (the paper profile): the velocity target alone, no position term.
MotorCommand velocity_only_law(double q, double target);

// A trajectory controller (the real arm's and torso's): its reference reaches the commanded velocity at the
// acceleration limit, braking in time for the joint limits, and the joint tracks the reference's position with
// the velocity fed forward; the reference waits for a joint that is held back rather than winding up.
MotorCommand trajectory_law(const RobotJoint& joint, double target, double q, double dt, DriveState& drive);

// A position servo (position actions): the drive heads for the commanded position, however far behind it is,
// never faster than the velocity limit (an acceleration-limited drive also brakes in time to stop there).
MotorCommand position_servo_law(const RobotJoint& joint, double q, double dt, DriveState& drive);

// Velocity actions (urdf, and real's velocity drives): the target, with the held position tracked against creep;
// an acceleration-limited drive runs at a velocity that changes by at most its acceleration a second.
MotorCommand velocity_tracking_law(const RobotJoint& joint, double target, double q, double dt, DriveState& drive);

// The diff-drive controller's command filter (real): the wheel targets read as a twist, clamped, then each of its
// parts moved towards the command by at most its acceleration limit; the wheels' reference velocities (their
// drive velocities) become that twist, so it needs no state of its own.
void base_twist_law(const DiffDriveBase& base, double dt, const std::vector<double>& targets,
                    std::vector<double>& drive_velocities);

}  // namespace scp
