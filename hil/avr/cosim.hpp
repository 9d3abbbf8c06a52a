// echorig-avr co-simulation: the robot's own firmware (robot mode,
// echorig-fw-robot.elf) in the emulated ATmega162, closed-loop against the
// World at pin level, in one process.
//
// Emulated time is the master, and the only clock: the chip runs one
// physics step (scenario sim.physics_dt) of emulated cycles, then the World
// steps once; nothing waits on a wall clock, so a run is the same bytes
// every time. Within a step the devices (devices.hpp) act at exactly their
// cycle through simavr cycle timers:
//   SRF05 x6   triggers PC0..PC5 watched; at a trigger's falling edge the
//              World is pinged for that sensor at that instant (its state of
//              the current physics step); echo on PA0..PA5 after
//              echo_delay_us, echo_us wide (or the 30 ms no-echo pulse)
//   compass    one heading sentence per compass reading (compass.rate_hz)
//              into USART1 at the compass's baud rate
//   encoders   the World's wheel rotation as pulses on T0 (PB0, left) and
//              INT0 (PD2, right), spread over the next physics step
//   servos     OC1A (PD5, left) and OC1B (PE2, right) pulse widths timed
//              from the pin edges become the World's command from the next
//              physics step on
// Before the World starts, the firmware boots and gets the scenario's
// control parameters over USART0 (PARAMS parts, each acknowledged), as
// echorig-hil would send them; afterwards USART0 carries the firmware's
// COMMAND telemetry, which gives the controller status of each tick.
//
// What is recorded per control tick equals the other modes (report.hpp):
// ROBOT_STATE, the latest sonar readings, the command the servos see, the
// firmware's latest step and events; summary controller "firmware-robot".
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "devices.hpp"
#include "echorig/report/report.hpp"
#include "echorig/scenario.hpp"

namespace echorig {
class World;
}

namespace echorig::avr {

class Board;

class CoSim {
 public:
  struct Options {
    std::string elf;           ///< robot-mode firmware
    Scenario scenario;         ///< validated
    CompassFormat compass;     ///< the compass's sentence and baud rate
    bool quiet = false;
    int64_t run_id = 0;        ///< carried by published messages
    /// Called with each message of the run (channel, encoded LCM payload);
    /// empty: nothing is published.
    std::function<void(const char*, const std::string&)> publish;
    /// Where tests look in (the chip stands at that instruction):
    ///   Ping     a valid trigger of sensor `arg`, before its new echo
    ///   Compass  a new compass sentence is about to be sent
    ///   Step     a physics step is done (World stepped, command set)
    enum class Hook { Ping, Compass, Step };
    std::function<void(const CoSim&, Hook, int arg)> observe;
  };

  /// Loads the firmware (err: why not; a bad input). nullptr on failure.
  static std::unique_ptr<CoSim> create(const Options& o, std::string* err);
  ~CoSim();

  /// Boots the firmware, loads the parameters and runs the scenario to its
  /// end. Returns 0 when the run ended (target or duration), 1 when the
  /// firmware crashed, halted or did not answer (in emulated time), 2 when
  /// it refused the scenario's parameters; *err says why.
  int run(std::string* err);

  const report::RunRecorder& recorder() const { return rec_; }
  report::Summary summary() const;

  // ---- what the pins saw (for tests and reports) ----
  struct Ping {
    int sensor = 0;
    uint64_t trigger_rise = 0, trigger_fall = 0;  // cycles
    bool echo = false;
    int32_t echo_us = 0;                          // the World's reading
    double range_m = -1.0;                        // its range (-1: no echo)
  };
  struct EchoPulse {
    int sensor = 0;
    uint64_t rise = 0, fall = 0;  // cycles, as the PA pin changed
  };
  struct Pwm {
    uint64_t cycle = 0;      // falling edge
    int channel = 0;         // 0 = left (OC1A), 1 = right (OC1B)
    double high_us = 0.0;
    double period_us = 0.0;
  };
  struct Command {
    uint64_t cycle = 0;      // when its last byte left USART0
    uint32_t tick = 0;       // the firmware's own control tick
    uint16_t left_us = 0, right_us = 0;
    uint8_t step = 0, events = 0;
  };
  struct CompassSent {
    uint64_t cycle = 0;
    double azimuth_deg = 0.0;  // the World's reading
    std::string sentence;
  };
  const std::vector<Ping>& pings() const { return pings_; }
  const std::vector<EchoPulse>& echo_pulses() const { return echoes_; }
  const std::vector<Pwm>& pwm() const { return pwm_; }
  const std::vector<Command>& commands() const { return commands_; }
  const std::vector<CompassSent>& compass_sent() const { return compass_; }
  const Srf05& sonar(int i) const { return *srf_[static_cast<size_t>(i)]; }
  uint64_t encoder_pulses(int side) const { return enc_[static_cast<size_t>(side)].pulses(); }
  /// Encoder pulses already driven on the pin (rising edges).
  uint64_t encoder_pulses_driven(int side) const { return driven_rises_[side]; }
  /// A byte of the chip's data space (registers, SRAM).
  uint8_t peek(uint16_t addr) const;
  /// Writes a byte of SRAM (tests: a firmware setting it has no command
  /// for); between two instructions, so the firmware never sees half of it.
  void poke(uint16_t addr, uint8_t v);
  /// The World's cumulative encoder counts at the last step (left, right).
  int32_t world_ticks(int side) const { return side == 0 ? world_left_ : world_right_; }
  /// The firmware's encoder counts read from its RAM (nullopt: symbols not
  /// found in the ELF).
  std::optional<uint32_t> firmware_ticks(int side) const;
  /// USART1's frame time as the firmware configured it, in cycles.
  uint64_t uart1_cycles_per_frame() const;
  uint64_t frame_cycles_compass() const { return tx_.frame_cycles(); }
  /// Compass bytes lost because USART1 runs at another baud rate.
  uint64_t compass_bytes_garbled() const { return compass_garbled_; }
  double frequency() const { return f_hz_; }
  uint64_t cycle() const;
  /// Cycle at which the World's time 0 began.
  uint64_t world_start_cycle() const { return c0_; }

 private:
  CoSim(const Options& o);
  struct Glue;
  friend struct Glue;
  void hook_pins();
  int boot(std::string* err);
  int load_params(std::string* err);
  int run_until(uint64_t cycle, std::string* err);
  bool run_for_frame(uint8_t type, uint8_t part, double limit_s, std::string* err,
                     uint8_t* ack_code);
  int run_ticks(std::string* err);
  int run_period(std::string* err);
  int run_physics_step(bool last_of_period, std::string* err);
  void record_tick(const RobotState& st);
  void finish(const std::string& reason);
  void drain_link();
  void publish_tick(const RobotState& st);
  void arm();
  uint64_t dispatch(uint64_t now);
  void drive_devices(uint64_t now);
  uint64_t next_event() const;
  void on_trigger(int i, bool level);
  void on_echo_pin(int i, bool level);
  void on_pwm(int ch, bool level);
  void fire_pending_pings(uint64_t now);
  bool uart1_matches_compass() const;

  Options o_;
  std::unique_ptr<Board> board_;
  std::unique_ptr<World> world_;
  report::RunRecorder rec_;
  double f_hz_ = 14745600.0;
  uint64_t c0_ = 0;
  uint64_t dt_cycles_ = 0;
  std::vector<std::unique_ptr<Srf05>> srf_;
  std::vector<EncoderPulser> enc_;
  CompassTx tx_;
  std::vector<PwmMeter> meter_;
  std::vector<std::unique_ptr<Glue>> glue_;
  uint8_t pending_ping_ = 0;   // sensors whose trigger just fell
  uint64_t pending_ping_cycle_ = 0;
  bool armed_ = false;
  uint64_t armed_at_ = 0;
  bool in_dispatch_ = false;
  int64_t next_compass_us_ = 0;
  int64_t compass_period_us_ = 0;
  int32_t world_left_ = 0, world_right_ = 0;
  double cmd_left_us_ = 1500.0, cmd_right_us_ = 1500.0;
  ServoCommand applied_;
  bool have_pwm_[2] = {false, false};
  // USART0 frames from the firmware
  std::vector<uint8_t> link_buf_;
  struct Decoder;
  std::unique_ptr<Decoder> dec_;
  int last_ack_part_ = -1;
  uint8_t last_ack_code_ = 0;
  bool boot_seen_ = false;
  // controller status since the last tick
  bool have_status_ = false;
  uint8_t status_step_ = 0, status_events_ = 0;
  int16_t status_ek_mm_ = 0;
  std::vector<Ping> pings_;
  std::vector<EchoPulse> echoes_;
  std::vector<Pwm> pwm_;
  std::vector<Command> commands_;
  std::vector<CompassSent> compass_;
  uint64_t echo_rise_[6] = {0, 0, 0, 0, 0, 0};
  uint64_t driven_rises_[2] = {0, 0};
  uint64_t compass_garbled_ = 0;
  std::optional<uint16_t> sym_enc_left_, sym_enc_right_;
};

}  // namespace echorig::avr
