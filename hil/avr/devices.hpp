// echorig-avr: the robot's devices on the emulated ATmega162's pins, as
// logic without I/O. Emulated time is passed in as CPU cycles (the chip's
// clock is the only clock); each device turns pin changes it sees into
// requests and pin changes it wants driven, which the co-simulation
// (cosim.hpp) applies at exactly their cycle. Nothing here knows simavr,
// the World or a wall clock, so every device is tested in-process.
//
//   Srf05         one SRF05 ranger: trigger pin in, echo pin out
//   CompassTx     the compass's serial output: one heading sentence per
//                 reading, one character frame apart at its baud rate
//   EncoderPulser a single-channel wheel encoder: one pulse per slot
//   PwmMeter      a servo input: the high time of each PWM pulse, timed
//                 from the pin's edges
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace echorig::avr {

/// A level the device drives on its pin from `cycle` on.
struct PinEdge {
  uint64_t cycle = 0;
  bool level = false;
};

/// Cycles of `us` microseconds at `f_hz`, rounded to the nearest cycle.
uint64_t us_to_cycles(double us, double f_hz);
/// Microseconds of `cycles` at `f_hz`.
double cycles_to_us(uint64_t cycles, double f_hz);

/// Devantech SRF05 in its separate trigger/echo mode (mode 1): a trigger
/// pulse of at least 10 us starts a ping at its falling edge; echo_delay_us
/// later the echo line goes high for the echo's round-trip time (range x
/// us_per_cm), or for the no-echo pulse (about 30 ms) when nothing answers.
/// A trigger while the echo line is busy is ignored, as on the module.
class Srf05 {
 public:
  struct Config {
    double f_hz = 14745600.0;
    double echo_delay_us = 700.0;    ///< falling trigger edge -> echo high
    double no_echo_us = 30000.0;     ///< echo high time without an echo
    double min_trigger_us = 10.0;    ///< shorter triggers start nothing
  };
  explicit Srf05(Config cfg) : cfg_(cfg) {}

  /// The trigger pin changed to `level` at `cycle`. Returns true when this
  /// edge ends a valid trigger: the caller then gets the reading and calls
  /// start_echo() with it.
  bool on_trigger(bool level, uint64_t cycle);
  /// The reading of the ping just triggered: `echo_us` > 0 is the echo's
  /// width; `echo` false = the no-echo pulse. Schedules the echo line from
  /// the trigger's falling edge.
  void start_echo(bool echo, double echo_us);

  /// The next echo-line change not yet driven, if any; pop_edge() drops it.
  std::optional<PinEdge> next_edge() const;
  void pop_edge();
  /// True from the trigger until the echo line is low again.
  bool busy(uint64_t cycle) const { return cycle < busy_until_; }

  struct Stats {
    uint64_t pings = 0;           ///< valid triggers
    uint64_t short_triggers = 0;  ///< high for less than min_trigger_us
    uint64_t ignored_busy = 0;    ///< triggered while the echo was busy
    double last_trigger_us = 0.0; ///< high time of the last trigger
    double min_trigger_us = 0.0;  ///< shortest valid trigger (0: none yet)
    double last_period_us = 0.0;  ///< between the last two valid triggers
    double min_period_us = 0.0;   ///< shortest such period (0: < 2 pings)
  };
  const Stats& stats() const { return st_; }

 private:
  Config cfg_;
  bool trig_level_ = false;
  uint64_t trig_rise_ = 0;
  uint64_t last_ping_ = 0;
  uint64_t busy_until_ = 0;
  uint64_t ping_fall_ = 0;
  std::deque<PinEdge> edges_;
  Stats st_;
};

/// The heading sentence the compass sends: NMEA 0183 "$<talker><type>,
/// <heading>,..*hh\r\n" with the heading in degrees clockwise from north,
/// `decimals` decimals. The firmware's parser (hil/firmware fw_compass.h)
/// accepts HDG, HDM and HDT from any two-letter talker.
struct CompassFormat {
  std::string talker = "HC";
  std::string type = "HDG";   ///< HDG: heading, empty deviation/variation
  int decimals = 1;           ///< the compass's resolution (0.1 degree)
  double baud = 9600.0;       ///< 8N1
  int bits_per_frame = 10;    ///< start + 8 data + stop
};
/// One sentence for `azimuth_deg` (wrapped to [0, 360) after rounding).
std::string compass_sentence(const CompassFormat& fmt, double azimuth_deg);

/// A serial transmitter: sentences become bytes one character frame apart.
class CompassTx {
 public:
  CompassTx(CompassFormat fmt, double f_hz);
  /// Queues the sentence for `azimuth_deg` to start at `cycle` (or after
  /// the bytes still queued). Returns false (nothing queued) while a
  /// sentence is still being sent.
  bool send(double azimuth_deg, uint64_t cycle);
  struct Byte {
    uint64_t cycle = 0;  ///< when its stop bit ends (it enters the UART)
    uint8_t value = 0;
  };
  std::optional<Byte> next_byte() const;
  void pop_byte();
  uint64_t frame_cycles() const { return frame_; }
  uint64_t sentences() const { return sentences_; }
  const std::string& last_sentence() const { return last_; }

 private:
  CompassFormat fmt_;
  uint64_t frame_;
  std::deque<Byte> q_;
  uint64_t sentences_ = 0;
  std::string last_;
};

/// A single-channel (quadrature-free) encoder: every slot that passes gives
/// one pulse, whichever way the wheel turns, as the robot's encoders do.
/// set_count() gives the World's cumulative signed count; the pulses for
/// the change since the last call are spread evenly over `window` cycles.
class EncoderPulser {
 public:
  explicit EncoderPulser(double f_hz, double pulse_us = 50.0) : f_hz_(f_hz), pulse_us_(pulse_us) {}
  void set_count(int64_t count, uint64_t cycle, uint64_t window);
  std::optional<PinEdge> next_edge() const;
  void pop_edge();
  /// Pulses scheduled so far (= the total variation of the count).
  uint64_t pulses() const { return pulses_; }

 private:
  double f_hz_;
  double pulse_us_;
  bool have_count_ = false;
  int64_t count_ = 0;
  uint64_t pulses_ = 0;
  std::deque<PinEdge> edges_;
};

/// Times a servo PWM pin: each completed high pulse (rising to falling
/// edge) gives its width in us; the period is rise to rise.
class PwmMeter {
 public:
  explicit PwmMeter(double f_hz) : f_hz_(f_hz) {}
  /// Returns the pulse width (us) when this edge completes a pulse.
  std::optional<double> on_edge(bool level, uint64_t cycle);
  double last_high_us() const { return high_us_; }
  double last_period_us() const { return period_us_; }
  uint64_t pulses() const { return pulses_; }

 private:
  double f_hz_;
  bool level_ = false;
  bool have_rise_ = false;
  uint64_t rise_ = 0;
  double high_us_ = 0.0;
  double period_us_ = 0.0;
  uint64_t pulses_ = 0;
};

}  // namespace echorig::avr
