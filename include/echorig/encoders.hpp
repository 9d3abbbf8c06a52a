// echorig encoders: optical wheel encoders, N ticks per wheel revolution,
// cumulative and signed (forward positive), from the integrated wheel angle.
// ticks = floor(angle / 2pi * N): a monotone staircase with no double-width
// step around zero. Pure value functions.
#pragma once

#include <cstdint>

namespace echorig {

struct EncoderState {
  double left_angle_rad = 0.0;   // integrated wheel angle, forward positive
  double right_angle_rad = 0.0;
};

// Integrates the wheel speeds (rad/s) over dt (s). Inline: called every
// physics step.
inline void encoders_integrate(EncoderState& s, double left_rad_s, double right_rad_s, double dt) {
  s.left_angle_rad += left_rad_s * dt;
  s.right_angle_rad += right_rad_s * dt;
}
// Cumulative count for a wheel angle; saturates at the int32 limits.
int32_t encoder_ticks(double wheel_angle_rad, int ticks_per_rev);

}  // namespace echorig
