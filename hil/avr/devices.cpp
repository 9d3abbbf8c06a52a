// echorig-avr: the robot's devices (see devices.hpp).
#include "devices.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace echorig::avr {

uint64_t us_to_cycles(double us, double f_hz) {
  if (!(us > 0.0)) return 0;
  return static_cast<uint64_t>(std::llround(us * f_hz * 1e-6));
}

double cycles_to_us(uint64_t cycles, double f_hz) {
  return static_cast<double>(cycles) * 1e6 / f_hz;
}

// ---------------------------------------------------------------- SRF05
bool Srf05::on_trigger(bool level, uint64_t cycle) {
  if (level == trig_level_) return false;
  trig_level_ = level;
  if (level) {
    trig_rise_ = cycle;
    return false;
  }
  const double high_us = cycles_to_us(cycle - trig_rise_, cfg_.f_hz);
  st_.last_trigger_us = high_us;
  if (high_us < cfg_.min_trigger_us) {
    ++st_.short_triggers;
    return false;
  }
  if (busy(cycle)) {
    ++st_.ignored_busy;
    return false;
  }
  if (st_.pings > 0) {
    st_.last_period_us = cycles_to_us(cycle - last_ping_, cfg_.f_hz);
    if (st_.pings == 1 || st_.last_period_us < st_.min_period_us)
      st_.min_period_us = st_.last_period_us;
  }
  if (st_.pings == 0 || high_us < st_.min_trigger_us) st_.min_trigger_us = high_us;
  ++st_.pings;
  last_ping_ = cycle;
  ping_fall_ = cycle;
  // busy until start_echo() says how long the echo is
  busy_until_ = cycle + us_to_cycles(cfg_.echo_delay_us + cfg_.no_echo_us, cfg_.f_hz);
  return true;
}

void Srf05::start_echo(bool echo, double echo_us) {
  const double width = echo && echo_us > 0.0 ? echo_us : cfg_.no_echo_us;
  const uint64_t rise = ping_fall_ + us_to_cycles(cfg_.echo_delay_us, cfg_.f_hz);
  const uint64_t fall = rise + std::max<uint64_t>(1, us_to_cycles(width, cfg_.f_hz));
  edges_.push_back({rise, true});
  edges_.push_back({fall, false});
  busy_until_ = fall;
}

std::optional<PinEdge> Srf05::next_edge() const {
  if (edges_.empty()) return std::nullopt;
  return edges_.front();
}

void Srf05::pop_edge() {
  if (!edges_.empty()) edges_.pop_front();
}

// ---------------------------------------------------------------- compass
std::string compass_sentence(const CompassFormat& fmt, double azimuth_deg) {
  const int dec = std::clamp(fmt.decimals, 0, 3);
  const double scale = std::pow(10.0, dec);
  // Rounded to the resolution first, then wrapped: 359.96 at one decimal
  // is sent as 0.0, never as 360.0 (the parser refuses >= 360).
  long long units = std::llround(azimuth_deg * scale);
  const long long full = std::llround(360.0 * scale);
  units %= full;
  if (units < 0) units += full;
  char heading[32];
  std::snprintf(heading, sizeof heading, "%.*f", dec, static_cast<double>(units) / scale);
  std::string body = fmt.talker + fmt.type + "," + heading;
  if (fmt.type == "HDG") body += ",,,,";
  else if (fmt.type == "HDM") body += ",M";
  else if (fmt.type == "HDT") body += ",T";
  unsigned sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", sum & 0xFFu);
  return "$" + body + tail;
}

CompassTx::CompassTx(CompassFormat fmt, double f_hz)
    : fmt_(std::move(fmt)),
      frame_(std::max<uint64_t>(1, us_to_cycles(fmt_.bits_per_frame * 1e6 / fmt_.baud, f_hz))) {}

bool CompassTx::send(double azimuth_deg, uint64_t cycle) {
  if (!q_.empty()) return false;
  last_ = compass_sentence(fmt_, azimuth_deg);
  uint64_t t = cycle;
  for (char c : last_) {
    t += frame_;
    q_.push_back({t, static_cast<uint8_t>(c)});
  }
  ++sentences_;
  return true;
}

std::optional<CompassTx::Byte> CompassTx::next_byte() const {
  if (q_.empty()) return std::nullopt;
  return q_.front();
}

void CompassTx::pop_byte() {
  if (!q_.empty()) q_.pop_front();
}

// ---------------------------------------------------------------- encoder
void EncoderPulser::set_count(int64_t count, uint64_t cycle, uint64_t window) {
  if (!have_count_) {
    have_count_ = true;
    count_ = count;
    return;
  }
  const uint64_t n = static_cast<uint64_t>(count > count_ ? count - count_ : count_ - count);
  count_ = count;
  if (n == 0) return;
  // after whatever is still queued, evenly over the window
  const uint64_t start = edges_.empty() ? cycle : std::max(cycle, edges_.back().cycle);
  const uint64_t spacing = std::max<uint64_t>(2, window / n);
  const uint64_t width =
      std::max<uint64_t>(1, std::min(us_to_cycles(pulse_us_, f_hz_), spacing / 2));
  for (uint64_t k = 0; k < n; ++k) {
    const uint64_t rise = start + k * spacing + spacing / 2 - width / 2;
    edges_.push_back({rise, true});
    edges_.push_back({rise + width, false});
  }
  pulses_ += n;
}

std::optional<PinEdge> EncoderPulser::next_edge() const {
  if (edges_.empty()) return std::nullopt;
  return edges_.front();
}

void EncoderPulser::pop_edge() {
  if (!edges_.empty()) edges_.pop_front();
}

// ---------------------------------------------------------------- PWM
std::optional<double> PwmMeter::on_edge(bool level, uint64_t cycle) {
  if (level == level_) return std::nullopt;
  level_ = level;
  if (level) {
    if (have_rise_) period_us_ = cycles_to_us(cycle - rise_, f_hz_);
    have_rise_ = true;
    rise_ = cycle;
    return std::nullopt;
  }
  if (!have_rise_) return std::nullopt;
  high_us_ = cycles_to_us(cycle - rise_, f_hz_);
  ++pulses_;
  return high_us_;
}

}  // namespace echorig::avr
