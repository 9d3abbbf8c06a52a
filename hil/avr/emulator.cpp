// echorig-avr: the emulator loop (see emulator.hpp).
#include "emulator.hpp"

#include <poll.h>
#include <sys/resource.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <lcm/lcm-cpp.hpp>

#include "board.hpp"
#include "echorig/bridge/lcm_shell.hpp"
#include "echorig/bridge/codec.hpp"
#include "echorig/cli.hpp"
#include "lockstep_gate.hpp"
#include "pty_bridge.hpp"

namespace echorig::avr {
namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

uint64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<uint64_t>(ts.tv_nsec);
}

// CPU time of this process so far (user + system), seconds.
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return s(ru.ru_utime) + s(ru.ru_stime);
}

struct TickSummary {
  size_t n = 0;
  uint32_t min = 0, median = 0, max = 0;
};

TickSummary summarize(std::vector<uint32_t> v) {
  TickSummary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = v[v.size() / 2];
  return s;
}

// Publishes the measured pins on AVR_PINS after every completed PWM period
// (the bridge encodes the message). Coalescing (lockstep), only the newest
// state goes out, once per flush(): every datagram wakes every process on
// the bus, and ten servo periods per control tick would outnumber the run's
// own messages.
class PinsPublisher {
 public:
  PinsPublisher(Board& b, lcm::LCM& lcm, bool coalesce) : b_(b), lcm_(lcm), coalesce_(coalesce) {
    for (const auto& c : b.pins()) {
      bridge::AvrPin p;
      p.port = static_cast<int8_t>(c.spec.port);
      p.bit = static_cast<int8_t>(c.spec.bit);
      msg_.pins.push_back(p);
    }
    b.on_period = [this](size_t idx) {
      if (coalesce_)
        pending_ = idx;
      else
        publish(idx);
    };
  }

  void flush() {
    if (pending_ == kNone) return;
    publish(pending_);
    pending_ = kNone;
  }

 private:
  static constexpr size_t kNone = SIZE_MAX;

  void publish(size_t idx) {
    const auto& ch = b_.pins();
    const auto& ticks = b_.tick_cycles();
    for (; seen_ < ticks.size(); seen_++) {
      const uint32_t t = ticks[seen_];
      if (seen_ == 0 || t < tmin_) tmin_ = t;
      tmax_ = std::max(tmax_, t);
    }
    msg_.cycle = static_cast<int64_t>(b_.cycle());
    msg_.utime = static_cast<int64_t>(b_.emulated_seconds() * 1e6);
    msg_.f_cpu_hz = b_.frequency();
    msg_.resets = static_cast<int32_t>(b_.resets());
    msg_.updated = static_cast<int8_t>(idx);
    for (size_t i = 0; i < ch.size(); i++) {
      bridge::AvrPin& p = msg_.pins[i];
      p.high_us = ch[i].have_rise || ch[i].periods ? ch[i].high_us : 0.0;
      p.period_us = ch[i].period_us;
      p.edges = static_cast<int64_t>(ch[i].edges);
      p.periods = static_cast<int64_t>(ch[i].periods);
    }
    msg_.ticks = static_cast<int64_t>(ticks.size());
    msg_.tick_cycles_last = ticks.empty() ? 0 : static_cast<int32_t>(ticks.back());
    msg_.tick_cycles_min = static_cast<int32_t>(tmin_);
    msg_.tick_cycles_max = static_cast<int32_t>(tmax_);
    const bridge::Datagram g = bridge::to_datagram(msg_);
    lcm_.publish(g.channel, g.data.data(), static_cast<unsigned>(g.data.size()));
  }

  Board& b_;
  lcm::LCM& lcm_;
  const bool coalesce_;
  size_t pending_ = kNone;
  bridge::AvrPins msg_;
  size_t seen_ = 0;
  uint32_t tmin_ = 0, tmax_ = 0;
};

// The run loop: emulated time in chunks of 100 us (lockstep: up to the
// period boundary or a finished MCU frame), the pty serviced after each,
// and the pacing the options ask for.
class Emulator {
 public:
  Emulator(const AvrOptions& o, Board& b, PtyBridge& pty, FILE* ulog, PinsPublisher& pins)
      : o_(o), b_(b), pty_(pty), ulog_(ulog), pins_(pins),
        chunk_(std::max<uint64_t>(1, b.frequency() / 10000)),
        stop_cycle_(o.stop_after > 0 ? static_cast<uint64_t>(o.stop_after * b.frequency())
                                     : UINT64_MAX),
        gate_(static_cast<uint64_t>(o.lockstep_ms * 1e-3 * static_cast<double>(b.frequency()))) {
    // Paced to the wall clock: never let a sleeping MCU run ahead by more
    // than one slice, or host bytes would enter the UART late.
    if (o.speed > 0) b.set_wake_period(chunk_);
    // Lockstep: host bytes enter only at boundaries, so nothing needs a
    // slice; the MCU runs to the boundary and stops early only to pass a
    // finished frame on at once.
    if (lockstep()) b.set_stop_at_frame_end(true);
  }

  // Returns the exit status.
  int run() {
    wall0_ = now_ns();
    while (!g_stop) {
      const int st = run_chunk();
      if (st != 0) return st;
      note_resets();
      service_link();
      if (b_.cycle() >= stop_cycle_) break;
      if (lockstep()) {
        if (b_.cycle() >= gate_.budget()) at_boundary();
      } else if (o_.speed > 0) {
        pace_wall();
      }
    }
    return 0;
  }

  double wall_seconds() const { return static_cast<double>(now_ns() - wall0_) * 1e-9; }
  uint64_t discarded_before_host() const { return gate_.discarded(); }

 private:
  bool lockstep() const { return o_.speed < 0; }

  int run_chunk() {
    const uint64_t target =
        std::min(lockstep() ? gate_.budget() : b_.cycle() + chunk_, stop_cycle_);
    const int st = target > b_.cycle() ? b_.run_until(target) : 0;
    if (st == 1) {
      fprintf(stderr, "echorig-avr: firmware crashed at cycle %llu (simavr cpu_Crashed)\n",
              static_cast<unsigned long long>(b_.cycle()));
    } else if (st == 2) {
      fprintf(stderr,
              "echorig-avr: firmware halted at cycle %llu (sleep with interrupts "
              "disabled, or stopped)\n",
              static_cast<unsigned long long>(b_.cycle()));
    }
    return st == 0 ? 0 : 1;
  }

  void note_resets() {
    if (b_.resets() == last_resets_) return;
    last_resets_ = b_.resets();
    if (!o_.quiet)
      fprintf(stderr, "echorig-avr: MCU reset #%u (watchdog or software) at %.6f s\n",
              last_resets_, b_.emulated_seconds());
  }

  void log_bytes(char dir, const uint8_t* p, size_t n) {
    if (!ulog_) return;
    fprintf(ulog_, "%.1f %c", b_.emulated_seconds() * 1e6, dir);
    for (size_t i = 0; i < n; i++) fprintf(ulog_, " %02x", p[i]);
    fputc('\n', ulog_);
  }

  // The link, both ways. In lockstep host bytes wait in the gate, so they
  // are read only at a boundary, and the MCU's bytes go out as whole frames
  // (one write and one wake-up of the host per frame, not per byte); what
  // is left goes out at the boundary.
  void service_link() {
    const bool boundary = !lockstep() || b_.cycle() >= gate_.budget();
    size_t n;
    while (boundary && (n = pty_.read_some(buf_, sizeof buf_)) > 0) {
      log_bytes('>', buf_, n);
      if (lockstep())
        gate_.hold(buf_, n);
      else
        b_.uart_push(buf_, n);
    }
    while ((n = b_.uart_take(buf_, sizeof buf_)) > 0) {
      if (lockstep() && !gate_.host_seen()) {
        gate_.discard(n);
        continue;
      }
      log_bytes('<', buf_, n);
      if (lockstep())
        tx_.insert(tx_.end(), buf_, buf_ + n);
      else
        pty_.write(buf_, n);
    }
    const size_t whole = boundary ? tx_.size() : whole_frames_end(tx_.data(), tx_.size());
    if (whole > 0) {
      pty_.write(tx_.data(), whole);
      tx_.erase(tx_.begin(), tx_.begin() + static_cast<std::ptrdiff_t>(whole));
    }
    if (pty_.has_pending()) pty_.flush();
  }

  // Lockstep, at the end of the granted period: let the held whole frames
  // in and grant the next period, or wait for the host as long as it takes.
  // No wall-clock limit: emulated time stands still while the host is
  // silent, so a stalled or loaded host cannot change what the firmware
  // sees (echorig run ends a run that is stuck for good).
  void at_boundary() {
    pins_.flush();
    std::vector<uint8_t> frames = gate_.release(b_.cycle());
    if (!frames.empty()) {
      b_.uart_push(frames.data(), frames.size());
      return;
    }
    pollfd pfd{pty_.master_fd(), POLLIN, 0};
    timespec ts{0, 20000000};  // 20 ms: only how often g_stop is looked at
    ppoll(&pfd, 1, &ts, nullptr);
  }

  void pace_wall() {
    const double emu_ns =
        static_cast<double>(b_.cycle()) * 1e9 / static_cast<double>(b_.frequency());
    const uint64_t due = wall0_ + static_cast<uint64_t>(emu_ns / o_.speed);
    const uint64_t now = now_ns();
    if (due <= now + 200000) return;  // ahead by <= 200 us: go on
    const uint64_t wait = std::min<uint64_t>(due - now, 50000000ull);
    timespec ts{static_cast<time_t>(wait / 1000000000ull), static_cast<long>(wait % 1000000000ull)};
    pollfd pfd{pty_.master_fd(), POLLIN, 0};  // input wakes us
    ppoll(&pfd, 1, &ts, nullptr);
  }

  const AvrOptions& o_;
  Board& b_;
  PtyBridge& pty_;
  FILE* ulog_;
  PinsPublisher& pins_;
  const uint64_t chunk_;
  const uint64_t stop_cycle_;
  LockstepGate gate_;
  uint64_t wall0_ = 0;
  uint32_t last_resets_ = 0;
  uint8_t buf_[4096];
  std::vector<uint8_t> tx_;  // lockstep: MCU bytes not yet a whole frame
};

void print_summary(const Board& b, double wall_s) {
  const double emu_s = b.emulated_seconds();
  const double mhz = wall_s > 0 ? static_cast<double>(b.cycle()) / wall_s / 1e6 : 0.0;
  fprintf(stderr,
          "echorig-avr: %.3f s emulated in %.3f s wall (%.1f emulated MHz, x%.2f real "
          "time), %u resets\n",
          emu_s, wall_s, mhz, wall_s > 0 ? emu_s / wall_s : 0.0, b.resets());
  const TickSummary ts = summarize(b.tick_cycles());
  if (ts.n)
    fprintf(stderr, "echorig-avr: control ticks %zu, cycles min %u median %u max %u\n", ts.n,
            ts.min, ts.median, ts.max);
}

// The --report JSON. Returns false (with a message) when it cannot be written.
bool write_report(const std::string& path, const std::string& elf, const Board& b, double wall_s,
                  int rc) {
  const TickSummary ts = summarize(b.tick_cycles());
  nlohmann::ordered_json j;
  j["firmware"] = elf;
  j["f_cpu_hz"] = b.frequency();
  j["cycles"] = b.cycle();
  j["active_cycles"] = b.active_cycles();
  j["emulated_s"] = b.emulated_seconds();
  j["wall_s"] = wall_s;
  j["cpu_s"] = cpu_seconds();
  j["emulated_mhz"] = wall_s > 0 ? static_cast<double>(b.cycle()) / wall_s / 1e6 : 0.0;
  j["resets"] = b.resets();
  j["exit"] = rc;
  j["ticks"] = {{"count", ts.n}, {"min", ts.min}, {"median", ts.median}, {"max", ts.max}};
  j["pins"] = nlohmann::json::array();
  for (const auto& c : b.pins())
    j["pins"].push_back({{"pin", c.spec.name}, {"high_us", c.high_us},
                         {"period_us", c.period_us}, {"edges", c.edges},
                         {"periods", c.periods}});
  std::ofstream f(path);
  if (f) f << j.dump(2) << "\n";
  if (!f) {
    fprintf(stderr, "echorig-avr: --report %s: %s\n", path.c_str(), strerror(errno));
    return false;
  }
  return true;
}

std::unique_ptr<Board> load_board(const AvrOptions& o) {
  Board::Options opt;
  opt.elf = o.elf;
  opt.freq_override = o.freq;
  opt.quiet = o.quiet;
  opt.pins = o.pins;
  std::string err;
  std::unique_ptr<Board> board = Board::load(opt, &err);
  if (!board) {
    fprintf(stderr, "echorig-avr: %s\n", err.c_str());
    return board;
  }
  if (!board->elf_info().confirmed && !o.quiet)
    fprintf(stderr,
            "echorig-avr: warning: %s names no MCU (.mmcu, device note or .signature);"
            " assuming it was built for the ATmega162\n",
            o.elf.c_str());
  return board;
}

std::string speed_text(double speed) {
  return speed == 0.0 ? "max" : speed < 0 ? "lockstep" : std::to_string(speed);
}

}  // namespace

int run_emulator(const AvrOptions& o) {
  std::unique_ptr<Board> board = load_board(o);
  if (!board) return 2;
  const std::string url = resolve_avr_lcm_url(o.lcm_url);
  if (const std::string why = echorig::bridge::lcm_open_problem(url); !why.empty()) {
    fprintf(stderr, "echorig-avr: cannot open LCM URL '%s': %s\n", url.c_str(), why.c_str());
    return 2;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    fprintf(stderr, "echorig-avr: cannot open LCM URL '%s'\n", url.c_str());
    return 2;
  }
  std::unique_ptr<FILE, int (*)(FILE*)> ulog(nullptr, fclose);
  if (!o.uart_log.empty()) {
    ulog.reset(fopen(o.uart_log.c_str(), "w"));
    if (!ulog) {
      fprintf(stderr, "echorig-avr: --uart-log %s: %s\n", o.uart_log.c_str(), strerror(errno));
      return 2;
    }
  }
  PtyBridge pty;
  const PtyError perr = pty.open(o.pty_link);
  if (!perr.message.empty()) {
    fprintf(stderr, "echorig-avr: pty: %s\n", perr.message.c_str());
    return perr.bad_input ? 2 : 1;
  }
  echorig::cli::install_stop_handler(on_signal);  // no SA_RESTART: ppoll returns
  printf("pty: %s\n", pty.slave_name().c_str());
  fflush(stdout);
  if (!o.quiet)
    fprintf(stderr, "echorig-avr: %s on ATmega162 @ %u Hz, USART0 on %s%s%s, speed %s\n",
            o.elf.c_str(), board->frequency(), pty.slave_name().c_str(),
            o.pty_link.empty() ? "" : " -> ", o.pty_link.c_str(), speed_text(o.speed).c_str());

  PinsPublisher pins(*board, lcm, o.speed < 0);
  Emulator emu(o, *board, pty, ulog.get(), pins);
  int rc = emu.run();
  ulog.reset();
  const double wall_s = emu.wall_seconds();
  if (!o.quiet) print_summary(*board, wall_s);
  if (!o.report.empty() && !write_report(o.report, o.elf, *board, wall_s, rc) && rc == 0) rc = 1;
  return rc;
}

}  // namespace echorig::avr
