// The codec's rounding and checks on plain structs; see wire_values.hpp
// and src/bridge/codec_run.cpp, whose encode/decode pairs these mirror.
#include "echorig/sweep/wire_values.hpp"

#include <cmath>

namespace echorig::sweep {
namespace {

bool header_ok(int64_t tick, int64_t utime) { return tick >= 0 && utime >= 0; }
bool pulse_ok(int32_t p) { return p >= bridge::kMinCommandPulseUs && p <= bridge::kMaxCommandPulseUs; }

// One reading through sonar_t: ranges travel as float; a reading without an
// echo is sent and decoded as the normalised "no echo".
bool reading_as_received(const SonarReading& s, int64_t utime, SonarReading& r) {
  if (s.ping_utime < 0 || s.ping_utime > utime) return false;
  r = SonarReading{};
  r.ping_utime = s.ping_utime;
  if (!s.echo) return true;  // echo false, kNoEchoPulseUs, -1 m
  const float range = static_cast<float>(s.range_m);
  if (s.echo_us < 1 || s.echo_us >= kNoEchoPulseUs) return false;
  if (!std::isfinite(range) || !(range > 0.0f)) return false;
  r.echo = true;
  r.echo_us = s.echo_us;
  r.range_m = static_cast<double>(range);
  return true;
}

}  // namespace

std::optional<bridge::SonarPart> sonar_as_received(const bridge::SonarPart& p) {
  if (!header_ok(p.tick, p.utime)) return std::nullopt;
  bridge::SonarPart out{p.tick, p.utime, {}};
  for (size_t i = 0; i < p.sonar.size(); ++i)
    if (!reading_as_received(p.sonar[i], p.utime, out.sonar[i])) return std::nullopt;
  return out;
}

std::optional<bridge::CompassPart> compass_as_received(const bridge::CompassPart& p) {
  if (!header_ok(p.tick, p.utime)) return std::nullopt;
  float az = static_cast<float>(p.azimuth_deg);
  if (!(az < 360.0f)) az = 0.0f;  // as encode keeps [0, 360)
  if (!std::isfinite(az) || az < 0.0f) return std::nullopt;
  return bridge::CompassPart{p.tick, p.utime, static_cast<double>(az)};
}

std::optional<bridge::EncodersPart> encoders_as_received(const bridge::EncodersPart& p) {
  if (!header_ok(p.tick, p.utime) || p.ticks_per_rev <= 0) return std::nullopt;
  return p;
}

std::optional<bridge::WheelCommand> wheel_cmd_as_received(const bridge::WheelCommand& c) {
  if (!header_ok(c.tick, c.utime) || !pulse_ok(c.cmd.left_pulse_us) || !pulse_ok(c.cmd.right_pulse_us))
    return std::nullopt;
  return c;
}

}  // namespace echorig::sweep
