#include "model/drive_laws.h"

#include <algorithm>
#include <cmath>

namespace scp {

namespace {

// The velocity, within what lets a drive accelerating at most a stop at the joint's limits from position.
double braked_for_limits(const RobotJoint& joint, double a, double velocity, double position) {
    if (!joint.has_limits) return velocity;
    return std::clamp(velocity, -std::sqrt(2.0 * a * std::max(0.0, position - joint.lower)),
                      std::sqrt(2.0 * a * std::max(0.0, joint.upper - position)));
}

// Velocity an acceleration-limited drive runs at next: the target plus a catch-up towards the commanded
// position (proportional near it, never faster than it can brake), within the velocity limit, slowing down in
// time for the joint limits, and no more than max_acceleration * dt away from the drive's previous velocity
// (its own reference, not the measured one: the solver may leave the joint a little off it, and the catch-up
// on the measured position makes that good).
double limited_drive_velocity(const RobotJoint& joint, double target, double lag, double q, double previous,
                              double dt) {
    const double a = joint.max_acceleration;
    const double catch_up = std::min(tracking_gain(dt) * std::fabs(lag) / dt, std::sqrt(2.0 * a * std::fabs(lag)));
    // A drive never runs faster than its velocity limit, also while making up a lag.
    const double velocity = braked_for_limits(
        joint, a, std::clamp(target + std::copysign(catch_up, lag), -joint.max_velocity, joint.max_velocity), q);
    return std::clamp(velocity, previous - a * dt, previous + a * dt);
}

}  // namespace

double tracking_window(const RobotJoint& joint) {
    const double window = joint.max_velocity * kTrackingWindow;
    if (joint.max_acceleration <= 0.0) return window;
    // An acceleration-limited drive falls behind by up to v^2 / (2 a) on a start and 2 v^2 / a on a reversal
    // at full speed, and cannot make it up while the target is at the velocity limit.
    return std::max(window, 2.0 * joint.max_velocity * joint.max_velocity / joint.max_acceleration);
}

MotorCommand velocity_only_law(double q, double target) { return {q, 0.0, target}; }

MotorCommand trajectory_law(const RobotJoint& joint, double target, double q, double dt, DriveState& drive) {
    const double a = joint.max_acceleration;
    const double previous = drive.velocity;
    double reference = drive.tracked_position;
    const double velocity =
        braked_for_limits(joint, a, previous + std::clamp(target - previous, -a * dt, a * dt), reference);
    const double window = tracking_window(joint);
    reference = std::clamp(reference, q - window, q + window);
    const MotorCommand command{q, 0.0, velocity + tracking_gain(dt) * (reference - q) / dt};
    reference += velocity * dt;
    if (joint.has_limits) reference = std::clamp(reference, joint.lower, joint.upper);
    drive.tracked_position = reference;
    drive.velocity = velocity;
    return command;
}

MotorCommand position_servo_law(const RobotJoint& joint, double q, double dt, DriveState& drive) {
    const double lag = drive.tracked_position - q;
    double velocity = 0.0;
    if (joint.max_acceleration > 0.0) {
        velocity = limited_drive_velocity(joint, 0.0, lag, q, drive.velocity, dt);
        drive.velocity = velocity;
    } else {
        velocity = std::clamp(tracking_gain(dt) * lag / dt, -joint.max_velocity, joint.max_velocity);
    }
    return {q, 0.0, velocity};
}

MotorCommand velocity_tracking_law(const RobotJoint& joint, double target, double q, double dt, DriveState& drive) {
    const double window = tracking_window(joint);
    // The motor compares q at the start of the step with the tracked position at the start of the step: comparing
    // with the end-of-step position would make q lead the integral by velocity * dt, and the final pose of a
    // sequence would then depend on its last action.
    double tracked = std::clamp(drive.tracked_position, q - window, q + window);
    if (joint.has_limits) tracked = std::clamp(tracked, joint.lower, joint.upper);
    MotorCommand command{tracked, tracking_gain(dt), target};
    if (joint.max_acceleration > 0.0) {
        const double velocity = limited_drive_velocity(joint, target, tracked - q, q, drive.velocity, dt);
        drive.velocity = velocity;
        command = {q, 0.0, velocity};
    }
    tracked += target * dt;
    if (joint.has_limits) tracked = std::clamp(tracked, joint.lower, joint.upper);
    drive.tracked_position = tracked;
    return command;
}

void base_twist_law(const DiffDriveBase& base, double dt, const std::vector<double>& targets,
                    std::vector<double>& drive_velocities) {
    const int right = base.right_joint, left = base.left_joint;
    const double r = base.wheel_radius, half_track = 0.5 * base.track;
    auto linear = [&](double right_wheel, double left_wheel) { return 0.5 * r * (right_wheel + left_wheel); };
    auto angular = [&](double right_wheel, double left_wheel) { return r * (right_wheel - left_wheel) / base.track; };
    const double v_command = std::clamp(linear(targets[right], targets[left]), -base.max_linear_velocity,
                                        base.max_linear_velocity);
    const double w_command = std::clamp(angular(targets[right], targets[left]), -base.max_angular_velocity,
                                        base.max_angular_velocity);
    double v = linear(drive_velocities[right], drive_velocities[left]);
    double w = angular(drive_velocities[right], drive_velocities[left]);
    const double dv = base.max_linear_acceleration * dt, dw = base.max_angular_acceleration * dt;
    v += std::clamp(v_command - v, -dv, dv);
    w += std::clamp(w_command - w, -dw, dw);
    drive_velocities[right] = (v + w * half_track) / r;
    drive_velocities[left] = (v - w * half_track) / r;
}

}  // namespace scp
