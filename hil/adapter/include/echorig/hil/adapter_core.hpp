// echorig-hil's logic, free of I/O: the link state machine between the LCM
// side (sensor ticks in; wheel commands, controller status and the HIL_*
// messages out) and the serial side (bytes of the HIL wire protocol,
// hil/README.md).
//
// AdapterCore speaks plain structs only: SensorFrame in, the bridge's
// WheelCommand / ControllerStatus / Hil* out (echorig/bridge/messages.hpp).
// The shell (adapter_loop.cpp) turns them into LCM datagrams with the
// bridge's encoders, stamped with the run id it follows.
//
// Naming: protocol.h's C structs (::hil_boot_t, ::hil_status_t, ...) are
// global; they are always written with a leading :: here, so a reader never
// mistakes them for LCM messages.
//
// The shell owns the serial fd, the LCM object and the clocks; it feeds
// events into AdapterCore and drains its outbox:
//   on_connected / on_disconnected   device opened / lost
//   on_serial_bytes                  bytes read from the device
//   on_sensor_frame                  a complete tick (TickAssembler)
//   on_timer                         call at next_deadline_us() (or earlier)
//   take_tx / take_outbox            bytes to write, messages to publish, logs
// Every time argument is a monotonic clock in microseconds. Not thread-safe;
// one instance per link. Library target: echorig::hil_adapter_core.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "echorig/bridge/messages.hpp"
#include "echorig/bridge/outbox.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/hil/protocol.h"
#include "echorig/world.hpp"

namespace echorig {
namespace hil {

struct AdapterConfig {
  wf_params_t params{};           // sent as PARAMS SCALARS/LEFT/RIGHT
  hil_link_params_t link{100, 5}; // sent as PARAMS LINK
  std::string port;               // for HIL_STATS and logs only
  int32_t baud = 115200;          // for HIL_STATS and the default timeouts
  int64_t hello_period_us = 1000000;  // HELLO while waiting for BOOT
  int64_t ack_timeout_us = 100000;    // resend a PARAMS part after this
  int ack_retries = 10;               // then back to HELLO
  int64_t answer_timeout_us = 0;      // resend SENSOR after this; 0 = auto:
                                      // max(30 ms, 4 x wire time of a tick)
  int sensor_retries = -1;            // resends of one SENSOR, then give up;
                                      // < 0 = auto: as many as fit in 2.5
                                      // control periods (at least 2)
  int64_t error_log_period_us = 1000000;  // bad-frame log lines at most this often
  bool lockstep = false;              // the device is an emulated board in lockstep
                                      // (echorig-avr --speed lockstep): its time
                                      // advances only with the frames sent to it, so
                                      // every frame is answered in emulated time and
                                      // no wall-clock timeout applies: HELLO, PARAMS
                                      // parts and SENSOR frames are sent once and
                                      // waited for; a tick that arrives before the
                                      // link is up, or while the MCU reloads after a
                                      // reset, is sent when it is up; no tick is
                                      // ever given up
  size_t max_tx_backlog = 4096;       // bytes; more = device not draining
};

// Link states (HIL_STATS.state).
enum class LinkState { Disconnected, WaitBoot, Loading, Running };
const char* link_state_name(LinkState s);

// Names for log lines and LCM text fields.
std::string reset_cause_text(uint8_t cause);  // "watchdog", "power-on+brown-out", "unknown"
const char* hil_error_text(int code);         // "crc", "stale", ...

using LogLine = bridge::LogLine;

// What the shell must publish (utime fields are left 0: the shell stamps the
// HIL_* messages with its wall clock; wheel commands and controller status
// carry the sensor tick's utime already).
struct Outbox {
  std::vector<bridge::WheelCommand> wheel_cmds;
  std::vector<bridge::ControllerStatus> controller_status;
  std::vector<bridge::HilBoot> boots;
  std::vector<bridge::HilStatus> statuses;
  std::vector<bridge::HilError> errors;
  std::vector<LogLine> logs;
  bool empty() const {
    return wheel_cmds.empty() && controller_status.empty() && boots.empty() &&
           statuses.empty() && errors.empty() && logs.empty();
  }
};

class AdapterCore {
 public:
  explicit AdapterCore(AdapterConfig cfg);

  // The device is open (sends 0x00 + HELLO) / gone (drops pending work).
  void on_connected(int64_t now_us);
  void on_disconnected(int64_t now_us, const std::string& why);
  // Bytes read from the device.
  void on_serial_bytes(const uint8_t* data, size_t n, int64_t now_us);
  // A complete sensor tick from LCM.
  void on_sensor_frame(const SensorFrame& frame, int64_t now_us);
  // Timeouts (HELLO, PARAMS, SENSOR retries, bad-frame log). Cheap; call it
  // whenever next_deadline_us() has passed.
  void on_timer(int64_t now_us);
  // Earliest time on_timer has work, INT64_MAX if none.
  int64_t next_deadline_us() const;

  // Bytes to write to the device, in order (moved out).
  std::vector<uint8_t> take_tx();
  bool has_tx() const { return !tx_.empty(); }
  // Messages and log lines since the last call (moved out).
  Outbox take_outbox();

  // The statistics message (utime left 0; latency over the run).
  bridge::HilStats stats() const;
  // Counters for the shell (lcm_dropped) and tests.
  void count_lcm_dropped() { ++lcm_dropped_; }
  LinkState state() const { return state_; }
  const hil_decoder_stats_t& decoder_stats() const { return dec_.stats; }
  int64_t answer_timeout_us() const { return answer_timeout_us_; }
  int sensor_retries() const { return sensor_retries_; }

 private:
  struct Pending {
    bool active = false;
    int64_t tick = 0;
    int64_t utime = 0;
    wf_input_t input{};
    int attempts = 0;
    int64_t sent_us = 0;
    int64_t deadline_us = 0;  // retry (newest) / give up (superseded)
  };

  void log(LogLine::Level l, std::string text);
  void send_frame(const uint8_t* wire, size_t n);
  void send_hello(int64_t now_us);
  void start_loading(int64_t now_us);
  void send_part(int64_t now_us);
  void send_sensor(int64_t now_us);
  void link_up(int64_t now_us);
  void give_up(Pending& p, const char* why);
  void give_up_all(const char* why);
  void publish_answer(const Pending& p, const ::hil_command_t& c, int64_t now_us);
  void handle_frame(const hil_frame_t& f, int64_t now_us);
  void handle_boot(const ::hil_boot_t& b, int64_t now_us);
  void handle_ack(const ::hil_ack_t& a, int64_t now_us);
  void handle_command(const ::hil_command_t& c, int64_t now_us);
  void handle_status(const ::hil_status_t& s, int64_t now_us);
  void note_uptime(uint32_t uptime_ms, int64_t now_us, const char* what);
  void flush_error_log(int64_t now_us, bool force);

  AdapterConfig cfg_;
  int64_t answer_timeout_us_ = 0;
  int sensor_retries_ = 2;
  LinkState state_ = LinkState::Disconnected;
  hil_decoder_t dec_{};
  std::vector<uint8_t> tx_;
  Outbox out_;

  // Loading.
  uint8_t part_ = 0;
  int part_attempts_ = 0;
  int64_t part_deadline_us_ = 0;
  int64_t hello_deadline_us_ = 0;
  bool hello_logged_ = false;

  // MCU identity / reset detection.
  bool seen_boot_ = false;
  bool configured_ = false;  // our PARAMS applied on this MCU since its boot
  uint32_t last_uptime_ms_ = 0;
  int64_t last_uptime_at_us_ = 0;
  int32_t boots_seen_ = 0;

  // Ticks.
  Pending pending_;              // the newest tick: retried until answered
  std::deque<Pending> older_;    // superseded ticks whose answer may still come
  bool have_answered_ = false;
  int64_t last_answered_tick_ = -1;
  bool not_ready_logged_ = false;

  // Bad-frame log rate limit.
  hil_decoder_stats_t logged_stats_{};
  int64_t error_log_due_us_ = 0;
  bool error_log_armed_ = false;

  // Counters.
  int64_t tx_frames_ = 0, tx_bytes_ = 0, tx_sensor_ = 0, tx_params_ = 0;
  int64_t rx_command_ = 0, rx_boot_ = 0, rx_status_ = 0, rx_ack_ = 0, rx_error_ = 0;
  int64_t unexpected_ = 0;
  int64_t sensor_ticks_ = 0, not_ready_ = 0, answered_ = 0, retries_ = 0,
          no_answer_ = 0, late_ = 0, lcm_dropped_ = 0;
  int64_t reconnects_ = 0, connects_ = 0, mcu_resets_ = 0, params_loads_ = 0;
  std::vector<int64_t> latency_us_;  // round trips of first attempts
};

// Latency summary of samples (us): median, p99 (nearest rank), max; zeros if
// empty. Exposed for tests.
struct LatencySummary {
  double median_us = 0, p99_us = 0, max_us = 0;
  int32_t samples = 0;
};
LatencySummary summarize_latency(std::vector<int64_t> samples);

// Wire time of n bytes at baud (8N1, 10 bits per byte), microseconds.
int64_t wire_time_us(size_t bytes, int32_t baud);

}  // namespace hil
}  // namespace echorig
