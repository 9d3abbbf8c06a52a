// echorig-hil's link logic (see adapter_core.hpp). Pure: no I/O, no clocks.
#include "echorig/hil/adapter_core.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <utility>

#include "echorig/control/core_io.hpp"

namespace echorig {
namespace hil {

namespace {

using bridge::textf;

constexpr size_t kMaxLatencySamples = 1000000;  // 28 h at 100 ms

}  // namespace

const char* link_state_name(LinkState s) {
  switch (s) {
    case LinkState::Disconnected: return "disconnected";
    case LinkState::WaitBoot: return "wait-boot";
    case LinkState::Loading: return "loading";
    case LinkState::Running: return "running";
  }
  return "unknown";
}

std::string reset_cause_text(uint8_t cause) {
  static const struct {
    uint8_t bit;
    const char* name;
  } names[] = {{HIL_RESET_POWER_ON, "power-on"},   {HIL_RESET_EXTERNAL, "external"},
               {HIL_RESET_BROWN_OUT, "brown-out"}, {HIL_RESET_WATCHDOG, "watchdog"},
               {HIL_RESET_JTAG, "jtag"},           {HIL_RESET_SOFTWARE, "software"}};
  std::string s;
  for (const auto& n : names) {
    if (cause & n.bit) {
      if (!s.empty()) s += "+";
      s += n.name;
    }
  }
  if (cause & 0x60u) {
    if (!s.empty()) s += "+";
    s += textf("0x%02x", cause & 0x60u);
  }
  return s.empty() ? "unknown" : s;
}

const char* hil_error_text(int code) {
  switch (code) {
    case HIL_OK: return "ok";
    case HIL_E_CRC: return "crc";
    case HIL_E_FRAMING: return "framing";
    case HIL_E_VERSION: return "version";
    case HIL_E_TYPE: return "type";
    case HIL_E_LENGTH: return "length";
    case HIL_E_VALUE: return "value";
    case HIL_E_PARAMS_INCOMPLETE: return "params-incomplete";
    case HIL_E_PARAMS_INVALID: return "params-invalid";
    case HIL_E_OVERRUN: return "overrun";
    case HIL_E_STALE: return "stale";
    case HIL_E_TICK: return "tick";
    case HIL_E_BUFFER: return "buffer";
    case HIL_E_DIRECTION: return "direction";
    default: return "unknown";
  }
}

int64_t wire_time_us(size_t bytes, int32_t baud) {
  if (baud <= 0) return 0;
  return static_cast<int64_t>(bytes) * 10 * 1000000 / baud;
}

LatencySummary summarize_latency(std::vector<int64_t> v) {
  LatencySummary s;
  s.samples = static_cast<int32_t>(std::min<size_t>(v.size(), INT32_MAX));
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  s.median_us = (n % 2) ? static_cast<double>(v[n / 2])
                        : 0.5 * static_cast<double>(v[n / 2 - 1] + v[n / 2]);
  size_t rank = (99 * n + 99) / 100;  // nearest rank: ceil(0.99 n)
  s.p99_us = static_cast<double>(v[std::max<size_t>(rank, 1) - 1]);
  s.max_us = static_cast<double>(v.back());
  return s;
}

AdapterCore::AdapterCore(AdapterConfig cfg) : cfg_(std::move(cfg)) {
  hil_decoder_init(&dec_);
  answer_timeout_us_ = cfg_.answer_timeout_us;
  if (answer_timeout_us_ <= 0) {
    int64_t wire = wire_time_us(HIL_WIRE_LEN(HIL_LEN_SENSOR) + HIL_WIRE_LEN(HIL_LEN_COMMAND),
                                cfg_.baud);
    answer_timeout_us_ = std::max<int64_t>(30000, 4 * wire);
  }
  sensor_retries_ = cfg_.sensor_retries;
  if (sensor_retries_ < 0) {
    int64_t window = static_cast<int64_t>(cfg_.link.period_ms) * 2500;  // 2.5 periods, us
    sensor_retries_ = static_cast<int>(std::max<int64_t>(2, window / answer_timeout_us_ - 1));
  }
}

void AdapterCore::log(LogLine::Level l, std::string text) {
  out_.logs.push_back(LogLine{l, std::move(text)});
}

void AdapterCore::send_frame(const uint8_t* wire, size_t n) {
  if (n == 0 || state_ == LinkState::Disconnected) return;
  if (tx_.size() + n > cfg_.max_tx_backlog) {
    // The device is not taking bytes: old bytes are worthless now.
    log(LogLine::Warn, textf("device %s: %zu bytes not written, dropped (device not draining)",
                           cfg_.port.c_str(), tx_.size()));
    tx_.clear();
  }
  tx_.insert(tx_.end(), wire, wire + n);
  ++tx_frames_;
  tx_bytes_ += static_cast<int64_t>(n);
}

void AdapterCore::on_connected(int64_t now_us) {
  ++connects_;
  if (connects_ > 1) ++reconnects_;
  state_ = LinkState::WaitBoot;
  hil_decoder_stats_t keep = dec_.stats;  // a fresh byte stream, same counters
  hil_decoder_init(&dec_);
  dec_.stats = keep;
  tx_.clear();
  hello_logged_ = false;
  send_hello(now_us);
}

void AdapterCore::on_disconnected(int64_t now_us, const std::string& why) {
  (void)now_us;
  if (state_ == LinkState::Disconnected) return;
  flush_error_log(now_us, true);
  log(LogLine::Warn, textf("device %s lost (%s): reconnecting", cfg_.port.c_str(), why.c_str()));
  give_up_all("device lost");
  state_ = LinkState::Disconnected;
  tx_.clear();
}

void AdapterCore::send_hello(int64_t now_us) {
  uint8_t wire[HIL_MAX_WIRE];
  send_frame(wire, hil_encode_hello(wire, sizeof wire));
  hello_deadline_us_ = now_us + cfg_.hello_period_us;
}

void AdapterCore::start_loading(int64_t now_us) {
  state_ = LinkState::Loading;
  configured_ = false;
  part_ = HIL_PARAMS_SCALARS;
  part_attempts_ = 0;
  if (cfg_.lockstep) {
    // The newest tick is sent again once the parameters are back: the sim
    // waits for exactly that tick's answer.
    for (Pending& p : older_) give_up(p, "MCU (re)loading parameters");
    older_.clear();
    pending_.attempts = 0;
  } else {
    give_up_all("MCU (re)loading parameters");
  }
  send_part(now_us);
}

void AdapterCore::link_up(int64_t now_us) {
  state_ = LinkState::Running;
  configured_ = true;
  ++params_loads_;
  log(LogLine::Info, textf("link up: parameters applied on the MCU (load %lld)",
                         static_cast<long long>(params_loads_)));
  if (cfg_.lockstep && pending_.active && pending_.attempts == 0) send_sensor(now_us);
}

void AdapterCore::send_part(int64_t now_us) {
  uint8_t wire[HIL_MAX_WIRE];
  size_t n = hil_encode_params(&cfg_.params, &cfg_.link, part_, wire, sizeof wire);
  if (n == 0) {
    log(LogLine::Error, textf("PARAMS part %u cannot be encoded (bad parameters)", part_));
    state_ = LinkState::WaitBoot;
    return;
  }
  send_frame(wire, n);
  ++tx_params_;
  ++part_attempts_;
  part_deadline_us_ = now_us + cfg_.ack_timeout_us;
}

void AdapterCore::send_sensor(int64_t now_us) {
  uint8_t wire[HIL_MAX_WIRE];
  send_frame(wire, hil_encode_sensor(&pending_.input, wire, sizeof wire));
  ++tx_sensor_;
  ++pending_.attempts;
  pending_.sent_us = now_us;
  pending_.deadline_us = now_us + answer_timeout_us_;
}

void AdapterCore::give_up(Pending& p, const char* why) {
  if (!p.active) return;
  ++no_answer_;
  log(LogLine::Warn, textf("tick %lld: no COMMAND from the MCU (%s, %d SENSOR sent)",
                         static_cast<long long>(p.tick), why, p.attempts));
  p.active = false;
}

void AdapterCore::give_up_all(const char* why) {
  for (Pending& p : older_) give_up(p, why);
  older_.clear();
  give_up(pending_, why);
}

void AdapterCore::on_sensor_frame(const SensorFrame& frame, int64_t now_us) {
  ++sensor_ticks_;
  if (state_ != LinkState::Running && cfg_.lockstep) {
    // Held, sent when the link is up (link_up).
    if (pending_.active && frame.tick == pending_.tick) return;
    give_up(pending_, "superseded by a newer tick before the link was up");
    pending_ = Pending{};
    pending_.active = true;
    pending_.tick = frame.tick;
    pending_.utime = frame.utime;
    pending_.input = to_core_input(frame);
    ++not_ready_;
    return;
  }
  if (state_ != LinkState::Running) {
    ++not_ready_;
    if (!not_ready_logged_) {
      log(LogLine::Warn, textf("tick %lld: link not up (%s): sensor ticks not sent until "
                             "the MCU is configured",
                             static_cast<long long>(frame.tick), link_state_name(state_)));
      not_ready_logged_ = true;
    }
    return;
  }
  not_ready_logged_ = false;
  if (pending_.active) {
    if (frame.tick == pending_.tick) return;  // same tick again: keep trying
    // A newer tick (real-time mode, a sim catching up): stop retrying the
    // old one, but publish its answer if it still comes in time.
    pending_.deadline_us = now_us + answer_timeout_us_;
    older_.push_back(pending_);
    while (older_.size() > 4) {
      give_up(older_.front(), "superseded by newer ticks");
      older_.pop_front();
    }
  }
  pending_ = Pending{};
  pending_.active = true;
  pending_.tick = frame.tick;
  pending_.utime = frame.utime;
  pending_.input = to_core_input(frame);
  send_sensor(now_us);
}

void AdapterCore::on_serial_bytes(const uint8_t* data, size_t n, int64_t now_us) {
  while (n > 0) {
    size_t used = 0;
    hil_frame_t f{};
    int rc = hil_decoder_feed_buf(&dec_, data, n, &used, &f);
    data += used;
    n -= used;
    if (rc == HIL_DEC_FRAME) {
      handle_frame(f, now_us);
    } else if (rc == HIL_DEC_ERROR && !error_log_armed_) {
      error_log_armed_ = true;  // log a summary line, at most once a period
      error_log_due_us_ = std::max(now_us, error_log_due_us_);
    }
  }
  if (error_log_armed_ && now_us >= error_log_due_us_) flush_error_log(now_us, false);
}

void AdapterCore::flush_error_log(int64_t now_us, bool force) {
  const hil_decoder_stats_t& s = dec_.stats;
  uint32_t bad = s.resyncs - logged_stats_.resyncs;
  if (bad == 0) {
    error_log_armed_ = false;
    return;
  }
  if (!force && now_us < error_log_due_us_) return;
  log(LogLine::Warn,
      textf("link %s: %u bad frame(s) dropped (crc %u, framing %u, version %u, type %u, "
          "length %u); decoder resynchronised",
          cfg_.port.c_str(), bad, s.crc_errors - logged_stats_.crc_errors,
          s.framing_errors - logged_stats_.framing_errors,
          s.version_errors - logged_stats_.version_errors,
          s.type_errors - logged_stats_.type_errors,
          s.length_errors - logged_stats_.length_errors));
  logged_stats_ = s;
  error_log_armed_ = false;
  error_log_due_us_ = now_us + cfg_.error_log_period_us;
}

void AdapterCore::note_uptime(uint32_t uptime_ms, int64_t now_us, const char* what) {
  (void)what;
  last_uptime_ms_ = uptime_ms;
  last_uptime_at_us_ = now_us;
}

void AdapterCore::handle_frame(const hil_frame_t& f, int64_t now_us) {
  switch (f.type) {
    case HIL_T_COMMAND: {
      ::hil_command_t c;
      if (hil_unpack_command(&f, &c) != HIL_OK) break;
      ++rx_command_;
      handle_command(c, now_us);
      return;
    }
    case HIL_T_BOOT: {
      ::hil_boot_t b;
      if (hil_unpack_boot(&f, &b) != HIL_OK) break;
      ++rx_boot_;
      handle_boot(b, now_us);
      return;
    }
    case HIL_T_STATUS: {
      ::hil_status_t s;
      if (hil_unpack_status(&f, &s) != HIL_OK) break;
      ++rx_status_;
      handle_status(s, now_us);
      return;
    }
    case HIL_T_ACK: {
      ::hil_ack_t a;
      if (hil_unpack_ack(&f, &a) != HIL_OK) break;
      ++rx_ack_;
      handle_ack(a, now_us);
      return;
    }
    case HIL_T_ERROR: {
      ::hil_error_t e;
      if (hil_unpack_error(&f, &e) != HIL_OK) break;
      ++rx_error_;
      bridge::HilError m;
      m.code = e.code;
      m.text = hil_error_text(e.code);
      m.detail = e.detail;
      m.tick = e.tick;
      out_.errors.push_back(m);
      log(LogLine::Warn,
          textf("MCU error: %s (code %u, detail %u, tick %u)", hil_error_text(e.code), e.code,
              e.detail, static_cast<unsigned>(e.tick)));
      return;
    }
    default:
      break;
  }
  // A PC -> MCU type, or values out of range.
  ++unexpected_;
  log(LogLine::Warn, textf("unexpected frame from the MCU: type 0x%02x, %u body bytes: ignored",
                         f.type, f.len));
}

void AdapterCore::handle_boot(const ::hil_boot_t& b, int64_t now_us) {
  ++boots_seen_;
  // A reset: the MCU's uptime went backwards (BOOTs while it waits for
  // PARAMS repeat with growing uptime; a HELLO answer likewise).
  bool reset = seen_boot_ && b.uptime_ms < last_uptime_ms_;
  bool first = !seen_boot_;
  seen_boot_ = true;
  note_uptime(b.uptime_ms, now_us, "BOOT");

  bridge::HilBoot m;
  m.fw_major = b.fw_major;
  m.fw_minor = b.fw_minor;
  m.fw_patch = b.fw_patch;
  m.protocol_version = b.protocol_version;
  m.reset_cause = b.reset_cause;
  m.reset_cause_text = reset_cause_text(b.reset_cause);
  m.board = b.board;
  m.flags = b.flags;
  m.stale_timeout_ms = b.stale_timeout_ms;
  m.uptime_ms = b.uptime_ms;
  m.boots_seen = boots_seen_;
  m.is_reset = reset;
  out_.boots.push_back(m);

  if (b.protocol_version != HIL_PROTOCOL_VERSION) {
    log(LogLine::Warn, textf("MCU speaks protocol version %u, this adapter %u",
                           b.protocol_version, HIL_PROTOCOL_VERSION));
  }
  if (reset) {
    ++mcu_resets_;
    configured_ = false;
    log(LogLine::Warn, textf("MCU reset (cause: %s, uptime %u ms): reloading parameters",
                           m.reset_cause_text.c_str(), static_cast<unsigned>(b.uptime_ms)));
  } else if (first) {
    log(LogLine::Info,
        textf("MCU boot: firmware %u.%u.%u, protocol %u, board %s, reset cause %s, uptime %u ms",
            b.fw_major, b.fw_minor, b.fw_patch, b.protocol_version,
            b.board == HIL_BOARD_ATMEGA162 ? "atmega162"
                                           : (b.board == HIL_BOARD_POSIX ? "posix" : "unknown"),
            m.reset_cause_text.c_str(), static_cast<unsigned>(b.uptime_ms)));
  }

  switch (state_) {
    case LinkState::Disconnected:
      return;  // cannot happen (no bytes while disconnected)
    case LinkState::Loading:
      if (!reset) return;  // a repeated BOOT while we load: carry on
      start_loading(now_us);
      return;
    case LinkState::Running:
      if (!reset && (b.flags & HIL_FLAG_PARAMS_SET) && configured_) return;
      start_loading(now_us);
      return;
    case LinkState::WaitBoot:
      if (!reset && configured_ && (b.flags & HIL_FLAG_PARAMS_SET)) {
        // Reconnected to an MCU that kept running with our parameters.
        state_ = LinkState::Running;
        log(LogLine::Info, textf("link up again: MCU kept its parameters (uptime %u ms)",
                               static_cast<unsigned>(b.uptime_ms)));
        return;
      }
      start_loading(now_us);
      return;
  }
}

void AdapterCore::handle_ack(const ::hil_ack_t& a, int64_t now_us) {
  if (state_ != LinkState::Loading || a.ref_type != HIL_T_PARAMS || a.part != part_) {
    return;  // a duplicate ACK of a resent part, or stale: harmless
  }
  if (a.code != HIL_OK) {
    std::string what = hil_error_text(a.code);
    if (a.code == HIL_E_PARAMS_INVALID) what += std::string(" (") + wf_error_name(a.detail) + ")";
    if (cfg_.lockstep)
      log(LogLine::Error, textf("MCU rejected PARAMS part %u: %s; the link stays down", a.part,
                              what.c_str()));
    else
      log(LogLine::Error, textf("MCU rejected PARAMS part %u: %s; retrying after %lld ms", a.part,
                              what.c_str(), static_cast<long long>(cfg_.hello_period_us / 1000)));
    state_ = LinkState::WaitBoot;
    hello_deadline_us_ = now_us + cfg_.hello_period_us;
    return;
  }
  if (part_ == HIL_PARAMS_APPLY) {
    link_up(now_us);
    return;
  }
  ++part_;
  part_attempts_ = 0;
  send_part(now_us);
}

void AdapterCore::handle_command(const ::hil_command_t& c, int64_t now_us) {
  Pending* p = nullptr;
  if (pending_.active && c.tick == static_cast<uint32_t>(pending_.tick)) {
    p = &pending_;
  } else {
    for (Pending& o : older_) {
      if (o.active && c.tick == static_cast<uint32_t>(o.tick)) p = &o;
    }
  }
  if (p == nullptr) {
    // An answer to a tick given up or already answered (REPEAT of a retry).
    if (!(have_answered_ && c.tick == static_cast<uint32_t>(last_answered_tick_))) ++late_;
    return;
  }
  if (!(c.flags & HIL_FLAG_PARAMS_SET)) {
    // Computed with the MCU's defaults: never forwarded. While we load
    // (after a reset BOOT) the tick waits for the link (lockstep re-sends
    // it then); otherwise the MCU lost our parameters without us seeing its
    // BOOT (corrupted on the line): reload.
    if (!configured_) return;
    log(LogLine::Warn, textf("tick %lld: MCU answers without our parameters (reset not seen?): "
                           "answer dropped, reloading",
                           static_cast<long long>(p->tick)));
    ++mcu_resets_;
    start_loading(now_us);  // gives up the pending ticks
    return;
  }
  const Pending answered = *p;
  p->active = false;
  // The MCU answers in order: ticks older than this one will not be answered.
  const bool newest = (p == &pending_);
  while (!older_.empty() && (newest || older_.front().tick <= answered.tick)) {
    if (older_.front().tick != answered.tick) give_up(older_.front(), "a newer tick was answered");
    older_.pop_front();
  }
  publish_answer(answered, c, now_us);
}

void AdapterCore::publish_answer(const Pending& p, const ::hil_command_t& c, int64_t now_us) {
  if (p.attempts == 1 && latency_us_.size() < kMaxLatencySamples) {
    latency_us_.push_back(now_us - p.sent_us);
  }
  ++answered_;
  have_answered_ = true;
  last_answered_tick_ = p.tick;

  const ServoCommand cmd{c.out.left_pulse_us, c.out.right_pulse_us};
  out_.wheel_cmds.push_back(bridge::WheelCommand{p.tick, p.utime, cmd});

  // The values are computed in float, as the controller_status_t fields
  // they are sent in (the bridge's float cast is then exact).
  bridge::ControllerStatus s;
  s.utime = p.utime;
  s.tick = p.tick;
  s.step = c.out.step;
  s.events = c.out.events;
  s.e_k_m = static_cast<double>(static_cast<float>(c.out.e_k_mm) / 1000.0f);
  s.v1_rad_s = static_cast<double>(static_cast<float>(c.out.v1_mrad_s) / 1000.0f);
  s.v2_rad_s = static_cast<double>(static_cast<float>(c.out.v2_mrad_s) / 1000.0f);
  s.cmd = cmd;
  s.sensors_stale = (c.flags & HIL_FLAG_STALE) != 0;
  s.dropped_messages = static_cast<int32_t>(std::min<int64_t>(lcm_dropped_, INT32_MAX));
  out_.controller_status.push_back(s);
}

void AdapterCore::handle_status(const ::hil_status_t& st, int64_t now_us) {
  bool reset = seen_boot_ && st.uptime_ms < last_uptime_ms_;
  note_uptime(st.uptime_ms, now_us, "STATUS");
  bridge::HilStatus m;
  m.uptime_ms = st.uptime_ms;
  m.steps = st.steps;
  m.last_tick = st.last_tick;
  m.rx_frames = st.rx_frames;
  m.tx_frames = st.tx_frames;
  m.crc_errors = st.crc_errors;
  m.framing_errors = st.framing_errors;
  m.version_errors = st.version_errors;
  m.type_errors = st.type_errors;
  m.length_errors = st.length_errors;
  m.overruns = st.overruns;
  m.stale_stops = st.stale_stops;
  m.last_error = st.last_error;
  m.last_error_text = hil_error_text(st.last_error);
  m.step = static_cast<int8_t>(st.step);
  m.flags = st.flags;
  out_.statuses.push_back(m);
  if (reset && state_ == LinkState::Running) {
    ++mcu_resets_;
    log(LogLine::Warn, textf("MCU reset seen in STATUS (uptime %u ms): reloading parameters",
                           static_cast<unsigned>(st.uptime_ms)));
    start_loading(now_us);
  }
}

void AdapterCore::on_timer(int64_t now_us) {
  if (error_log_armed_ && now_us >= error_log_due_us_) flush_error_log(now_us, false);
  if (cfg_.lockstep) return;  // every answer comes in emulated time
  switch (state_) {
    case LinkState::Disconnected:
      return;
    case LinkState::WaitBoot:
      if (now_us >= hello_deadline_us_) {
        if (!hello_logged_) {
          log(LogLine::Info, textf("waiting for BOOT from the MCU on %s (HELLO every %lld ms)",
                                 cfg_.port.c_str(),
                                 static_cast<long long>(cfg_.hello_period_us / 1000)));
          hello_logged_ = true;
        }
        send_hello(now_us);
      }
      return;
    case LinkState::Loading:
      if (now_us >= part_deadline_us_) {
        if (part_attempts_ > cfg_.ack_retries) {
          log(LogLine::Warn, textf("no ACK for PARAMS part %u after %d tries: back to HELLO",
                                 part_, part_attempts_));
          state_ = LinkState::WaitBoot;
          send_hello(now_us);
          return;
        }
        send_part(now_us);
      }
      return;
    case LinkState::Running:
      while (!older_.empty() && now_us >= older_.front().deadline_us) {
        give_up(older_.front(), "superseded by a newer tick");
        older_.pop_front();
      }
      if (pending_.active && now_us >= pending_.deadline_us) {
        if (pending_.attempts <= sensor_retries_) {
          ++retries_;
          send_sensor(now_us);
        } else {
          give_up(pending_, "timeout");
        }
      }
      return;
  }
}

int64_t AdapterCore::next_deadline_us() const {
  int64_t t = std::numeric_limits<int64_t>::max();
  if (error_log_armed_) t = std::min(t, error_log_due_us_);
  if (cfg_.lockstep) return t;
  switch (state_) {
    case LinkState::Disconnected: break;
    case LinkState::WaitBoot: t = std::min(t, hello_deadline_us_); break;
    case LinkState::Loading: t = std::min(t, part_deadline_us_); break;
    case LinkState::Running:
      if (pending_.active) t = std::min(t, pending_.deadline_us);
      if (!older_.empty()) t = std::min(t, older_.front().deadline_us);
      break;
  }
  return t;
}

std::vector<uint8_t> AdapterCore::take_tx() {
  std::vector<uint8_t> v;
  v.swap(tx_);
  return v;
}

Outbox AdapterCore::take_outbox() {
  Outbox o;
  std::swap(o, out_);
  return o;
}

bridge::HilStats AdapterCore::stats() const {
  bridge::HilStats m;
  m.port = cfg_.port;
  m.baud = cfg_.baud;
  m.state = link_state_name(state_);
  m.connected = state_ != LinkState::Disconnected;
  m.tx_frames = tx_frames_;
  m.tx_bytes = tx_bytes_;
  m.tx_sensor = tx_sensor_;
  m.tx_params = tx_params_;
  const hil_decoder_stats_t& d = dec_.stats;
  m.rx_frames = d.frames_ok;
  m.rx_bytes = d.bytes;
  m.rx_command = rx_command_;
  m.rx_boot = rx_boot_;
  m.rx_status = rx_status_;
  m.rx_ack = rx_ack_;
  m.rx_error = rx_error_;
  m.crc_errors = d.crc_errors;
  m.framing_errors = d.framing_errors;
  m.version_errors = d.version_errors;
  m.type_errors = d.type_errors;
  m.length_errors = d.length_errors;
  m.resyncs = d.resyncs;
  m.unexpected = unexpected_;
  m.sensor_ticks = sensor_ticks_;
  m.not_ready = not_ready_;
  m.answered = answered_;
  m.retries = retries_;
  m.no_answer = no_answer_;
  m.late = late_;
  m.lcm_dropped = lcm_dropped_;
  m.reconnects = reconnects_;
  m.mcu_resets = mcu_resets_;
  m.params_loads = params_loads_;
  LatencySummary l = summarize_latency(latency_us_);
  m.latency_samples = l.samples;
  m.latency_median_us = l.median_us;
  m.latency_p99_us = l.p99_us;
  m.latency_max_us = l.max_us;
  return m;
}

}  // namespace hil
}  // namespace echorig
