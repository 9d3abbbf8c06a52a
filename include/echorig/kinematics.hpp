// echorig kinematics: the paper's differential-drive model, Eqs. (1)-(5).
//
//   x' = r cos(theta) v1 + b cos(theta) v2          (1)
//   y' = r sin(theta) v1 + b sin(theta) v2          (2)
//   theta' = v2                                     (3)
//   phi1' = v1                                      (4)  left wheel
//   phi2' = v1 + (2b / r) v2                        (5)  right wheel
//
// v1 is the left wheel's rolling speed (rad/s), v2 the yaw rate (rad/s);
// r the wheel radius (m), 2b the track (m). Wheel speeds are signed in the
// robot's forward sense. Pure value functions.
#pragma once

#include "echorig/scenario.hpp"

namespace echorig {

struct DiffDrive {
  double r = 0.033;       // m, wheel radius
  double track = 0.1057;  // m, 2b
  static DiffDrive from(const RobotConfig& robot) { return {robot.wheel_radius, robot.track}; }
};

struct WheelSpeeds {
  double left = 0.0;   // rad/s, phi1'
  double right = 0.0;  // rad/s, phi2'
};

struct ControlInputs {
  double v1 = 0.0;  // rad/s, left wheel rolling speed
  double v2 = 0.0;  // rad/s, yaw rate
};

struct Twist {
  double v = 0.0;      // m/s, forward speed of the axle centre Q_r
  double omega = 0.0;  // rad/s, counter-clockwise
};

struct PoseRate {
  double x_dot = 0.0;      // m/s
  double y_dot = 0.0;      // m/s
  double theta_dot = 0.0;  // rad/s
};

// Eqs. (4)-(5): the wheel speeds that realise (v1, v2).
WheelSpeeds wheels_from_inputs(const ControlInputs& u, const DiffDrive& dd);
// Inverse of Eqs. (4)-(5).
ControlInputs inputs_from_wheels(const WheelSpeeds& w, const DiffDrive& dd);
// v = r v1 + b v2, omega = v2 (Eqs. 1-3 in the body frame).
Twist twist_from_inputs(const ControlInputs& u, const DiffDrive& dd);
// v = r (phi1' + phi2') / 2, omega = r (phi2' - phi1') / 2b. Inline: the
// world calls it every physics step.
inline Twist twist_from_wheels(const WheelSpeeds& w, const DiffDrive& dd) {
  return {0.5 * dd.r * (w.left + w.right), dd.r * (w.right - w.left) / dd.track};
}
// Inverse of twist_from_inputs.
ControlInputs inputs_from_twist(const Twist& t, const DiffDrive& dd);
// Eqs. (1)-(3) at heading theta (rad).
PoseRate pose_rate(double theta, const ControlInputs& u, const DiffDrive& dd);

}  // namespace echorig
