// Wheel encoders; see include/echorig/encoders.hpp.
#include "echorig/encoders.hpp"

#include <cmath>
#include <limits>

namespace echorig {

int32_t encoder_ticks(double wheel_angle_rad, int ticks_per_rev) {
  if (ticks_per_rev <= 0 || std::isnan(wheel_angle_rad)) return 0;
  const double t = std::floor(wheel_angle_rad / (2.0 * 3.14159265358979323846) *
                              static_cast<double>(ticks_per_rev));
  if (t >= static_cast<double>(std::numeric_limits<int32_t>::max()))
    return std::numeric_limits<int32_t>::max();
  if (t <= static_cast<double>(std::numeric_limits<int32_t>::min()))
    return std::numeric_limits<int32_t>::min();
  return static_cast<int32_t>(t);
}

}  // namespace echorig
