// Scenario / SensorFrame -> control core fixed point (core_io.hpp).
#include "echorig/control/core_io.hpp"

#include "echorig/scenario_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

namespace echorig {

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& what, double got) {
  std::ostringstream os;
  os << key << ": " << what << ", got " << got;
  throw ControlConfigError(os.str());
}

// round(v * scale) checked to lie in [lo, hi] (in scaled units).
long scaled(double v, double scale, long lo, long hi, const std::string& key,
            const std::string& range) {
  if (!std::isfinite(v)) fail(key, "must be a finite number " + range, v);
  const double s = std::round(v * scale);
  if (s < static_cast<double>(lo) || s > static_cast<double>(hi))
    fail(key, "must be " + range, v);
  return static_cast<long>(s);
}

struct Knot {
  long w;  // mrad/s
  long p;  // us
};

// Pulse of the piecewise-linear table `k` at speed w (clamped at the ends).
double interp(const std::vector<Knot>& k, double w) {
  if (w <= static_cast<double>(k.front().w)) return static_cast<double>(k.front().p);
  if (w >= static_cast<double>(k.back().w)) return static_cast<double>(k.back().p);
  for (size_t i = 1; i < k.size(); ++i) {
    if (w <= static_cast<double>(k[i].w)) {
      const double w0 = static_cast<double>(k[i - 1].w), w1 = static_cast<double>(k[i].w);
      const double p0 = static_cast<double>(k[i - 1].p), p1 = static_cast<double>(k[i].p);
      return p0 + (w - w0) * (p1 - p0) / (w1 - w0);
    }
  }
  return static_cast<double>(k.back().p);
}

}  // namespace

const char* wf_error_name(int code) {
  switch (code) {
    case WF_OK: return "ok";
    case WF_EPARAM_SIDE: return "wall side";
    case WF_EPARAM_AZIMUTH: return "azimuth / leave window";
    case WF_EPARAM_DISTANCE: return "distance (safe_D, d, sonar scale)";
    case WF_EPARAM_CURVE: return "servo curve";
    case WF_EPARAM_SPEED: return "speed";
    case WF_EPARAM_GEOMETRY: return "geometry (wheel radius, track)";
    case WF_EPARAM_GAIN: return "gain";
    case WF_EPARAM_GOAL: return "goal (goal, tolerance)";
    case WF_EPARAM_SWITCH: return "switch (lost_leave, loop_leave, leave_spin: 0 or 1)";
    default: return "unknown";
  }
}

wf_curve_t invert_servo_curve(const std::vector<ServoCurvePoint>& curve,
                              const std::string& what) {
  if (curve.size() < 2) fail(what, "needs at least 2 points", static_cast<double>(curve.size()));
  std::vector<Knot> k;
  for (size_t i = 0; i < curve.size(); ++i) {
    const std::string key = what + "[" + std::to_string(i) + "]";
    const long p = scaled(curve[i].pulse_us, 1.0, 500, 2500, key + ".pulse_us",
                          "in [500, 2500] us");
    const long w = scaled(curve[i].wheel_rad_s, 1000.0, -30000, 30000, key + ".wheel_rad_s",
                          "in [-30, 30] rad/s");
    if (!k.empty() && p <= k.back().p)
      fail(key + ".pulse_us", "pulses must be strictly increasing", curve[i].pulse_us);
    k.push_back({w, p});
  }
  // Monotonic speed (either direction).
  int dir = 0;
  for (size_t i = 1; i < k.size(); ++i) {
    const int s = (k[i].w > k[i - 1].w) - (k[i].w < k[i - 1].w);
    if (s == 0) continue;
    if (dir == 0) dir = s;
    if (s != dir)
      fail(what + "[" + std::to_string(i) + "].wheel_rad_s",
           "speed must be monotonic in the pulse (invertible)", curve[i].wheel_rad_s);
  }
  if (dir == 0) fail(what, "speed is constant: not invertible", curve[0].wheel_rad_s);
  // Collapse flat runs (dead band) to their middle pulse.
  std::vector<Knot> c;
  for (size_t i = 0; i < k.size();) {
    size_t j = i;
    while (j + 1 < k.size() && k[j + 1].w == k[i].w) ++j;
    c.push_back({k[i].w, (k[i].p + k[j].p + 1) / 2});
    i = j + 1;
  }
  if (dir < 0) std::reverse(c.begin(), c.end());
  if (c.back().w > INT16_MAX || c.front().w < INT16_MIN)
    fail(what, "wheel speeds must be within +-32.767 rad/s", curve[0].wheel_rad_s);
  // Drop knots until WF_CURVE_MAX remain: least max-error first; the ends and
  // a zero-speed knot are kept.
  const std::vector<Knot> full = c;
  while (c.size() > WF_CURVE_MAX) {
    size_t best = 0;
    double best_err = 1e300;
    for (size_t i = 1; i + 1 < c.size(); ++i) {
      if (c[i].w == 0) continue;
      std::vector<Knot> t = c;
      t.erase(t.begin() + static_cast<long>(i));
      double err = 0.0;
      for (const Knot& f : full) {
        if (f.w <= c[i - 1].w || f.w >= c[i + 1].w) continue;
        err = std::max(err, std::fabs(interp(t, static_cast<double>(f.w)) -
                                      static_cast<double>(f.p)));
      }
      if (err < best_err) {
        best_err = err;
        best = i;
      }
    }
    if (best == 0) fail(what, "cannot reduce the curve to WF_CURVE_MAX points", 0.0);
    c.erase(c.begin() + static_cast<long>(best));
  }
  wf_curve_t out{};
  out.n = static_cast<uint8_t>(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    out.wheel_mrad_s[i] = static_cast<int16_t>(c[i].w);
    out.pulse_us[i] = static_cast<uint16_t>(c[i].p);
  }
  return out;
}

namespace {

// v in fixed point; validate_scenario() has put v * scale in range.
template <class T>
T fixed(double v, double scale) {
  return static_cast<T>(std::lround(v * scale));
}

// v in fixed point clamped to [lo, hi]: for values the core ignores (the
// area goal's target point and encoder travel), which the schema therefore
// does not bound.
template <class T>
T clamped(double v, double scale, double lo, double hi) {
  return static_cast<T>(std::lround(std::isfinite(v) ? std::clamp(v * scale, lo, hi) : 0.0));
}

// The parameters beyond the paper (wallfollow.h), from ControllerConfig;
// the point goal's target relative to the start (both in world x east,
// y north) and the encoder's half tick of wheel travel. The schema's bounds
// and rules (controller rows, the point-goal rule) are these fields' ranges.
void set_beyond_paper(const Scenario& sc, wf_params_t& p) {
  const ControllerConfig& c = sc.controller;
  p.gate_mm = c.gate_margin < 0.0 ? 0 : fixed<uint16_t>(c.safe_D + c.gate_margin, 1000.0);
  p.align_fallback_ddeg = fixed<uint16_t>(c.align_fallback_deg, 10.0);
  p.blind_v2_mrad_s = fixed<uint16_t>(c.blind_v2, 1000.0);
  p.front_guard_mm = fixed<uint16_t>(c.front_guard, 1000.0);
  p.max_hits = static_cast<uint8_t>(c.max_hits);
  p.goal = c.goal == Goal::Point  ? WF_GOAL_POINT
           : c.goal == Goal::Line ? WF_GOAL_LINE
                                  : WF_GOAL_AREA;
  const double kPointMax = WF_POINT_MAX_MM;
  p.target_x_mm = clamped<int16_t>(sc.target.center.x - sc.start.x, 1000.0, -kPointMax, kPointMax);
  p.target_y_mm = clamped<int16_t>(sc.target.center.y - sc.start.y, 1000.0, -kPointMax, kPointMax);
  p.tolerance_mm = fixed<uint16_t>(c.goal_tolerance, 1000.0);
  const double half_tick_m = 3.14159265358979323846 * sc.robot.wheel_radius /
                             sc.robot.encoder_ticks_per_rev;
  p.half_tick_q10 = clamped<uint16_t>(half_tick_m, 1000.0 * 1024.0, 1.0, 65535.0);
  p.turn_v2_mrad_s = fixed<int16_t>(c.turn_v2, 1000.0);
  p.scan_ddeg = fixed<uint16_t>(c.scan_deg, 10.0);
  p.blind_arc_mm = fixed<uint16_t>(c.blind_arc, 1000.0);
  p.guard_turn_ddeg = fixed<uint16_t>(c.guard_turn_deg, 10.0);
  p.lost_leave = c.lost_leave ? 1u : 0u;
  p.loop_leave = c.loop_leave ? 1u : 0u;
  p.side_guard_mm = fixed<uint16_t>(c.side_guard, 1000.0);
  p.leave_spin = c.leave_spin ? 1u : 0u;
  p.align_spin_mm = fixed<uint16_t>(c.align_spin, 1000.0);
  p.back_mm = fixed<uint16_t>(c.back_off, 1000.0);
  p.side_spin_mm = fixed<uint16_t>(c.side_spin, 1000.0);
  p.scan_side_mm = fixed<uint16_t>(c.scan_side, 1000.0);
}

}  // namespace

wf_params_t to_core_params(const Scenario& scenario_in) {
  Scenario sc = scenario_in;
  fill_defaults(sc);
  // The one gate: the scenario schema's bounds are the core's ranges.
  try {
    validate_scenario(sc);
  } catch (const ScenarioError& e) {
    throw ControlConfigError(e.what());
  }
  const ControllerConfig& c = sc.controller;
  wf_params_t p{};
  double az = std::fmod(c.target_heading_deg, 360.0);
  if (az < 0) az += 360.0;
  p.target_az_ddeg = static_cast<uint16_t>(std::lround(az * 10.0) % 3600);
  p.wall_side = c.wall_side == WallSide::Right ? WF_SIDE_RIGHT : WF_SIDE_LEFT;
  p.echo_us_per_cm = fixed<uint16_t>(sc.sonar.us_per_cm, 1.0);
  p.safe_D_mm = fixed<uint16_t>(c.safe_D, 1000.0);
  p.d_mm = fixed<uint16_t>(c.d, 1000.0);
  p.kp1_q16 = fixed<int32_t>(c.kp1, 65536.0);
  p.kd1_q16 = fixed<int32_t>(c.kd1, 65536.0);
  p.kp2_q16 = fixed<int32_t>(c.kp2, 65536.0);
  p.kd2_q16 = fixed<int32_t>(c.kd2, 65536.0);
  p.step1_v1_mrad_s = fixed<int16_t>(c.step1_v1, 1000.0);
  p.step2_v1_mrad_s = fixed<int16_t>(c.step2_v1, 1000.0);
  p.step2_v2_mrad_s = fixed<int16_t>(c.step2_v2, 1000.0);
  p.step3_v1_mrad_s = fixed<int16_t>(c.step3_v1, 1000.0);
  p.v2_limit_mrad_s = fixed<int16_t>(c.v2_limit, 1000.0);
  p.leave_window_ddeg = fixed<uint16_t>(c.leave_window_deg, 10.0);
  p.wheel_radius_um = fixed<uint16_t>(sc.robot.wheel_radius, 1e6);
  p.half_track_um = fixed<uint16_t>(sc.robot.track / 2.0, 1e6);
  p.left = invert_servo_curve(sc.left_servo.curve, "servos.left.curve");
  p.right = invert_servo_curve(sc.right_servo.curve, "servos.right.curve");
  set_beyond_paper(sc, p);
  // A cheap assert: schema and core agree (tests/scenario checks it widely).
  const int rc = wf_params_check(&p);
  if (rc != WF_OK)
    throw ControlConfigError(std::string("controller: the control core rejects the ") +
                             wf_error_name(rc) + " parameters");
  return p;
}

wf_input_t to_core_input(const SensorFrame& f) {
  wf_input_t in{};
  in.tick = static_cast<uint32_t>(static_cast<uint64_t>(f.tick) & 0xFFFFFFFFu);
  for (int i = 0; i < WF_SONAR_COUNT; ++i) {
    const SonarReading& r = f.sonar[static_cast<size_t>(i)];
    if (!r.echo || r.echo_us > static_cast<int32_t>(WF_ECHO_MAX_US))
      in.echo_us[i] = WF_NO_ECHO;
    else if (r.echo_us <= 0)
      in.echo_us[i] = 0;  // invalid: the core stops
    else
      in.echo_us[i] = static_cast<uint16_t>(r.echo_us);
  }
  const double az = f.azimuth_deg;
  if (!std::isfinite(az) || az < 0.0 || az > 360.0) {
    in.azimuth_ddeg = 0xFFFFu;  // invalid: the core stops
  } else {
    in.azimuth_ddeg = static_cast<uint16_t>(static_cast<long>(std::lround(az * 10.0)) % 3600);
  }
  in.left_ticks = f.left_ticks;
  in.right_ticks = f.right_ticks;
  return in;
}

}  // namespace echorig
