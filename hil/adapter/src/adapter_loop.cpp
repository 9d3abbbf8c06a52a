// echorig-hil: the adapter's run loop (see adapter_loop.hpp).
#include "echorig/hil/adapter_loop.hpp"

#include "echorig/bridge/lcm_shell.hpp"

#include <poll.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

#include "echorig/bridge/bridge.hpp"
#include "echorig/cli.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/hil/adapter_core.hpp"
#include "echorig/hil/serial_port.hpp"
#include "echorig/scenario_io.hpp"

namespace bridge = echorig::bridge;
using echorig::hil::AdapterConfig;
using echorig::hil::AdapterCore;
using echorig::hil::AdapterOptions;
using echorig::hil::LogLine;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFatal = 1;
constexpr int kExitBadInput = 2;

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

int64_t mono_us() {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
int64_t wall_us() {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

class Adapter {
 public:
  Adapter(const AdapterOptions& o, AdapterConfig cfg, const std::string& url)
      : opt_(o), core_(std::move(cfg)), following_(o.run_id != 0), run_id_(o.run_id),
        lcm_(url) {}

  bool lcm_good() { return lcm_.good(); }

  int run() {
    subscribe();
    const int64_t now0 = mono_us();
    next_stats_ = now0 + static_cast<int64_t>(opt_.stats_period_s * 1e6);
    next_open_ = now0;
    info("echorig-hil: port " + opt_.port + " at " + std::to_string(opt_.baud) + " baud, " +
         (opt_.lockstep ? std::string("lockstep (no wall-clock timeouts)")
                        : "SENSOR answer timeout " +
                              std::to_string(core_.answer_timeout_us() / 1000) + " ms"));
    while (!g_signal && !finished_) {
      if (!on_clock()) return kExitBadInput;
      drain();
      // A new link state goes out at once: echorig run starts the sim on
      // "running", and waiting for the next periodic HIL_STATS delayed it.
      if (core_.state() != stats_state_) publish_stats();
      write_some();
      if (!wait_and_read()) return kExitFatal;
    }
    return finish();
  }

 private:
  void subscribe() {
    // LCM's default queue holds 30 messages per subscription and drops the
    // rest when this process is starved of CPU (a replayed log, a loaded
    // machine). Ticks must not be lost silently: keep a deep queue; stale
    // ticks are superseded by the TickAssembler anyway.
    for (lcm::Subscription* sub :
         {lcm_.subscribe(bridge::kChannelSonar, &Adapter::on_sonar, this),
          lcm_.subscribe(bridge::kChannelCompass, &Adapter::on_compass, this),
          lcm_.subscribe(bridge::kChannelEncoders, &Adapter::on_encoders, this),
          lcm_.subscribe(bridge::kChannelSimEvent, &Adapter::on_sim_event, this)}) {
      if (sub != nullptr) sub->setQueueCapacity(bridge::kSubscriptionQueue);
    }
  }

  // Opening the device, the core's timeouts, the statistics. Returns false
  // on a fatal --port (not a serial device).
  bool on_clock() {
    const int64_t now = mono_us();
    if (fd_ < 0 && now >= next_open_) {
      if (!try_open(now)) next_open_ = now + static_cast<int64_t>(opt_.retry_s * 1e6);
      if (fatal_) return false;
    }
    if (now >= core_.next_deadline_us()) core_.on_timer(now);
    if (now >= next_stats_) {
      publish_stats();
      next_stats_ = now + static_cast<int64_t>(opt_.stats_period_s * 1e6);
    }
    return true;
  }

  // Sleeps until LCM or the device has something, or the next deadline.
  // Returns false on a poll failure.
  bool wait_and_read() {
    int64_t until = std::min(core_.next_deadline_us(), next_stats_);
    if (fd_ < 0) until = std::min(until, next_open_);
    const int64_t wait_us = until - mono_us();
    const int timeout_ms =
        wait_us <= 0 ? 0 : static_cast<int>(std::min<int64_t>((wait_us + 999) / 1000, 1000));
    struct pollfd pfd[2] = {{lcm_.getFileno(), POLLIN, 0}, {fd_, 0, 0}};
    const bool serial = fd_ >= 0;
    if (serial)
      pfd[1].events = static_cast<short>(POLLIN | (core_.has_tx() || !txbuf_.empty() ? POLLOUT : 0));
    const int r = ::poll(pfd, serial ? 2 : 1, timeout_ms);
    if (r < 0) {
      if (errno == EINTR) return true;
      std::fprintf(stderr, "echorig-hil: poll: %s\n", std::strerror(errno));
      return false;
    }
    if (r == 0) return true;
    if (pfd[0].revents & POLLIN) {
      // Everything queued, without blocking.
      for (int k = 0; k < 1000 && lcm_.handleTimeout(0) > 0; ++k) {
      }
    }
    if (serial && fd_ >= 0) {
      const size_t got = (pfd[1].revents & POLLIN) ? read_serial() : 0;
      // A hang-up (USB unplug, pty master closed) with nothing left to read.
      if (fd_ >= 0 && got == 0 && (pfd[1].revents & (POLLHUP | POLLERR | POLLNVAL)))
        lost(pfd[1].revents & POLLNVAL ? "invalid fd" : "hang-up");
    }
    return true;
  }

  // Final statistics, then exit.
  int finish() {
    core_.on_timer(mono_us());
    drain();
    write_some();
    publish_stats();
    const bridge::HilStats st = core_.stats();
    info("echorig-hil: " + std::string(finished_ ? "run finished" : "signal") + ": " +
         std::to_string(st.answered) + " ticks answered, " + std::to_string(st.no_answer) +
         " unanswered, " + std::to_string(st.retries) + " retries, " +
         std::to_string(st.resyncs) + " bad frames, median round trip " +
         std::to_string(static_cast<long long>(st.latency_median_us)) + " us");
    if (fd_ >= 0) ::close(fd_);
    return kExitOk;
  }

  void info(const std::string& s) {
    if (!opt_.quiet) std::fprintf(stderr, "%s\n", s.c_str());
  }

  bool try_open(int64_t now) {
    std::string err;
    echorig::hil::OpenError kind;
    int fd = echorig::hil::open_serial(opt_.port, opt_.baud, &err, &kind);
    if (fd < 0) {
      if (kind == echorig::hil::OpenError::NotSerial) {
        std::fprintf(stderr, "echorig-hil: --port %s: %s\n", opt_.port.c_str(), err.c_str());
        fatal_ = true;
        return false;
      }
      if (!open_fail_logged_) {
        std::fprintf(stderr, "echorig-hil: device %s: cannot open (%s): retrying every %g s\n",
                     opt_.port.c_str(), err.c_str(), opt_.retry_s);
        open_fail_logged_ = true;
      }
      return false;
    }
    fd_ = fd;
    open_fail_logged_ = false;
    txbuf_.clear();
    info("echorig-hil: device " + opt_.port + " open");
    core_.on_connected(now);
    return true;
  }

  void lost(const std::string& why) {
    ::close(fd_);
    fd_ = -1;
    txbuf_.clear();
    core_.on_disconnected(mono_us(), why);
    drain();  // the "lost" line before any "cannot open" line
  }

  // Reads what is there (bounded, so LCM is never starved); returns the
  // byte count. With VMIN = VTIME = 0 a tty read returns 0 for "no data":
  // hang-ups show as POLLHUP or an error (EIO) instead.
  size_t read_serial() {
    uint8_t buf[512];
    size_t total = 0;
    for (int k = 0; k < 64; ++k) {
      ssize_t r = ::read(fd_, buf, sizeof buf);
      if (r > 0) {
        total += static_cast<size_t>(r);
        core_.on_serial_bytes(buf, static_cast<size_t>(r), mono_us());
        continue;
      }
      if (r == 0) return total;
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return total;
      lost(std::strerror(errno));
      return total;
    }
    return total;
  }

  void write_some() {
    if (fd_ < 0) return;
    std::vector<uint8_t> more = core_.take_tx();
    txbuf_.insert(txbuf_.end(), more.begin(), more.end());
    while (!txbuf_.empty()) {
      ssize_t w = ::write(fd_, txbuf_.data(), txbuf_.size());
      if (w > 0) {
        txbuf_.erase(txbuf_.begin(), txbuf_.begin() + w);
        continue;
      }
      if (w < 0 && errno == EINTR) continue;
      if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (txbuf_.size() > 8192) {
          std::fprintf(stderr, "echorig-hil: device %s not draining: %zu bytes dropped\n",
                       opt_.port.c_str(), txbuf_.size());
          txbuf_.clear();
        }
        return;
      }
      lost(w < 0 ? std::strerror(errno) : "write returned 0");
      return;
    }
  }

  void publish(const bridge::Datagram& g) {
    lcm_.publish(g.channel, g.data.data(), static_cast<unsigned>(g.data.size()));
  }

  void drain() {
    echorig::hil::Outbox o = core_.take_outbox();
    if (o.empty()) return;
    const int64_t now = wall_us();
    // Answers carry the run id of the ticks they answer; the HIL_* messages
    // are stamped with the wall clock here.
    for (const bridge::WheelCommand& m : o.wheel_cmds) {
      publish(bridge::to_datagram(run_id_, m));
      if (!last_cmd_ || m.tick >= last_cmd_->tick) last_cmd_ = m;
    }
    for (const bridge::ControllerStatus& m : o.controller_status)
      publish(bridge::to_datagram(run_id_, m));
    for (bridge::HilBoot& m : o.boots) {
      m.utime = now;
      publish(bridge::to_datagram(run_id_, m));
    }
    for (bridge::HilStatus& m : o.statuses) {
      m.utime = now;
      publish(bridge::to_datagram(run_id_, m));
    }
    for (bridge::HilError& m : o.errors) {
      m.utime = now;
      publish(bridge::to_datagram(run_id_, m));
    }
    for (const LogLine& l : o.logs) {
      if (l.level == LogLine::Info && opt_.quiet) continue;
      std::fprintf(stderr, "echorig-hil: %s%s\n",
                   l.level == LogLine::Error ? "error: " : (l.level == LogLine::Warn ? "warning: " : ""),
                   l.text.c_str());
    }
  }

  void publish_stats() {
    stats_state_ = core_.state();
    bridge::HilStats s = core_.stats();
    s.utime = wall_us();
    s.connected = fd_ >= 0;
    publish(bridge::to_datagram(run_id_, s));
  }

  void lcm_bad(const std::string& channel, const std::string& why) {
    core_.count_lcm_dropped();
    int64_t now = mono_us();
    if (now >= next_lcm_log_) {
      std::fprintf(stderr, "echorig-hil: warning: malformed %s message dropped: %s\n",
                   channel.c_str(), why.c_str());
      next_lcm_log_ = now + 1000000;
    }
  }

  // Follows one run: --run-id, or the first one whose sensors arrive; others
  // are ignored.
  bool ours(int64_t id) {
    if (!following_) {
      following_ = true;
      run_id_ = id;
    }
    if (id == run_id_) return true;
    if (other_runs_++ == 0)
      std::fprintf(stderr, "echorig-hil: warning: another run (run id %lld) is on this LCM URL; "
                   "following run %lld only\n", static_cast<long long>(id),
                   static_cast<long long>(run_id_));
    return false;
  }

  template <class Part>
  void add_part(const echorig::bridge::Decoded<echorig::bridge::InRun<Part>>& d,
                const std::string& chan) {
    if (!d) {
      lcm_bad(chan, d.error);
      return;
    }
    if (!ours(d->run_id)) return;
    if (d->msg.tick == assembler_.last_complete_tick() && last_frame_ &&
        std::is_same<Part, echorig::bridge::SonarPart>::value) {
      // The sim re-sent a tick it has no answer for: publish our answer
      // again, or give the tick to the MCU again if it never answered.
      if (last_cmd_ && last_cmd_->tick == d->msg.tick) {
        publish(bridge::to_datagram(run_id_, *last_cmd_));
      } else {
        core_.on_sensor_frame(*last_frame_, mono_us());
        drain();
        write_some();
      }
      return;
    }
    std::optional<echorig::SensorFrame> f = assembler_.add(d->msg);
    if (f) {
      last_frame_ = f;
      core_.on_sensor_frame(*f, mono_us());
      drain();
      write_some();  // the tick goes out at once
    }
  }

  void on_sonar(const lcm::ReceiveBuffer* rb, const std::string& chan) {
    add_part(echorig::bridge::decode_sonar(rb->data, rb->data_size), chan);
  }
  void on_compass(const lcm::ReceiveBuffer* rb, const std::string& chan) {
    add_part(echorig::bridge::decode_compass(rb->data, rb->data_size), chan);
  }
  void on_encoders(const lcm::ReceiveBuffer* rb, const std::string& chan) {
    add_part(echorig::bridge::decode_encoders(rb->data, rb->data_size), chan);
  }
  void on_sim_event(const lcm::ReceiveBuffer* rb, const std::string& chan) {
    auto e = echorig::bridge::decode_sim_event(rb->data, rb->data_size);
    if (!e) {
      lcm_bad(chan, e.error);
      return;
    }
    if (!following_ || e->run_id != run_id_) return;
    if (e->msg.type == echorig::SimEventType::RunFinished) {
      info("echorig-hil: SIM_EVENT RUN_FINISHED (" + e->msg.detail + ")");
      finished_ = true;
    }
  }

  AdapterOptions opt_;
  AdapterCore core_;
  bool following_ = false;  // run_id_ is --run-id, or the run of the first sensors seen
  int64_t run_id_ = 0;
  uint64_t other_runs_ = 0;
  std::optional<echorig::SensorFrame> last_frame_;  // the last complete tick
  std::optional<bridge::WheelCommand> last_cmd_;    // the newest answer published
  lcm::LCM lcm_;
  bridge::TickAssembler assembler_;
  int fd_ = -1;
  bool fatal_ = false;
  bool finished_ = false;
  bool open_fail_logged_ = false;
  int64_t next_lcm_log_ = 0;
  int64_t next_stats_ = 0;
  echorig::hil::LinkState stats_state_ = echorig::hil::LinkState::Disconnected;
  int64_t next_open_ = 0;
  std::vector<uint8_t> txbuf_;
};

}  // namespace

namespace echorig {
namespace hil {

int run_adapter(const AdapterOptions& opt) {
  const auto bad_input = [](const std::string& msg) {
    std::fputs(adapter_bad_input_text(msg).c_str(), stderr);
    return kExitBadInput;
  };
  echorig::Scenario scn;
  try {
    scn = opt.scenario_path.empty() ? echorig::default_scenario()
                                    : echorig::load_scenario_file(opt.scenario_path);
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }
  AdapterConfig cfg;
  try {
    cfg.params = echorig::to_core_params(scn);
  } catch (const std::exception& e) {
    return bad_input(scn.source + ": " + e.what());
  }
  double period_ms = scn.sim.control_period * 1000.0;
  if (!(period_ms >= 10.0 && period_ms <= 1000.0)) {
    return bad_input(scn.source + ": sim.control_period: the HIL link needs 0.01..1 s, got " +
                     std::to_string(scn.sim.control_period));
  }
  cfg.link.period_ms = static_cast<uint16_t>(std::lround(period_ms));
  double stale = std::ceil(scn.controller.sensor_timeout_s / scn.sim.control_period - 1e-9);
  cfg.link.stale_periods = static_cast<uint8_t>(std::min(255.0, std::max(1.0, stale)));
  cfg.port = opt.port;
  cfg.lockstep = opt.lockstep;
  cfg.baud = opt.baud;
  if (opt.answer_timeout_s > 0) cfg.answer_timeout_us = static_cast<int64_t>(opt.answer_timeout_s * 1e6);

  echorig::cli::install_stop_handler(on_signal);

  const std::string url = bridge::resolve_lcm_url(opt.lcm_url.empty() ? nullptr : opt.lcm_url.c_str());
  if (const std::string why = bridge::lcm_open_problem(url); !why.empty()) {
    std::fprintf(stderr, "echorig-hil: cannot open LCM at %s: %s\n", url.c_str(), why.c_str());
    return kExitFatal;
  }
  Adapter a(opt, cfg, url);
  if (!a.lcm_good()) {
    std::fprintf(stderr, "echorig-hil: cannot open LCM at %s\n", url.c_str());
    return kExitFatal;
  }
  return a.run();
}

}  // namespace hil
}  // namespace echorig
