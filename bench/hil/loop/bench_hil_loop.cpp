// bench_hil_loop: the firmware-in-the-loop figures (a plain
// reporting program, not a pass/fail test). Prints a Markdown report (and
// writes it to --out FILE) with:
//
//  (a) the firmware's control-step cost in CPU cycles per tick over a full
//      paper run: echorig-avr's own per-tick report, and per SENSOR tick
//      from an in-process replay of the very frames the MCU received; the
//      cost of wf_step alone on the ATmega162 (bench firmware wfstep.elf,
//      PA0 high while wf_step_output runs: the decision between SENSOR and
//      COMMAND; PA1 while wf_step_update runs: the bookkeeping the firmware
//      does after the COMMAND; cycle-stamped edges), for the area goal
//      (the recorded run's frames) and the point goal (the same scenario
//      with goal = point, in-process closed loop: World + host core, each
//      tick's input also stepped on the MCU), and per goal mode (area,
//      point, line) and step on the paper and two-obstacle scenarios;
//      flash / RAM use.
//  (b) round trip SONAR published -> WHEEL_CMD received (LCM side) through
//      echorig-hil + echorig-avr at --speed 1 (real time: the UART bytes
//      take their 115200-baud wire time) and in lockstep pacing, versus the
//      wire time of both frames plus the MCU's compute.
//  (c) emulation speed (emulated MHz per host core = emulated cycles / CPU
//      seconds of echorig-avr) and the real-time factor of the paper
//      scenario with sim (lockstep) + adapter + emulator (--speed lockstep).
//
// Usage: bench_hil_loop [--out FILE] [--port-base P] [--rtt-ticks N]
// LCM ports P..P+3 (default 17960..17963, the loop engineer's range).
#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <lcm/lcm-cpp.hpp>

#include <echorig/hil_stats_t.hpp>
#include <echorig/sim_event_t.hpp>
#include <echorig/sonar_t.hpp>
#include <echorig/wheel_cmd_t.hpp>

#include "avr_core.hpp"
#include "board.hpp"
#include "echorig/scenario_io.hpp"
#include "loop_support.hpp"

extern "C" {
#include <echorig/hil/protocol.h>
}

namespace {

using namespace echorig::loop;
using echorig::avr::Board;

const std::string kSim = ECHORIG_SIM_EXE;
const std::string kCtl = ECHORIG_CONTROLLER_EXE;
const std::string kHil = ECHORIG_HIL_EXE;
const std::string kAvr = ECHORIG_AVR_EXE;
const std::string kElf = ECHORIG_FW_ELF;
const std::string kWfElf = ECHORIG_WFSTEP_ELF;
const std::string kScenario = ECHORIG_SCENARIO_DIR "/paper-hexagon.yaml";
constexpr double kBaud = 115200.0;
constexpr double kBitsPerByte = 10.0;  // 8N1

struct Stats {
  size_t n = 0;
  double min = 0, median = 0, p99 = 0, max = 0, mean = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = v.size();
  s.min = v.front();
  s.max = v.back();
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.99 * static_cast<double>(v.size()))) - 1)];
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

/// Number after "key": in a flat JSON text (first occurrence), NAN if absent.
double json_num(const std::string& text, const std::string& key, size_t from = 0) {
  const size_t k = text.find("\"" + key + "\"", from);
  if (k == std::string::npos) return NAN;
  const size_t c = text.find(':', k);
  if (c == std::string::npos) return NAN;
  return std::strtod(text.c_str() + c + 1, nullptr);
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// ---------------------------------------------------------------- uart log
struct LoggedFrame {
  uint8_t type;
  std::vector<uint8_t> body;
};
struct UartLog {
  std::vector<LoggedFrame> to_mcu, from_mcu;
};

/// Parses echorig-avr --uart-log ("<us> <'>'|'<'> <hex bytes>") and decodes
/// both directions with the protocol decoder.
bool parse_uart_log(const std::string& path, UartLog* out, std::string* err) {
  std::ifstream in(path);
  if (!in) {
    *err = "cannot read " + path;
    return false;
  }
  hil_decoder_t dec_in, dec_out;
  hil_decoder_init(&dec_in);
  hil_decoder_init(&dec_out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double us;
    char dir;
    if (!(ls >> us >> dir)) continue;
    std::string hex;
    while (ls >> hex) {
      const auto b = static_cast<uint8_t>(std::strtoul(hex.c_str(), nullptr, 16));
      hil_frame_t f;
      hil_decoder_t* d = dir == '>' ? &dec_in : &dec_out;
      if (hil_decoder_feed(d, b, &f) == HIL_DEC_FRAME) {
        LoggedFrame lf{f.type, std::vector<uint8_t>(f.body, f.body + f.len)};
        (dir == '>' ? out->to_mcu : out->from_mcu).push_back(std::move(lf));
      }
    }
  }
  return true;
}

std::vector<uint8_t> wire_of(const LoggedFrame& f) {
  std::vector<uint8_t> w(HIL_MAX_WIRE);
  const size_t n = hil_encode_frame(f.type, f.body.data(), f.body.size(), w.data(), w.size());
  w.resize(n);
  return w;
}

// ---------------------------------------------------------------- in-process MCU
struct Mcu {
  std::unique_ptr<Board> board;
  hil_decoder_t dec;
  uint64_t cycle_per_ms = 0;
  /// Pushes `wire`, runs until a frame of type `want` arrives (or 200 ms of
  /// emulated time). Returns the frame body, or nothing.
  std::optional<std::vector<uint8_t>> exchange(const std::vector<uint8_t>& wire, uint8_t want) {
    board->uart_push(wire.data(), wire.size());
    const uint64_t end = board->cycle() + 200 * cycle_per_ms;
    uint8_t buf[256];
    while (board->cycle() < end) {
      if (board->run_until(board->cycle() + 2000) != 0) return std::nullopt;
      size_t n;
      while ((n = board->uart_take(buf, sizeof buf)) > 0) {
        for (size_t i = 0; i < n; i++) {
          hil_frame_t f;
          if (hil_decoder_feed(&dec, buf[i], &f) == HIL_DEC_FRAME && f.type == want)
            return std::vector<uint8_t>(f.body, f.body + f.len);
        }
      }
    }
    return std::nullopt;
  }
};

std::unique_ptr<Mcu> load_mcu(const std::string& elf, const std::string& pins, std::string* err) {
  Board::Options opt;
  opt.elf = elf;
  opt.quiet = true;
  if (!pins.empty()) {
    const std::string e = echorig::avr::parse_pin_list(pins, opt.pins);
    if (!e.empty()) {
      *err = e;
      return nullptr;
    }
  }
  auto m = std::make_unique<Mcu>();
  m->board = Board::load(opt, err);
  if (!m->board) return nullptr;
  hil_decoder_init(&m->dec);
  m->cycle_per_ms = m->board->frequency() / 1000u;
  if (m->board->run_until(50 * m->cycle_per_ms) != 0) {
    *err = elf + ": crashed during boot";
    return nullptr;
  }
  uint8_t buf[256];
  while (m->board->uart_take(buf, sizeof buf) > 0) {
  }
  return m;
}

/// Loads the logged PARAMS into `mcu` (each part ACKed OK).
bool load_params(Mcu& mcu, const UartLog& log, std::string* err) {
  int parts = 0;
  for (const auto& f : log.to_mcu) {
    if (f.type != HIL_T_PARAMS) continue;
    auto a = mcu.exchange(wire_of(f), HIL_T_ACK);
    if (!a || a->size() < 4 || (*a)[2] != HIL_OK) {
      *err = "PARAMS part " + std::to_string(f.body.empty() ? -1 : f.body[0]) + " not ACKed OK";
      return false;
    }
    parts++;
  }
  if (parts < 4) {
    *err = "uart log holds only " + std::to_string(parts) + " PARAMS parts";
    return false;
  }
  return true;
}

/// First logged SENSOR per tick, in order.
std::vector<LoggedFrame> sensors_of(const UartLog& log) {
  std::vector<LoggedFrame> v;
  std::map<uint32_t, bool> seen;
  for (const auto& f : log.to_mcu) {
    if (f.type != HIL_T_SENSOR) continue;
    hil_frame_t hf{HIL_PROTOCOL_VERSION, f.type, static_cast<uint8_t>(f.body.size()), f.body.data()};
    wf_input_t in;
    if (hil_unpack_sensor(&hf, &in) != HIL_OK || seen[in.tick]) continue;
    seen[in.tick] = true;
    v.push_back(f);
  }
  return v;
}

/// First non-REPEAT COMMAND per tick from the log.
std::map<uint32_t, hil_command_t> commands_of(const std::vector<LoggedFrame>& frames) {
  std::map<uint32_t, hil_command_t> m;
  for (const auto& f : frames) {
    if (f.type != HIL_T_COMMAND) continue;
    hil_frame_t hf{HIL_PROTOCOL_VERSION, f.type, static_cast<uint8_t>(f.body.size()), f.body.data()};
    hil_command_t c;
    if (hil_unpack_command(&hf, &c) != HIL_OK || (c.flags & HIL_FLAG_REPEAT)) continue;
    m.emplace(c.tick, c);
  }
  return m;
}

bool same_out(const wf_output_t& a, const wf_output_t& b) {
  return a.left_pulse_us == b.left_pulse_us && a.right_pulse_us == b.right_pulse_us &&
         a.step == b.step && a.events == b.events && a.e_k_mm == b.e_k_mm &&
         a.v1_mrad_s == b.v1_mrad_s && a.v2_mrad_s == b.v2_mrad_s;
}

// ---------------------------------------------------------------- processes
struct LockstepRun {
  bool ok = false;
  std::string error;
  double sim_wall_s = 0, sim_time_s = 0;
  int64_t ticks = 0;
  std::string finish;
  double avr_cpu_s = 0, avr_wall_s = 0, hil_cpu_s = 0, sim_cpu_s = 0;
  std::string report;  // avr --report JSON
  std::vector<double> rtt_us;
  std::string hil_summary;
};

std::string last_line_with(const std::string& text, const std::string& needle) {
  std::string best;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l))
    if (l.find(needle) != std::string::npos) best = l;
  return best;
}

/// What a lockstep run publishes: when each tick's SONAR and WHEEL_CMD
/// arrived, the adapter's link state and the run's end.
struct LoopSink {
  std::map<int64_t, Clock::time_point> sonar, cmd;
  bool running = false, finished = false;
  int64_t fin_utime = 0, fin_tick = 0;
  std::string detail;
  void on(const lcm::ReceiveBuffer* rb, const std::string& ch) {
    const auto now = Clock::now();
    const int sz = static_cast<int>(rb->data_size);
    if (ch == "SONAR") {
      echorig::sonar_t m;
      if (m.decode(rb->data, 0, sz) >= 0) sonar.emplace(m.tick, now);
    } else if (ch == "WHEEL_CMD") {
      echorig::wheel_cmd_t m;
      if (m.decode(rb->data, 0, sz) >= 0) cmd.emplace(m.tick, now);
    } else if (ch == "HIL_STATS") {
      echorig::hil_stats_t m;
      if (m.decode(rb->data, 0, sz) >= 0 && m.state == "running") running = true;
    } else if (ch == "SIM_EVENT") {
      echorig::sim_event_t m;
      if (m.decode(rb->data, 0, sz) >= 0 && m.type == echorig::sim_event_t::RUN_FINISHED) {
        finished = true;
        fin_utime = m.utime;
        fin_tick = m.tick;
        detail = m.detail;
      }
    }
  }
};

/// sim (lockstep) + echorig-hil + echorig-avr --speed lockstep on `url`.
LockstepRun run_lockstep(const std::string& url, const std::string& dir) {
  LockstepRun r;
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    r.error = "LCM " + url;
    return r;
  }
  LoopSink sink;
  for (const char* ch : {"SONAR", "WHEEL_CMD", "HIL_STATS", "SIM_EVENT"})
    lcm.subscribe(ch, &LoopSink::on, &sink)->setQueueCapacity(0);
  const std::string link = dir + "/avr.pty";
  Proc avr("echorig-avr",
           {kAvr, kElf, "--speed", "lockstep", "--pty-link", link, "--lcm-url", url, "--report",
            dir + "/avr.json", "--uart-log", dir + "/uart.log", "--quiet"},
           dir + "/avr.log");
  if (!wait_for_path(link, avr, 10.0)) {
    r.error = avr.describe();
    return r;
  }
  Proc hil("echorig-hil",
           {kHil, "--port", link, "--baud", "115200", "--lcm-url", url, "--stats-period", "0.05",
            kScenario},
           dir + "/hil.log");
  const auto ready_end = Clock::now() + std::chrono::seconds(30);
  while (!sink.running && Clock::now() < ready_end) lcm.handleTimeout(20);
  if (!sink.running) {
    r.error = "adapter link not up: " + hil.describe();
    return r;
  }
  Proc sim("echorig-sim", {kSim, kScenario, "--lcm-url", url, "--mode", "lockstep", "--quiet"},
           dir + "/sim.log");
  const auto end = Clock::now() + std::chrono::seconds(120);
  while (sim.running() && Clock::now() < end) lcm.handleTimeout(10);
  for (int i = 0; i < 20; i++) lcm.handleTimeout(10);
  if (sim.running()) {
    r.error = "sim did not finish in 120 s";
    return r;
  }
  r.sim_wall_s = sim.wall_seconds();
  r.sim_cpu_s = sim.cpu_seconds();
  if (!hil.wait_exit(5.0)) hil.stop();
  r.hil_cpu_s = hil.cpu_seconds();
  avr.stop(5.0);
  r.avr_cpu_s = avr.cpu_seconds();
  r.avr_wall_s = avr.wall_seconds();
  r.report = slurp(dir + "/avr.json");
  r.hil_summary = last_line_with(slurp(hil.log()), "run finished");
  if (!sink.finished || sim.exit_code() != 0) {
    r.error = "sim: " + sim.describe();
    return r;
  }
  r.finish = sink.detail;
  r.ticks = sink.fin_tick;
  r.sim_time_s = static_cast<double>(sink.fin_utime) * 1e-6;
  for (const auto& [k, t] : sink.cmd) {
    if (k == 0) continue;  // start-up handshake
    auto s = sink.sonar.find(k);
    if (s != sink.sonar.end())
      r.rtt_us.push_back(std::chrono::duration<double, std::micro>(t - s->second).count());
  }
  r.ok = true;
  return r;
}

struct SpeedRun {
  bool ok = false;
  std::string error;
  std::vector<double> rtt_us;
  size_t answered = 0, sent = 0;
  std::string hil_summary;
};

/// echorig-hil + echorig-avr --speed SPEED; the recorded stream replayed
/// tick by tick with a wall gap between ticks; RTT per tick.
SpeedRun run_replay_rtt(const Recording& rec, const std::string& speed, size_t ticks, double gap_s,
                        const std::string& url, const std::string& dir) {
  SpeedRun r;
  const std::string link = dir + "/avr.pty";
  Proc avr("echorig-avr",
           {kAvr, kElf, "--speed", speed, "--pty-link", link, "--lcm-url", url, "--uart-log",
            dir + "/uart.log", "--quiet"},
           dir + "/avr.log");
  if (!wait_for_path(link, avr, 10.0)) {
    r.error = avr.describe();
    return r;
  }
  Proc hil("echorig-hil",
           {kHil, "--port", link, "--baud", "115200", "--lcm-url", url, "--stats-period", "0.05",
            kScenario},
           dir + "/hil.log");
  ReplayOptions o;
  o.wait_hil_running = true;
  o.gap_s = gap_s;
  o.max_ticks = ticks;
  std::string err;
  auto rp = replay(rec, url, o, &err);
  if (!rp) {
    r.error = err + "; " + hil.describe();
    return r;
  }
  if (!hil.wait_exit(5.0)) hil.stop();
  avr.stop(5.0);
  r.hil_summary = last_line_with(slurp(hil.log()), "run finished");
  r.sent = rp->ticks.size();
  r.answered = rp->answered;
  for (size_t i = 1; i < rp->ticks.size(); i++)
    if (rp->ticks[i].cmd) r.rtt_us.push_back(rp->ticks[i].rtt_us);
  r.ok = true;
  return r;
}

}  // namespace

/// wf_step alone in one goal mode: `file` (in the scenarios directory) with
/// goal = area, point (the target radius the goal tolerance, run until the
/// core stops, as the control tests' "paper-point") or line; World + host
/// core in process, each tick's input also stepped on wfstep.elf.
/// error empty on success.
struct ModeRun {
  std::string scenario, goal;
  echorig::testing::AvrLoopResult r;
};
ModeRun mode_cycles(const std::string& file, const std::string& goal, std::string* error) {
  ModeRun m{file, goal, {}};
  echorig::Scenario sc;
  try {
    sc = echorig::load_scenario_file(std::string(ECHORIG_SCENARIO_DIR) + "/" + file);
  } catch (const std::exception& e) {
    *error = e.what();
    return m;
  }
  if (goal == "point") {
    sc.controller.goal = echorig::Goal::Point;
    sc.target.radius = sc.controller.goal_tolerance;
    sc.sim.stop_at_target = false;
  } else if (goal == "line") {
    sc.controller.goal = echorig::Goal::Line;
  } else {
    sc.controller.goal = echorig::Goal::Area;
  }
  auto mcu = echorig::testing::AvrCore::load(kWfElf, error);
  if (!mcu) return m;
  m.r = echorig::testing::run_with_avr(sc, *mcu);
  if (!m.r.error.empty()) *error = m.r.error;
  return m;
}

/// Which cycles of a tick: wf_step_output (the decision, before the
/// COMMAND), wf_step_update (after it), or both.
enum class Part { Output, Update, Sum };

/// The `part` cycles of the ticks that started in `step` (-1: all ticks).
std::vector<double> part_cycles(const echorig::testing::AvrLoopResult& r, Part part, int step) {
  std::vector<double> v;
  for (size_t i = 0; i < r.cycles.size(); ++i) {
    if (step >= 0 && r.step[i] != step) continue;
    const double out = r.cycles[i], upd = r.update_cycles[i];
    v.push_back(part == Part::Output ? out : part == Part::Update ? upd : out + upd);
  }
  return v;
}

/// "median / max" of the ticks that started in `step` (-1: all ticks).
std::string med_max(const echorig::testing::AvrLoopResult& r, int step, Part part = Part::Output) {
  const std::vector<double> v = part_cycles(r, part, step);
  if (v.empty()) return "-";
  const Stats s = stats(v);
  return fmt("%.0f / %.0f", s.median, s.max);
}

namespace {

struct Options {
  std::string out_path;
  int port = 17960;
  size_t rtt_ticks = 300;
  bool keep = false;
};

/// The flags into `o`. Returns -1 to go on, else the exit code (0 after --help).
int parse_args(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; i++) {
    const std::string a = argv[i];
    if (a == "--keep") {
      o->keep = true;
      continue;
    }
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: bench_hil_loop [--out FILE] [--port-base P] [--rtt-ticks N] [--keep]\n"
          "Firmware-in-the-loop figures: cycles per control tick, wf_step alone on the\n"
          "ATmega162 per goal mode and step, flash/RAM, round trip vs wire time, emulated\n"
          "MHz per host core and real-time factor. Uses LCM ports P..P+3 (default 17960).\n");
      return 0;
    }
    if (a != "--out" && a != "--port-base" && a != "--rtt-ticks") {
      std::fprintf(stderr, "bench_hil_loop: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_hil_loop: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--out") {
      o->out_path = v;
    } else if (a == "--port-base") {
      o->port = std::atoi(v.c_str());
      if (o->port < 1024 || o->port > 65530) {
        std::fprintf(stderr, "bench_hil_loop: --port-base: 1024..65530\n");
        return 2;
      }
    } else {
      const long n = std::atol(v.c_str());
      if (n < 10 || n > 100000) {
        std::fprintf(stderr, "bench_hil_loop: --rtt-ticks: 10..100000\n");
        return 2;
      }
      o->rtt_ticks = static_cast<size_t>(n);
    }
  }
  return -1;
}

/// One MCU answering the lockstep run's SENSOR frames in-process: the
/// cycles it took per tick and how many of its COMMANDs equal the run's.
struct Replay {
  std::vector<double> cycles;  // wfstep.elf: wf_step_output; else the firmware tick
  std::vector<double> update_cycles;  // wfstep.elf: wf_step_update
  size_t same = 0, compared = 0;
  double cpu_s = 0, mcu_cycles = 0;
  double pulse_overhead = 0;  // wfstep.elf: the PA0 pulse's own cycles
  double update_overhead = 0;  // wfstep.elf: the PA1 pulse's own cycles
};

void compare_command(const std::vector<uint8_t>& body,
                     const std::map<uint32_t, hil_command_t>& logged, Replay* r) {
  hil_frame_t hf{HIL_PROTOCOL_VERSION, HIL_T_COMMAND, static_cast<uint8_t>(body.size()),
                 body.data()};
  hil_command_t c;
  if (hil_unpack_command(&hf, &c) != HIL_OK) return;
  auto it = logged.find(c.tick);
  if (it == logged.end()) return;
  r->compared++;
  if (same_out(it->second.out, c.out)) r->same++;
}

/// The real firmware: cycles from frame end to the first COMMAND byte.
bool replay_firmware(const UartLog& ulog, Replay* r, std::string* err) {
  const auto sensors = sensors_of(ulog);
  const auto logged = commands_of(ulog.from_mcu);
  auto mcu = load_mcu(kElf, "", err);
  if (!mcu || !load_params(*mcu, ulog, err)) return false;
  const double c0 = thread_cpu_s();
  const uint64_t cyc0 = mcu->board->cycle();
  for (const auto& s : sensors) {
    const size_t before = mcu->board->tick_cycles().size();
    auto body = mcu->exchange(wire_of(s), HIL_T_COMMAND);
    if (!body) {
      *err = "no COMMAND";
      return false;
    }
    const auto& tc = mcu->board->tick_cycles();
    if (tc.size() == before + 1) r->cycles.push_back(tc.back());
    compare_command(*body, logged, r);
  }
  r->cpu_s = thread_cpu_s() - c0;
  r->mcu_cycles = static_cast<double>(mcu->board->cycle() - cyc0);
  return true;
}

/// The bench firmware: wf_step alone, its halves timed by the PA0 (output)
/// and PA1 (update) pulses.
bool replay_wfstep(const UartLog& ulog, Replay* r, std::string* err) {
  const auto logged = commands_of(ulog.from_mcu);
  auto mcu = load_mcu(kWfElf, "PA0,PA1", err);
  if (!mcu) return false;
  const auto& pin = mcu->board->pins()[0];
  const auto& pin1 = mcu->board->pins()[1];
  if (pin.edges < 2 || pin1.edges < 2) {
    *err = "no calibration pulse on PA0 and PA1";
    return false;
  }
  r->pulse_overhead = static_cast<double>(pin.high_cycles);
  r->update_overhead = static_cast<double>(pin1.high_cycles);
  if (!load_params(*mcu, ulog, err)) return false;
  for (const auto& s : sensors_of(ulog)) {
    const uint64_t edges = pin.edges, edges1 = pin1.edges;
    auto body = mcu->exchange(wire_of(s), HIL_T_COMMAND);
    if (!body || pin.edges != edges + 2 || pin1.edges != edges1 + 2) {
      *err = "no answer / pulse";
      return false;
    }
    r->cycles.push_back(static_cast<double>(pin.high_cycles) - r->pulse_overhead);
    r->update_cycles.push_back(static_cast<double>(pin1.high_cycles) - r->update_overhead);
    compare_command(*body, logged, r);
  }
  return true;
}

/// wf_step alone in every goal mode, on the paper run and on one with two
/// obstacles (Steps 1-4 twice, the point approach after each).
bool measure_modes(std::vector<ModeRun>* modes, std::string* err) {
  for (const char* file : {"paper-hexagon.yaml", "two-obstacles.yaml"}) {
    for (const char* goal : {"area", "point", "line"}) {
      std::string mode_err;
      modes->push_back(mode_cycles(file, goal, &mode_err));
      if (!mode_err.empty()) {
        *err = fmt("%s, %s goal: %s", file, goal, mode_err.c_str());
        return false;
      }
    }
  }
  return true;
}

/// Everything measured, for the report.
struct Figures {
  size_t recorded_ticks = 0;
  LockstepRun ls;
  Replay fw, wf;
  std::vector<ModeRun> modes;  // paper area, point, line; two obstacles the same
  SpeedRun rt1, rtl;
  std::string size_line;
};

/// Collects the report's markdown and echoes it to stdout.
struct Report {
  std::string md;
  void say(const std::string& s) {
    md += s + "\n";
    std::printf("%s\n", s.c_str());
    std::fflush(stdout);
  }
};

const char* verdict(double max) { return max <= 2000 ? "MET" : "NOT MET"; }

Stats mode_stats(const ModeRun& m, Part part = Part::Output) {
  return stats(part_cycles(m.r, part, -1));
}

/// The replayed area run's wf_step_update, or both halves, per tick.
std::vector<double> replay_part(const Replay& r, Part part) {
  std::vector<double> v;
  for (size_t i = 0; i < r.cycles.size() && i < r.update_cycles.size(); ++i)
    v.push_back(part == Part::Update ? r.update_cycles[i] : r.cycles[i] + r.update_cycles[i]);
  return v;
}

void report_cost_table(const Figures& f, double us_per_cycle, Report& rep) {
  const std::string& rj = f.ls.report;
  const size_t tk = rj.find("\"ticks\"");
  const double rep_n = json_num(rj, "count", tk), rep_min = json_num(rj, "min", tk),
               rep_med = json_num(rj, "median", tk), rep_max = json_num(rj, "max", tk);
  const Stats fw = stats(f.fw.cycles), wf = stats(f.wf.cycles), wfp = mode_stats(f.modes[1]),
              wfl = mode_stats(f.modes[2]);
  rep.say("| measurement | ticks | min | median | max | median at F_CPU |");
  rep.say("|---|---|---|---|---|---|");
  rep.say(fmt("| echorig-avr `--report`, full lockstep run (all answered frames incl. PARAMS/ACK) "
              "| %.0f | %.0f | %.0f | %.0f | %.1f us |",
              rep_n, rep_min, rep_med, rep_max, rep_med * us_per_cycle));
  rep.say(fmt("| firmware, per SENSOR tick (frame end read -> first COMMAND byte: decode + "
              "wf_step_output + encode; the PWM update and wf_step_update follow it) | %zu "
              "| %.0f | %.0f | %.0f | %.1f us |",
              fw.n, fw.min, fw.median, fw.max, fw.median * us_per_cycle));
  rep.say(fmt("| wf_step_output alone: the decision, SENSOR -> COMMAND (wfstep.elf, PA0 pulse, "
              "minus %.0f cycles pulse overhead) | %zu | %.0f | %.0f | %.0f | %.1f us |",
              f.wf.pulse_overhead, wf.n, wf.min, wf.median, wf.max, wf.median * us_per_cycle));
  rep.say(fmt("| wf_step_output alone, point goal (same scenario, goal = point, in-process "
              "closed loop) | %zu | %.0f | %.0f | %.0f | %.1f us |",
              wfp.n, wfp.min, wfp.median, wfp.max, wfp.median * us_per_cycle));
  rep.say(fmt("| wf_step_output alone, line goal (same scenario, goal = line, in-process closed "
              "loop) | %zu | %.0f | %.0f | %.0f | %.1f us |",
              wfl.n, wfl.min, wfl.median, wfl.max, wfl.median * us_per_cycle));
  const struct {
    const char* name;
    Stats s;
  } after[] = {
      {"wf_step_update (after the COMMAND), area goal (PA1 pulse)",
       stats(replay_part(f.wf, Part::Update))},
      {"wf_step_update (after the COMMAND), point goal", mode_stats(f.modes[1], Part::Update)},
      {"wf_step_update (after the COMMAND), line goal", mode_stats(f.modes[2], Part::Update)},
      {"wf_step_output + wf_step_update per tick, area goal", stats(replay_part(f.wf, Part::Sum))},
      {"wf_step_output + wf_step_update per tick, point goal", mode_stats(f.modes[1], Part::Sum)},
      {"wf_step_output + wf_step_update per tick, line goal", mode_stats(f.modes[2], Part::Sum)},
  };
  for (const auto& a : after)
    rep.say(fmt("| %s | %zu | %.0f | %.0f | %.0f | %.1f us |", a.name, a.s.n, a.s.min,
                a.s.median, a.s.max, a.s.median * us_per_cycle));
}

void report_mode_table(const Figures& f, Report& rep) {
  const struct {
    Part part;
    const char* what;
  } tables[] = {
      {Part::Output, "wf_step_output (the decision: the critical path, SENSOR -> COMMAND)"},
      {Part::Update, "wf_step_update (the bookkeeping, after the COMMAND)"},
      {Part::Sum, "wf_step_output + wf_step_update (the whole wf_step)"},
  };
  for (const auto& tb : tables) {
    rep.say(fmt("%s per goal mode and step (wfstep.elf, in-process closed loop; median / max "
                "cycles of the ticks that began in that step):",
                tb.what));
    rep.say("");
    rep.say("| scenario | goal | ticks | all | Step 1 | Step 2 | Step 3 | Step 4 |");
    rep.say("|---|---|---|---|---|---|---|---|");
    for (const auto& m : f.modes)
      rep.say(fmt("| %s | %s | %lld | %s | %s | %s | %s | %s |", m.scenario.c_str(),
                  m.goal.c_str(), static_cast<long long>(m.r.ticks),
                  med_max(m.r, -1, tb.part).c_str(), med_max(m.r, 1, tb.part).c_str(),
                  med_max(m.r, 2, tb.part).c_str(), med_max(m.r, 3, tb.part).c_str(),
                  med_max(m.r, 4, tb.part).c_str()));
    rep.say("");
  }
}

void report_targets(const Figures& f, Report& rep) {
  const Stats fw = stats(f.fw.cycles), wf = stats(f.wf.cycles), wfp = mode_stats(f.modes[1]),
              wfl = mode_stats(f.modes[2]);
  double modes_max = 0;
  int64_t ticks = 0, mismatches = 0;
  for (const auto& m : f.modes) {
    for (uint32_t c : m.r.cycles) modes_max = std::max(modes_max, static_cast<double>(c));
    ticks += m.r.ticks;
    mismatches += m.r.mismatches;
  }
  rep.say(fmt("Target <= 2000 cycles per step (125 us at 16 MHz; 135.6 us at 14.7456 MHz) on "
              "the critical path, wf_step_output (the firmware sends the COMMAND before "
              "wf_step_update): max %.0f cycles -> %s, point goal max %.0f -> %s, line goal max "
              "%.0f -> %s, every mode and scenario above max %.0f -> %s; whole firmware tick "
              "(SENSOR frame end -> first COMMAND byte) max %.0f cycles -> %s.",
              wf.max, verdict(wf.max), wfp.max, verdict(wfp.max), wfl.max, verdict(wfl.max),
              modes_max, verdict(modes_max), fw.max, verdict(fw.max)));
  rep.say(fmt("Check: in-process firmware COMMANDs equal to the lockstep run's %zu/%zu; wf_step "
              "on the AVR (wfstep.elf) equal to the firmware's COMMANDs %zu/%zu; goal-mode "
              "runs: host core == AVR in %lld/%lld ticks.",
              f.fw.same, f.fw.compared, f.wf.same, f.wf.compared,
              static_cast<long long>(ticks - mismatches), static_cast<long long>(ticks)));
  rep.say(fmt("Size: %s", f.size_line.empty() ? "(size report not found)" : f.size_line.c_str()));
  rep.say("");
}

void report_round_trips(const Figures& f, double compute_us, Report& rep) {
  const double wire_sensor_us = HIL_WIRE_LEN(26) * kBitsPerByte / kBaud * 1e6;
  const double wire_cmd_us = HIL_WIRE_LEN(17) * kBitsPerByte / kBaud * 1e6;
  const double wire_us = wire_sensor_us + wire_cmd_us;
  const double target_us = 1.5 * wire_us + compute_us;
  rep.say("### (b) round trip SONAR published -> WHEEL_CMD received (LCM side)");
  rep.say("");
  rep.say(fmt("Wire time at 115200 8N1: SENSOR %d B = %.0f us, COMMAND %d B = %.0f us, both "
              "%.0f us; MCU compute (median firmware tick) %.0f us; target <= 1.5 x wire + "
              "compute = %.0f us.",
              static_cast<int>(HIL_WIRE_LEN(26)), wire_sensor_us,
              static_cast<int>(HIL_WIRE_LEN(17)), wire_cmd_us, wire_us, compute_us, target_us));
  rep.say("");
  rep.say("| pacing | ticks | min | median | p99 | max | median / (wire + compute) | target |");
  rep.say("|---|---|---|---|---|---|---|---|");
  auto row = [&](const char* name, const Stats& s, bool judge) {
    rep.say(fmt("| %s | %zu | %.0f us | %.0f us | %.0f us | %.0f us | %.2f | %s |", name, s.n,
                s.min, s.median, s.p99, s.max, s.median / (wire_us + compute_us),
                judge ? (s.median <= target_us ? "median MET" : "median NOT MET") : "n/a"));
  };
  if (f.rt1.ok)
    row("`--speed 1` (real time, UART at 115200), replay, 20 ms gap", stats(f.rt1.rtt_us), true);
  else
    rep.say("| `--speed 1` | failed: " + f.rt1.error + " |");
  if (f.rtl.ok)
    row("`--speed lockstep`, replay", stats(f.rtl.rtt_us), false);
  else
    rep.say("| `--speed lockstep` replay | failed: " + f.rtl.error + " |");
  row("`--speed lockstep`, sim closed loop", stats(f.ls.rtt_us), false);
  rep.say("");
  if (f.rt1.ok) rep.say("speed 1 adapter: " + f.rt1.hil_summary);
  rep.say("lockstep adapter: " + f.ls.hil_summary);
  rep.say("");
}

void report_emulation(const Figures& f, double f_cpu, Report& rep) {
  const LockstepRun& ls = f.ls;
  const double cycles = json_num(ls.report, "cycles"), emu_s = json_num(ls.report, "emulated_s");
  rep.say("### (c) emulation speed and real-time factor (sim lockstep + echorig-hil + "
          "echorig-avr --speed lockstep)");
  rep.say("");
  rep.say(fmt("Run: finished '%s' at tick %lld, %.1f s simulated in %.2f s wall (sim process): "
              "real-time factor %.1fx.",
              ls.finish.c_str(), static_cast<long long>(ls.ticks), ls.sim_time_s, ls.sim_wall_s,
              ls.sim_time_s / ls.sim_wall_s));
  rep.say(fmt("echorig-avr: %.0f cycles = %.2f s emulated, CPU %.2f s (wall %.2f s): %.1f "
              "emulated MHz per host core (%.1fx the 14.7456 MHz chip per core); CPU: sim %.2f "
              "s, adapter %.2f s.",
              cycles, emu_s, ls.avr_cpu_s, ls.avr_wall_s, cycles / ls.avr_cpu_s / 1e6,
              cycles / ls.avr_cpu_s / f_cpu, ls.sim_cpu_s, ls.hil_cpu_s));
  rep.say(fmt("In-process Board (no pty, no pacing), real firmware answering the run's SENSOR "
              "frames: %.0f cycles in %.2f s CPU = %.1f emulated MHz per host core.",
              f.fw.mcu_cycles, f.fw.cpu_s, f.fw.mcu_cycles / f.fw.cpu_s / 1e6));
}

/// The report as markdown (also on stdout, after the machine-readable lines).
std::string report(const Figures& f) {
  const double f_cpu = json_num(f.ls.report, "f_cpu_hz");
  const double us_per_cycle = 1e6 / f_cpu;
  const Stats wf = stats(f.wf.cycles), wfp = mode_stats(f.modes[1]), wfl = mode_stats(f.modes[2]);
  std::printf("(wf_step cycles: its critical path, wf_step_output, between the SENSOR frame and "
              "the COMMAND; wf_step_update runs after the COMMAND)\n");
  std::printf("wf_step cycles: min %.0f median %.0f max %.0f\n", wf.min, wf.median, wf.max);
  std::printf("wf_step cycles (point goal): min %.0f median %.0f max %.0f\n", wfp.min, wfp.median,
              wfp.max);
  std::printf("wf_step cycles (line goal): min %.0f median %.0f max %.0f\n", wfl.min, wfl.median,
              wfl.max);
  const char* goal_names[] = {"", " (point goal)", " (line goal)"};
  for (Part part : {Part::Update, Part::Sum}) {
    for (int g = 0; g < 3; ++g) {
      const Stats s = g == 0 ? stats(replay_part(f.wf, part)) : mode_stats(f.modes[g], part);
      std::printf("%s%s: min %.0f median %.0f max %.0f\n",
                  part == Part::Update ? "wf_step_update cycles (after the COMMAND)"
                                       : "wf_step output + update cycles per tick",
                  goal_names[g], s.min, s.median, s.max);
    }
  }
  Report rep;
  rep.say("## bench_hil_loop results");
  rep.say("");
  rep.say(fmt("F_CPU %.4f MHz (from echorig-avr's report); paper scenario, %zu recorded ticks.",
              f_cpu / 1e6, f.recorded_ticks));
  rep.say("");
  rep.say("### (a) control-step cost on the ATmega162");
  rep.say("");
  report_cost_table(f, us_per_cycle, rep);
  rep.say("");
  report_mode_table(f, rep);
  report_targets(f, rep);
  report_round_trips(f, stats(f.fw.cycles).median * us_per_cycle, rep);
  report_emulation(f, f_cpu, rep);
  return rep.md;
}

std::string size_report_line() {
  std::string p = kElf;
  const size_t dot = p.rfind(".elf");
  if (dot != std::string::npos) p = p.substr(0, dot) + ".size.txt";
  return last_line_with(slurp(p), "flash ");
}

/// Every measurement, in `dir`. false with `err` on the first that fails.
bool measure(const Options& o, const std::string& dir, Figures* f, std::string* err) {
  auto rec = record_native_run(kSim, kCtl, kScenario, url_for_port(o.port), dir, 60.0, err);
  if (!rec) return (*err = "recording failed: " + *err), false;
  f->recorded_ticks = rec->ticks.size();
  const std::string d1 = dir + "/lockstep", d2 = dir + "/speed1", d3 = dir + "/lockstep-replay";
  for (const auto& d : {d1, d2, d3}) mkdir(d.c_str(), 0755);
  f->ls = run_lockstep(url_for_port(o.port + 1), d1);
  if (!f->ls.ok) return (*err = "lockstep run failed: " + f->ls.error), false;
  UartLog ulog;
  if (!parse_uart_log(d1 + "/uart.log", &ulog, err)) return false;
  if (!replay_firmware(ulog, &f->fw, err)) return (*err = "real firmware: " + *err), false;
  if (!replay_wfstep(ulog, &f->wf, err)) return (*err = "wfstep firmware: " + *err), false;
  if (!measure_modes(&f->modes, err)) return false;
  f->rt1 = run_replay_rtt(*rec, "1", o.rtt_ticks, 0.02, url_for_port(o.port + 2), d2);
  f->rtl = run_replay_rtt(*rec, "lockstep", 0, 0.0, url_for_port(o.port + 3), d3);
  f->size_line = size_report_line();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int rc = parse_args(argc, argv, &o);
  if (rc >= 0) return rc;
  for (const auto& f : {kElf, kWfElf}) {
    if (f.empty() || !path_exists(f)) {
      std::fprintf(stderr, "bench_hil_loop: firmware %s not built\n", f.c_str());
      return 1;
    }
  }
  const std::string dir = make_tmpdir("echorig-bench-loop");
  Figures fig;
  std::string err;
  if (!measure(o, dir, &fig, &err)) {
    std::fprintf(stderr, "bench_hil_loop: %s\n", err.c_str());
    return 1;
  }
  const std::string md = report(fig);
  if (!o.out_path.empty()) {
    std::ofstream out(o.out_path);
    out << md;
    if (!out) {
      std::fprintf(stderr, "bench_hil_loop: cannot write %s\n", o.out_path.c_str());
      return 1;
    }
  }
  if (o.keep) {
    std::printf("(work files kept in %s)\n", dir.c_str());
    return 0;
  }
  const std::string rm = "rm -rf '" + dir + "'";
  if (std::system(rm.c_str()) != 0)
    std::fprintf(stderr, "bench_hil_loop: could not remove %s\n", dir.c_str());
  return 0;
}
