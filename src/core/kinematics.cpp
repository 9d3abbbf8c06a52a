// Paper Eqs. (1)-(5); see include/echorig/kinematics.hpp.
#include "echorig/kinematics.hpp"

#include <cmath>

namespace echorig {

WheelSpeeds wheels_from_inputs(const ControlInputs& u, const DiffDrive& dd) {
  return {u.v1, u.v1 + (dd.track / dd.r) * u.v2};
}

ControlInputs inputs_from_wheels(const WheelSpeeds& w, const DiffDrive& dd) {
  return {w.left, (w.right - w.left) * dd.r / dd.track};
}

Twist twist_from_inputs(const ControlInputs& u, const DiffDrive& dd) {
  return {dd.r * u.v1 + 0.5 * dd.track * u.v2, u.v2};
}

ControlInputs inputs_from_twist(const Twist& t, const DiffDrive& dd) {
  return {(t.v - 0.5 * dd.track * t.omega) / dd.r, t.omega};
}

PoseRate pose_rate(double theta, const ControlInputs& u, const DiffDrive& dd) {
  const double b = 0.5 * dd.track;
  const double c = std::cos(theta), s = std::sin(theta);
  return {dd.r * c * u.v1 + b * c * u.v2, dd.r * s * u.v1 + b * s * u.v2, u.v2};
}

}  // namespace echorig
