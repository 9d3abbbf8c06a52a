// Continuous-rotation servo model; see include/echorig/servo.hpp.
#include "echorig/servo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace echorig {

ServoCurve::ServoCurve(std::vector<ServoCurvePoint> points) : pts_(std::move(points)) {
  std::stable_sort(pts_.begin(), pts_.end(),
                   [](const ServoCurvePoint& a, const ServoCurvePoint& b) {
                     return a.pulse_us < b.pulse_us;
                   });
}

double ServoCurve::speed(double pulse_us) const {
  if (pts_.empty()) return 0.0;
  if (pulse_us <= pts_.front().pulse_us) return pts_.front().wheel_rad_s;
  if (pulse_us >= pts_.back().pulse_us) return pts_.back().wheel_rad_s;
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    const ServoCurvePoint& a = pts_[i];
    const ServoCurvePoint& b = pts_[i + 1];
    if (pulse_us <= b.pulse_us) {
      const double span = b.pulse_us - a.pulse_us;
      if (span <= 0.0) return b.wheel_rad_s;
      const double t = (pulse_us - a.pulse_us) / span;
      return a.wheel_rad_s + t * (b.wheel_rad_s - a.wheel_rad_s);
    }
  }
  return pts_.back().wheel_rad_s;
}

double ServoCurve::min_speed() const {
  double m = pts_.empty() ? 0.0 : pts_.front().wheel_rad_s;
  for (const auto& p : pts_) m = std::min(m, p.wheel_rad_s);
  return m;
}

double ServoCurve::max_speed() const {
  double m = pts_.empty() ? 0.0 : pts_.front().wheel_rad_s;
  for (const auto& p : pts_) m = std::max(m, p.wheel_rad_s);
  return m;
}

double ServoCurve::pulse_for_speed(double s) const {
  if (pts_.empty()) return kServoNeutralUs;
  if (pts_.size() == 1) return pts_.front().pulse_us;
  // Beyond the reachable range: aim at the nearest extreme.
  const double lo = min_speed(), hi = max_speed();
  const double target = std::clamp(s, lo, hi);
  double best = std::numeric_limits<double>::quiet_NaN();
  auto consider = [&](double p) {
    if (std::isnan(best) || std::fabs(p - kServoNeutralUs) < std::fabs(best - kServoNeutralUs))
      best = p;
  };
  for (size_t i = 0; i + 1 < pts_.size(); ++i) {
    const ServoCurvePoint& a = pts_[i];
    const ServoCurvePoint& b = pts_[i + 1];
    const double smin = std::min(a.wheel_rad_s, b.wheel_rad_s);
    const double smax = std::max(a.wheel_rad_s, b.wheel_rad_s);
    if (target < smin || target > smax) continue;
    if (a.wheel_rad_s == b.wheel_rad_s) {
      consider(std::clamp(kServoNeutralUs, a.pulse_us, b.pulse_us));
    } else {
      const double t = (target - a.wheel_rad_s) / (b.wheel_rad_s - a.wheel_rad_s);
      consider(a.pulse_us + t * (b.pulse_us - a.pulse_us));
    }
  }
  if (std::isnan(best)) {
    // Only possible with a single flat level; pick the end nearest neutral.
    consider(pts_.front().pulse_us);
    consider(pts_.back().pulse_us);
  }
  return best;
}

ServoModel::ServoModel(const ServoConfig& cfg) : cfg_(cfg), curve_(cfg.curve) {}

double ServoModel::clamp_pulse(double pulse_us) const {
  if (std::isnan(pulse_us)) return kServoNeutralUs;
  return std::clamp(pulse_us, cfg_.min_pulse_us, cfg_.max_pulse_us);
}

double ServoModel::target_speed(double pulse_us) const {
  return curve_.speed(clamp_pulse(pulse_us));
}

double ServoModel::lag_alpha(double dt) const {
  if (cfg_.time_constant_s <= 0.0) return 1.0;
  if (!(dt > 0.0)) return 0.0;
  return 1.0 - std::exp(-dt / cfg_.time_constant_s);
}

double ServoModel::step(ServoState& state, double pulse_us, double dt) const {
  return step_with(state, target_speed(pulse_us), lag_alpha(dt));
}

double ServoModel::pulse_for_speed(double speed_rad_s) const {
  return clamp_pulse(curve_.pulse_for_speed(speed_rad_s));
}

}  // namespace echorig
