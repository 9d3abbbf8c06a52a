// echorig servo: continuous-rotation servo, pulse width -> wheel speed.
//
// The static part is a per-wheel calibration curve (ServoConfig::curve,
// piecewise linear, held at the end values; wheel speed signed in the robot's
// forward sense, so the mirrored right servo has a falling curve). The
// dynamic part is a first-order lag with time constant tau:
//   w(t + dt) = w + (w_target - w) * (1 - exp(-dt / tau))   (exact for a
// step input; tau <= 0 means no lag). Commands are clamped to
// [min_pulse_us, max_pulse_us]. Config (ServoModel, immutable) is separate
// from state (ServoState, a plain value).
#pragma once

#include <vector>

#include "echorig/scenario.hpp"

namespace echorig {

constexpr double kServoNeutralUs = 1500.0;

// Piecewise-linear curve; copies the points (sorted by pulse on input; they
// are sorted here if not). An empty curve means "always 0 rad/s".
class ServoCurve {
 public:
  explicit ServoCurve(std::vector<ServoCurvePoint> points);
  // Wheel speed (rad/s) at `pulse_us`.
  double speed(double pulse_us) const;
  // The pulse (us, not rounded) whose speed is `speed_rad_s`; of several
  // solutions (a dead band, a non-monotone curve) the one nearest 1500 us.
  // Speeds beyond the curve's range give the pulse of the nearest reachable
  // extreme speed.
  double pulse_for_speed(double speed_rad_s) const;
  double min_speed() const;  // rad/s over the curve
  double max_speed() const;
  const std::vector<ServoCurvePoint>& points() const { return pts_; }

 private:
  std::vector<ServoCurvePoint> pts_;
};

struct ServoState {
  double speed_rad_s = 0.0;  // current wheel speed, forward positive
};

class ServoModel {
 public:
  // An empty config curve is used as given (all zero); call fill_defaults()
  // on the Scenario first to get the default curves.
  explicit ServoModel(const ServoConfig& cfg);
  double clamp_pulse(double pulse_us) const;
  // Steady-state speed for a (clamped) pulse.
  double target_speed(double pulse_us) const;
  // Advances `state` by dt (s) under `pulse_us`; returns the new speed.
  double step(ServoState& state, double pulse_us, double dt) const;
  // The same split for a fixed step: lag_alpha(dt) = 1 - exp(-dt / tau) once,
  // then step_with(state, target_speed(pulse), alpha) per step gives exactly
  // what step() gives.
  double lag_alpha(double dt) const;
  // Inline: the world calls it twice every physics step.
  double step_with(ServoState& state, double target, double alpha) const {
    if (cfg_.time_constant_s <= 0.0) {
      state.speed_rad_s = target;
      return state.speed_rad_s;
    }
    if (alpha == 0.0) return state.speed_rad_s;
    state.speed_rad_s += (target - state.speed_rad_s) * alpha;
    return state.speed_rad_s;
  }
  // Pulse (us, clamped to the servo range, not rounded) for a wheel speed.
  double pulse_for_speed(double speed_rad_s) const;
  const ServoConfig& config() const { return cfg_; }
  const ServoCurve& curve() const { return curve_; }

 private:
  ServoConfig cfg_;
  ServoCurve curve_;
};

}  // namespace echorig
