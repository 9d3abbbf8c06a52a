// echorig run: one experiment as separate processes (see run_session.hpp).
// The children are a table (children.hpp), the bus and the recorder one
// subscriber (run_bus.hpp), the metrics and writers echorig_report
// (report.hpp), the process handling supervisor.hpp. The steps: resolve
// the programs, open the bus, launch the children one after the other
// (each one's readiness handshake before the next), monitor, shut down,
// write the reports from the in-memory record.
#include "echorig/run/run_session.hpp"

#include "echorig/bridge/lcm_shell.hpp"

#include <lcm/lcm-cpp.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "echorig/report/report.hpp"
#include "echorig/run/children.hpp"
#include "echorig/run/run_bus.hpp"
#include "echorig/run/run_options.hpp"
#include "echorig/run/supervisor.hpp"
#include "echorig/scenario.hpp"
#ifdef ECHORIG_HAVE_SCENARIO_IO
#include "echorig/scenario_io.hpp"
#endif
#include "echorig/view/replay.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using echorig::run::ControllerKind;
using echorig::run::PlannedChild;
using echorig::run::Ready;
using echorig::run::RunOptions;
using echorig::run::Supervisor;

volatile sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }
// A child's exit only has to end the monitor's nap early.
extern "C" void on_child(int) {}

bool file_exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

double secs_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt_s(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

std::string tail_file(const std::string& path, size_t lines) {
  std::ifstream in(path);
  std::deque<std::string> q;
  std::string l;
  while (std::getline(in, l)) {
    q.push_back(l.size() > 300 ? l.substr(0, 300) + "..." : l);
    if (q.size() > lines) q.pop_front();
  }
  std::string out;
  for (const auto& s : q) out += "    | " + s + "\n";
  return out;
}

bool mkdir_p(const std::string& dir) {
  std::string cur;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    if (::mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) return false;
  }
  struct stat st;
  return ::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// A scenario name becomes a folder under out/: only [A-Za-z0-9._-], no
// leading dot (so never "..", never a path).
bool safe_folder_name(const std::string& n) {
  if (n.empty() || n.size() > 100 || n[0] == '.') return false;
  for (unsigned char c : n) {
    if (!(std::isalnum(c) || c == '.' || c == '_' || c == '-')) return false;
  }
  return true;
}

// ---------------------------------------------------------------- LCM URL
bool is_udpm(const std::string& url) { return url.rfind("udpm://", 0) == 0; }

// Port of a udpm:// URL (LCM's default 7667 when none), -1 for other
// providers, -2 for a bad port.
int url_port(const std::string& url) {
  if (!is_udpm(url)) return -1;
  std::string rest = url.substr(7);
  rest = rest.substr(0, rest.find('?'));
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return 7667;
  char* end = nullptr;
  const long p = std::strtol(rest.c_str() + colon + 1, &end, 10);
  if (*end != '\0' || p <= 0 || p > 65535) return -2;
  return static_cast<int>(p);
}

std::string pick_private_url() {
  const long pid = static_cast<long>(::getpid());
  for (int i = 0; i < 500; ++i) {
    // 20000..31999: away from the test port ranges (17600-17949), LCM's
    // 7667 and the kernel's ephemeral ports (32768 and up).
    const int port = 20000 + static_cast<int>((pid * 7 + i * 13) % 12000);
    if (echorig::run::udp_port_free(port)) {
      // A 2 MB receive buffer: at hundreds of times real time on a busy
      // machine the default one overflows and datagrams are lost.
      return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=2097152";
    }
  }
  return "";
}

int64_t random_run_id() {
  std::random_device rd;
  std::mt19937_64 g((static_cast<uint64_t>(rd()) << 32) ^ rd() ^
                    static_cast<uint64_t>(Clock::now().time_since_epoch().count()));
  int64_t id = 0;
  while (id == 0) id = static_cast<int64_t>(g() >> 1);  // positive, nonzero
  return id;
}

}  // namespace

namespace {

class Runner {
 public:
  Runner(RunOptions o, echorig::Scenario sc)
      : opt_(std::move(o)), sc_(std::move(sc)), rec_(sc_) {}
  int run();

 private:
  void say(const std::string& s) const {
    if (!opt_.quiet) std::cerr << "echorig: " << s << "\n";
  }
  // Phase timings on stderr when ECHORIG_RUN_TRACE is set (a debugging aid).
  void trace(const std::string& what) const {
    if (trace_) std::fprintf(stderr, "echorig: [%8.3f s] %s\n", secs_since(t0_), what.c_str());
  }
  std::string log_of(const std::string& name) const { return opt_.out_dir + "/" + name + ".log"; }
  void stop_with(int rc, const std::string& why) {
    if (rc_ == 0) {
      rc_ = rc;
      failure_ = why;
    }
  }
  void end_progress_line() {
    if (tty_ && progress_shown_) std::cerr << "\n";
    progress_shown_ = false;
  }

  int resolve();
  int open_bus();
  void launch();
  void spawn_gated(const PlannedChild& k);
  void start(const PlannedChild& k);
  void close_gate();
  bool is_ready(const PlannedChild& k, int64_t self_tests_before) const;
  bool wait_ready(const PlannedChild& k, int64_t self_tests_before);
  void monitor();
  void on_sim_exit();
  bool controller_side_alive();
  bool not_stalled(Clock::time_point last_msg, Clock::time_point last_cmd);
  void progress(bool final_line);
  int early_death(const std::string& name);
  void shutdown();
  echorig::report::Summary summary() const;
  int write_reports();

  RunOptions opt_;
  echorig::Scenario sc_;
  echorig::report::RunRecorder rec_;
  echorig::run::LaunchContext ctx_;
  std::vector<PlannedChild> plan_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::unique_ptr<echorig::run::RunBus> bus_;
  Supervisor sup_;
  std::string url_;
  int gate_fd_ = -1;  // write end of the gated child's start FIFO
  std::string gate_path_;
  int rc_ = 0;
  std::string failure_;
  bool trace_ = std::getenv("ECHORIG_RUN_TRACE") != nullptr;
  bool tty_ = false;
  bool progress_shown_ = false;
  Clock::time_point t0_ = Clock::now();
  double wall_time_s_ = 0.0;
  std::optional<Clock::time_point> sim_start_, sim_end_;
};

// ---------------------------------------------------------------- resolve
int Runner::resolve() {
  const std::string self = echorig::run::self_exe_dir();
  for (const auto p : echorig::run::programs_of(opt_.controller)) {
    const auto found = echorig::run::locate_program(p, self);
    if (found.path.empty()) {
      std::cerr << "echorig: cannot find " << echorig::run::program_name(p) << "; tried "
                << found.tried << "\n";
      return 1;
    }
    ctx_.programs[static_cast<int>(p)] = found.path;
  }
  const bool robot = opt_.controller == ControllerKind::FirmwareRobot;
  if (opt_.controller == ControllerKind::Firmware || robot) {
    ctx_.firmware = opt_.firmware;
    if (ctx_.firmware.empty()) {
      const auto found = echorig::run::locate_firmware(self, robot);
      ctx_.firmware = found.path;
      if (found.path.empty()) {
        std::cerr << "echorig: --firmware: no firmware ELF (tried " << found.tried
                  << "; build the firmware or pass --firmware FILE.elf)\n";
        return 2;
      }
    }
  }
  return 0;
}

// ---------------------------------------------------------------- the bus
int Runner::open_bus() {
  url_ = opt_.lcm_url.empty() ? pick_private_url() : opt_.lcm_url;
  if (url_.empty()) {
    std::cerr << "echorig: no free UDP port for a private LCM URL (use --lcm-url)\n";
    return 1;
  }
  if (url_port(url_) == -2) {
    std::cerr << echorig::run::bad_input_text("--lcm-url: bad port in '" + url_ + "'");
    return 2;
  }
  if (const std::string why = echorig::bridge::lcm_open_problem(url_); !why.empty()) {
    std::cerr << "echorig: cannot open LCM at " << url_ << ": " << why << "\n";
    return opt_.lcm_url.empty() ? 1 : 2;
  }
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) {
    std::cerr << "echorig: cannot open LCM at " << url_ << "\n";
    return opt_.lcm_url.empty() ? 1 : 2;
  }
  echorig::run::BusLimits lim;
  bus_ = std::make_unique<echorig::run::RunBus>(*lcm_, rec_, lim);
  if (is_udpm(url_)) {
    if (const std::string err = bus_->receive_directly(url_); !err.empty())
      say("note: " + err + "; receiving through LCM");
  }
  // Leftovers of an earlier run in the same directory would be mistaken
  // for this run's.
  for (const char* f : {"avr.json", "summary.json", "run.lcmlog.lcm-logger"}) {
    ::unlink((opt_.out_dir + "/" + f).c_str());
  }
  if (!bus_->open_log(opt_.out_dir + "/run.lcmlog")) {
    std::cerr << "echorig: cannot create " << opt_.out_dir << "/run.lcmlog\n";
    return 1;
  }
  bus_->subscribe();  // LCM's own self-test happens here
  bus_->pump(0);
  // The run id: ours, when the sim takes it; else the sim's own.
  const int64_t id = random_run_id();
  if (echorig::run::program_takes_run_id(echorig::run::Program::Sim)) {
    ctx_.run_id = id;
    bus_->expect_run_id(id);
  }
  ctx_.opt = &opt_;
  ctx_.scenario = &sc_;
  ctx_.url = url_;
  ctx_.out_dir = opt_.out_dir;
  plan_ = echorig::run::plan_children(ctx_);
  if (opt_.controller == ControllerKind::Firmware) bus_->expect_hil_port(opt_.out_dir + "/avr.pty");
  if (opt_.controller == ControllerKind::Hil) bus_->expect_hil_port(opt_.port);
  return 0;
}

// ---------------------------------------------------------------- launch
void Runner::launch() {
  for (const PlannedChild& k : plan_) {
    if (!k.start_gate.empty()) spawn_gated(k);
  }
  for (const PlannedChild& k : plan_) {
    const bool is_sim = k.spec.name == "sim";
    if (is_sim) {
      bus_->pump(0);  // what came before the sim is not its
      bus_->sim_started();
    }
    const int64_t self_tests = bus_->self_tests();
    start(k);
    trace(k.spec.name + " started");
    if (is_sim) sim_start_ = Clock::now();
    if (!wait_ready(k, self_tests)) return;
  }
}

// The gated child starts up (loads, links) while the others do; the FIFO's
// write end stays open until shutdown, so the byte is there whenever the
// child opens it. Without a FIFO it is spawned at its turn, ungated.
void Runner::spawn_gated(const PlannedChild& k) {
  ::unlink(k.start_gate.c_str());
  if (::mkfifo(k.start_gate.c_str(), 0600) != 0) return;
  gate_fd_ = ::open(k.start_gate.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (gate_fd_ < 0) {
    ::unlink(k.start_gate.c_str());
    return;
  }
  gate_path_ = k.start_gate;
  sup_.spawn(k.spec);
  trace(k.spec.name + " spawned, waiting at its start gate");
}

void Runner::start(const PlannedChild& k) {
  if (!k.start_gate.empty() && gate_fd_ >= 0) {
    if (::write(gate_fd_, "1", 1) != 1) throw std::runtime_error("cannot open the start gate");
    return;
  }
  if (!k.pty_link.empty()) ::unlink(k.pty_link.c_str());
  echorig::run::ChildSpec spec = k.spec;
  if (!k.start_gate.empty()) {  // no FIFO here: the flag goes
    auto& a = spec.argv;
    for (size_t i = 0; i + 1 < a.size(); ++i) {
      if (a[i] == "--start-gate") {
        a.erase(a.begin() + static_cast<std::ptrdiff_t>(i), a.begin() + static_cast<std::ptrdiff_t>(i) + 2);
        break;
      }
    }
  }
  sup_.spawn(spec);
}

void Runner::close_gate() {
  if (gate_fd_ < 0) return;
  ::close(gate_fd_);
  ::unlink(gate_path_.c_str());
  gate_fd_ = -1;
}

bool Runner::is_ready(const PlannedChild& k, int64_t self_tests_before) const {
  switch (k.ready) {
    case Ready::Started: return true;
    case Ready::LcmUp: return bus_->self_tests() > self_tests_before;
    case Ready::PtyLink: return file_exists(k.pty_link);
    case Ready::HilRunning: return bus_->hil_running();
  }
  return true;
}

bool Runner::wait_ready(const PlannedChild& k, int64_t self_tests_before) {
  // Only udpm makes LCM's start-up self-test; elsewhere nothing to wait for.
  if (k.ready == Ready::Started || (k.ready == Ready::LcmUp && !is_udpm(url_))) return true;
  const auto t = Clock::now();
  while (secs_since(t) < k.ready_timeout_s) {
    bus_->await(1);
    if (is_ready(k, self_tests_before)) {
      trace(k.spec.name + " ready");
      return true;
    }
    sup_.poll();
    if (g_signal) {
      stop_with(130, "interrupted");
      return false;
    }
    if (!sup_.running(k.spec.name)) {
      stop_with(early_death(k.spec.name), k.spec.name + " ended before the run started");
      return false;
    }
  }
  const std::string what = k.spec.name + " was not ready within " + fmt_s(k.ready_timeout_s);
  if (k.ready_required) {
    std::cerr << "echorig: " << what << "\n";
    stop_with(1, what);
    return false;
  }
  say("note: " + what + "; starting the next process anyway");
  return true;
}

// ---------------------------------------------------------------- monitor
void Runner::monitor() {
  auto last_msg = Clock::now(), last_cmd = Clock::now(), last_progress = Clock::now();
  int64_t msgs = 0, cmds = 0;
  std::optional<Clock::time_point> finished_at;
  while (rc_ == 0) {
    // Batches: sleep, then handle everything queued, so echorig wakes ~100
    // times a second instead of once per message and leaves the CPU to the
    // sim and the controller.
    bus_->pump(10);
    if (g_signal) {
      stop_with(130, "interrupted by signal " + std::to_string(static_cast<int>(g_signal)));
      break;
    }
    sup_.poll();
    if (bus_->own_messages() != msgs) msgs = bus_->own_messages(), last_msg = Clock::now();
    if (bus_->commands() != cmds) cmds = bus_->commands(), last_cmd = Clock::now();
    if (!sup_.running("sim")) {
      sim_end_ = Clock::now();
      on_sim_exit();
      break;
    }
    if (rec_.run_finished() && !finished_at) {
      trace("RUN_FINISHED");
      finished_at = sim_end_ = Clock::now();
    }
    if (finished_at && secs_since(*finished_at) > 5.0) {
      // Our sim exits right after publishing RUN_FINISHED; one still
      // running 5 s later did not send it. Another run on the same LCM URL
      // did, and its messages are mixed into ours: not a result.
      say("sim did not exit 5 s after RUN_FINISHED; stopping it");
      stop_with(1, "RUN_FINISHED came while echorig's own sim kept running "
                   "(another run on this LCM URL?)");
      break;
    }
    if (!controller_side_alive() || !not_stalled(last_msg, last_cmd)) break;
    if (secs_since(last_progress) >= (tty_ ? 0.1 : 5.0)) {
      last_progress = Clock::now();
      progress(false);
    }
  }
}

void Runner::on_sim_exit() {
  trace("sim exited");
  const auto info = sup_.exit_info("sim");
  if (info && info->exited && info->code == 0) return;
  bus_->barrier(1.0);  // its last messages may still be queued
  if (rec_.run_finished()) return;
  stop_with(early_death("sim"),
            "sim ended early (" + (info ? info->describe() : std::string("?")) + ")");
}

bool Runner::controller_side_alive() {
  for (const auto& n : echorig::run::controller_side(opt_.controller)) {
    if (sup_.running(n) || rec_.run_finished()) continue;
    // A controller exits by itself on RUN_FINISHED, which may still be in
    // flight to us on a fast run: read what is queued before calling its
    // exit early.
    bus_->barrier(0.5);
    if (rec_.run_finished()) continue;
    stop_with(early_death(n), n + " ended early");
    return false;
  }
  return true;
}

bool Runner::not_stalled(Clock::time_point last_msg, Clock::time_point last_cmd) {
  const double stall_s = opt_.stall_timeout_s;
  if (secs_since(last_msg) > stall_s) {
    end_progress_line();
    std::cerr << "echorig: no LCM message for " << stall_s << " s: the run is stuck; stopping\n";
    stop_with(1, "no progress (no LCM message for " + fmt_s(stall_s) + ")");
    return false;
  }
  if (secs_since(last_cmd) > stall_s) {
    end_progress_line();
    const auto side = echorig::run::controller_side(opt_.controller);
    const std::string who = side.empty() ? std::string("sim") : side.back();
    std::cerr << "echorig: no WHEEL_CMD from the controller for " << stall_s
              << " s (the sim keeps timing out); stopping. Last lines of " << log_of(who)
              << ":\n"
              << tail_file(log_of(who), 12);
    stop_with(1, "the controller sent no WHEEL_CMD for " + fmt_s(stall_s));
    return false;
  }
  return true;
}

void Runner::progress(bool final_line) {
  if (opt_.quiet) return;
  const double wall = secs_since(t0_);
  const auto* st = rec_.latest_state();
  const double sim = st ? static_cast<double>(st->utime) * 1e-6 : 0.0;
  int step = -1;
  if (st) {  // the newest controller status at or before this tick
    const auto& rows = rec_.rows();
    auto it = rows.upper_bound(st->tick);
    for (int n = 0; n < 5 && it != rows.begin(); ++n) {
      --it;
      if (it->second.has_status) {
        step = it->second.step;
        break;
      }
    }
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "sim %7.2f s | wall %6.2f s | %6.0fx | tick %6lld | step %s",
                sim, wall, wall > 0 ? sim / wall : 0.0,
                static_cast<long long>(st ? st->tick : 0),
                step < 0 ? "-" : std::to_string(step).c_str());
  if (tty_) {
    std::cerr << "\r\033[K" << buf << (final_line ? "\n" : "") << std::flush;
    progress_shown_ = !final_line;
  } else {
    std::cerr << "echorig: " << buf << "\n";
  }
}

int Runner::early_death(const std::string& name) {
  const auto info = sup_.exit_info(name);
  end_progress_line();
  std::cerr << "echorig: " << name << " ended before the run finished ("
            << (info ? info->describe() : std::string("unknown")) << "); last lines of "
            << log_of(name) << ":\n"
            << tail_file(log_of(name), 12);
  const bool bad = info && info->exited && info->code == 2;
  return bad ? 2 : 1;
}

// ---------------------------------------------------------------- shut down
void Runner::shutdown() {
  // The sim first (it ends the run), then the controller side: a controller
  // exits by itself on RUN_FINISHED, so it gets a moment before SIGTERM;
  // the emulated board does not know the run ended.
  trace("shutdown");
  sup_.stop("sim", 3.0);
  for (const auto& n : echorig::run::controller_side(opt_.controller)) {
    if (n != "avr" && sup_.running(n) && !sup_.wait_exit(n, 1.0)) sup_.stop(n, 2.0);
  }
  sup_.stop("avr", 2.0);
  sup_.stop_all(2.0);
  close_gate();
  // Every child has stopped, so all they sent is on our socket: once our
  // own barrier message comes back, it is in the record too.
  if (bus_) {
    if (!bus_->barrier(1.0)) say("warning: LCM barrier not seen; the record may miss messages");
    bus_->close_log();
  }
  trace("children stopped");
}

// ---------------------------------------------------------------- reports
echorig::report::Summary Runner::summary() const {
  double sim_wall = 0.0;
  if (sim_start_ && sim_end_) sim_wall = std::chrono::duration<double>(*sim_end_ - *sim_start_).count();
  auto s = rec_.summarize(echorig::run::controller_kind_name(opt_.controller), wall_time_s_,
                          sim_wall);
  s.controller_command = opt_.controller_cmd;
  if (bus_) {
    s.run_id = bus_->run_id().value_or(0);
    s.foreign_messages = bus_->foreign_messages();
    s.other_run_ids = bus_->other_run_ids();
  }
  if (s.foreign_messages > 0) {
    std::string ids;
    for (const auto id : s.other_run_ids) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    s.failures.push_back("another run is on LCM URL " + url_ + " (run id " + ids + "): " +
                         std::to_string(s.foreign_messages) +
                         " of its messages ignored; use a URL of its own for each run");
    s.success = false;
  }
  if (!failure_.empty()) {
    s.failures.push_back(failure_);
    s.success = false;
  }
  return s;
}

template <typename Write>
bool write_file(const std::string& path, Write&& w) {
  std::ofstream f(path);
  w(f);
  return f.good();
}

int Runner::write_reports() {
  const auto s = summary();
  namespace rp = echorig::report;
  const std::string& d = opt_.out_dir;
  bool ok = write_file(d + "/summary.json", [&](std::ostream& f) { rp::write_summary_json(f, s); });
  ok = write_file(d + "/trajectory.csv",
                  [&](std::ostream& f) { rp::write_trajectory_csv(f, rec_.rows()); }) && ok;
  ok = write_file(d + "/trajectory.svg", [&](std::ostream& f) {
         rp::write_trajectory_svg(f, sc_, rec_.rows(), s);
       }) && ok;
  trace("summary, trajectory.csv and .svg written");
  // The replay page; a failure here costs the page, not the run's result.
  if (const std::string err = echorig::view::write_replay_html(d, sc_); !err.empty())
    say("warning: " + err);
  trace("reports written");
  int exit_code = rc_;
  if (!ok) {
    std::cerr << "echorig: cannot write the reports in " << d << "\n";
    if (exit_code == 0) exit_code = 1;
  }
  if (s.foreign_messages > 0) std::cerr << "echorig: " << s.failures.front() << "\n";
  if (bus_ && bus_->log_truncated()) {
    std::cerr << "echorig: warning: run.lcmlog reached its size limit; later messages are "
                 "not in it (the reports have them)\n";
  }
  if (!opt_.quiet) {
    std::cout << rp::format_summary(s);
    std::cout << "  output       " << d
              << "/{summary.json,trajectory.csv,trajectory.svg,replay.html,run.lcmlog}\n";
  }
  if (exit_code == 0 && !s.success) exit_code = 1;
  return exit_code;
}

// ---------------------------------------------------------------- the run
int Runner::run() {
  tty_ = ::isatty(STDERR_FILENO) == 1;
  if (const int rc = resolve()) return rc;
  if (const int rc = open_bus()) return rc;
  say("scenario " + sc_.name + " (" + sc_.source + "), controller " +
      echorig::run::controller_kind_name(opt_.controller) + ", LCM " + url_ + ", output " +
      opt_.out_dir);
  trace("bus open");
  try {
    launch();
    if (rc_ == 0) monitor();
  } catch (const std::exception& e) {
    std::cerr << "echorig: " << e.what() << "\n";
    stop_with(1, e.what());
  }
  wall_time_s_ = secs_since(t0_);
  if (sim_start_ && !sim_end_) sim_end_ = Clock::now();
  if (tty_ && progress_shown_) progress(true);
  shutdown();
  if (rc_ == 130 && !opt_.quiet) std::cerr << "echorig: interrupted; children stopped\n";
  return write_reports();
}

// The scenario, validated before anything starts; 0 or the exit status.
int load_scenario(const RunOptions& opt, echorig::Scenario& sc) {
  if (opt.scenario_path) {
    if (!file_exists(*opt.scenario_path)) {
      std::cerr << echorig::run::bad_input_text(*opt.scenario_path + ": no such file");
      return 2;
    }
#ifdef ECHORIG_HAVE_SCENARIO_IO
    try {
      sc = echorig::load_scenario_file(*opt.scenario_path);
    } catch (const std::exception& e) {
      std::cerr << "echorig: " << e.what() << "\n";
      return 2;
    }
#else
    std::cerr << "echorig: this build has no scenario loader (src/scenario); run without "
                 "SCENARIO\n";
    return 2;
#endif
  } else {
#ifdef ECHORIG_HAVE_DEFAULT_SCENARIO
    sc = echorig::default_scenario();
#endif
  }
  if (opt.mode == "lockstep") sc.sim.mode = echorig::SimMode::Lockstep;
  if (opt.mode == "realtime") sc.sim.mode = echorig::SimMode::Realtime;
  return 0;
}

void install_signal_handlers() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGHUP, &sa, nullptr);
  sa.sa_handler = on_child;
  ::sigaction(SIGCHLD, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
}

}  // namespace

namespace echorig::run {

int run_experiment(const RunOptions& options) {
  RunOptions opt = options;
  if (!opt.firmware.empty() && !file_exists(opt.firmware)) {
    std::cerr << bad_input_text("--firmware: " + opt.firmware + ": no such file");
    return 2;
  }
  struct stat fw {};
  if (!opt.firmware.empty() && (::stat(opt.firmware.c_str(), &fw) != 0 || !S_ISREG(fw.st_mode))) {
    std::cerr << bad_input_text("--firmware: " + opt.firmware + ": not a regular file");
    return 2;
  }
  echorig::Scenario sc;
  if (const int rc = load_scenario(opt, sc)) return rc;
  if (opt.out_dir.empty()) {
    if (!safe_folder_name(sc.name)) {
      std::cerr << bad_input_text("scenario name '" + sc.name.substr(0, 100) +
                                  "' cannot be a folder name (only A-Z a-z 0-9 . _ -, no "
                                  "leading dot); give --out DIR");
      return 2;
    }
    opt.out_dir = "out/" + sc.name;
  }
  if (!mkdir_p(opt.out_dir)) {
    std::cerr << bad_input_text("--out: cannot create directory '" + opt.out_dir + "'");
    return 2;
  }
  install_signal_handlers();
  Runner r(opt, sc);
  return r.run();
}

}  // namespace echorig::run
