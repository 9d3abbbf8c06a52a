// Implementation of loop_support.hpp (processes, LCM record and replay).
#include "loop_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include <echorig/compass_t.hpp>
#include <echorig/controller_status_t.hpp>
#include <echorig/encoders_t.hpp>
#include <echorig/hil_stats_t.hpp>
#include <echorig/sim_event_t.hpp>
#include <echorig/sonar_t.hpp>
#include <echorig/wheel_cmd_t.hpp>

extern char** environ;

namespace echorig::loop {

namespace {

double secs(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

template <class T>
std::optional<T> decode_as(const std::vector<uint8_t>& data) {
  T m;
  if (data.size() > static_cast<size_t>(INT32_MAX)) return std::nullopt;
  if (m.decode(data.data(), 0, static_cast<int>(data.size())) < 0) return std::nullopt;
  return m;
}

/// Tick of a sensor message on one of the three sensor channels, -1 if not.
int64_t sensor_tick(const RawMsg& m) {
  if (m.channel == "SONAR") {
    if (auto d = decode_as<echorig::sonar_t>(m.data)) return d->tick;
  } else if (m.channel == "COMPASS") {
    if (auto d = decode_as<echorig::compass_t>(m.data)) return d->tick;
  } else if (m.channel == "ENCODERS") {
    if (auto d = decode_as<echorig::encoders_t>(m.data)) return d->tick;
  }
  return -1;
}

struct Sink {
  struct Item {
    RawMsg msg;
    Clock::time_point t;
  };
  std::vector<Item> items;
  void on(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    const auto* p = static_cast<const uint8_t*>(rb->data);
    items.push_back({{channel, std::vector<uint8_t>(p, p + rb->data_size)}, Clock::now()});
  }
};

}  // namespace

std::string url_for_port(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=2097152";
}

std::string make_tmpdir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/" + prefix + "-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = mkdtemp(buf.data());
  return d ? std::string(d) : std::string();
}

TempDir::TempDir(const std::string& prefix) : path_(make_tmpdir(prefix)) {}

TempDir::~TempDir() {
  const char* keep = std::getenv("ECHORIG_KEEP_TMP");
  if (path_.empty() || (keep && *keep && std::string(keep) != "0")) return;
  std::error_code ec;  // a file still held open must not throw from here
  std::filesystem::remove_all(path_, ec);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool path_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

// ---------------------------------------------------------------- Proc

Proc::Proc(std::string name, std::vector<std::string> argv, std::string log)
    : name_(std::move(name)), log_(std::move(log)) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  t_start_ = Clock::now();
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc == 0) {
    pid_ = pid;
  } else {
    std::ofstream(log_, std::ios::app) << "posix_spawn " << argv[0] << ": " << std::strerror(rc)
                                       << "\n";
  }
}

Proc::~Proc() {
  if (pid_ > 0 && !reaped_) stop(2.0);
}

void Proc::reap(int status, const struct rusage& ru) {
  reaped_ = true;
  t_end_ = Clock::now();
  if (WIFEXITED(status)) code_ = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) signal_ = WTERMSIG(status);
  cpu_s_ = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

bool Proc::running() {
  if (pid_ <= 0 || reaped_) return false;
  int status = 0;
  struct rusage ru {};
  const pid_t r = ::wait4(pid_, &status, WNOHANG, &ru);
  if (r == pid_) {
    reap(status, ru);
    return false;
  }
  return r == 0;
}

bool Proc::wait_exit(double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (running()) {
    if (Clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

bool Proc::stop(double grace_s) {
  if (!running()) return true;
  ::kill(pid_, SIGTERM);
  if (wait_exit(grace_s)) return signal_ == 0;
  ::kill(pid_, SIGKILL);
  wait_exit(5.0);
  return false;
}

double Proc::wall_seconds() const { return secs((reaped_ ? t_end_ : Clock::now()) - t_start_); }

std::string Proc::describe(size_t tail_bytes) const {
  std::string s = name_ + " (pid " + std::to_string(pid_) + "): ";
  if (!reaped_)
    s += "still running";
  else if (signal_)
    s += "killed by signal " + std::to_string(signal_);
  else
    s += "exit " + std::to_string(code_);
  std::string log = slurp(log_);
  if (log.size() > tail_bytes) log = "..." + log.substr(log.size() - tail_bytes);
  return s + "; log " + log_ + ":\n" + log;
}

bool wait_for_path(const std::string& path, Proc& proc, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!path_exists(path)) {
    if (!proc.running() || Clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

std::optional<Cmd> decode_cmd(const std::vector<uint8_t>& data) {
  auto m = decode_as<echorig::wheel_cmd_t>(data);
  if (!m) return std::nullopt;
  Cmd c;
  c.tick = m->tick;
  c.utime = m->utime;
  c.left = m->left_pulse_us;
  c.right = m->right_pulse_us;
  return c;
}

// ---------------------------------------------------------------- record

std::optional<Recording> record_native_run(const std::string& sim_bin, const std::string& ctl_bin,
                                           const std::string& scenario, const std::string& url,
                                           const std::string& dir, double timeout_s,
                                           std::string* err) {
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    *err = "cannot open LCM at " + url;
    return std::nullopt;
  }
  Sink sink;
  lcm.subscribe(".*", &Sink::on, &sink)->setQueueCapacity(0);

  Proc ctl("echorig-controller", {ctl_bin, scenario, "--lcm-url", url, "--quiet"},
           dir + "/controller.log");
  if (!ctl.started()) {
    *err = ctl.describe();
    return std::nullopt;
  }
  Proc sim("echorig-sim", {sim_bin, scenario, "--lcm-url", url, "--mode", "lockstep", "--quiet"},
           dir + "/sim.log");
  if (!sim.started()) {
    *err = sim.describe();
    return std::nullopt;
  }
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  bool finished = false;
  while (Clock::now() < end) {
    lcm.handleTimeout(20);
    if (!finished) {
      for (size_t i = sink.items.size(); i-- > 0;) {
        if (sink.items[i].msg.channel != "SIM_EVENT") continue;
        auto e = decode_as<echorig::sim_event_t>(sink.items[i].msg.data);
        if (e && e->type == echorig::sim_event_t::RUN_FINISHED) finished = true;
        break;
      }
    }
    if (!sim.running() && finished) break;
    if (!sim.running() && !finished) {
      // give late datagrams a moment
      for (int i = 0; i < 10; i++) lcm.handleTimeout(10);
      break;
    }
  }
  while (lcm.handleTimeout(50) > 0) {
  }
  if (sim.running()) {
    sim.stop();
    *err = "echorig-sim did not finish within " + std::to_string(timeout_s) + " s: " +
           sim.describe();
    return std::nullopt;
  }
  if (sim.exit_code() != 0) {
    *err = sim.describe();
    return std::nullopt;
  }
  if (!ctl.wait_exit(5.0) || ctl.exit_code() != 0) {
    *err = "echorig-controller did not exit 0 after RUN_FINISHED: " + ctl.describe();
    return std::nullopt;
  }

  Recording rec;
  rec.wall_s = sim.wall_seconds();
  rec.messages = sink.items.size();
  std::map<int64_t, RecordedTick> by_tick;
  std::map<int64_t, std::set<std::string>> seen;
  for (const auto& it : sink.items) {
    const RawMsg& m = it.msg;
    if (m.channel == "SONAR" || m.channel == "COMPASS" || m.channel == "ENCODERS") {
      const int64_t k = sensor_tick(m);
      if (k < 0) continue;
      if (!seen[k].insert(m.channel).second) continue;  // handshake re-send
      auto& t = by_tick[k];
      t.tick = k;
      t.sensors.push_back(m);
    } else if (m.channel == "WHEEL_CMD") {
      auto c = decode_cmd(m.data);
      if (!c) continue;
      auto& t = by_tick[c->tick];
      t.tick = c->tick;
      if (!t.cmd) t.cmd = c;
    } else if (m.channel == "CONTROLLER_STATUS") {
      auto s = decode_as<echorig::controller_status_t>(m.data);
      if (!s) continue;
      auto& t = by_tick[s->tick];
      t.tick = s->tick;
      if (t.step < 0) t.step = s->step;
    } else if (m.channel == "MISSION") {
      if (!rec.mission) rec.mission = m;
    } else if (m.channel == "SIM_EVENT") {
      auto e = decode_as<echorig::sim_event_t>(m.data);
      if (e && e->type == echorig::sim_event_t::RUN_FINISHED && !rec.run_finished) {
        rec.run_finished = m;
        rec.finish_detail = e->detail;
      }
    }
  }
  for (auto& [k, t] : by_tick) {
    if (t.sensors.size() != 3) {
      rec.incomplete_ticks++;
      continue;
    }
    rec.ticks.push_back(std::move(t));
  }
  return rec;
}

// ---------------------------------------------------------------- replay

std::optional<Replay> replay(const Recording& rec, const std::string& url,
                             const ReplayOptions& opt, std::string* err) {
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    *err = "cannot open LCM at " + url;
    return std::nullopt;
  }
  // Handlers work on the current tick through these.
  struct State {
    std::map<int64_t, size_t> index;  // tick -> position
    Replay* out = nullptr;
    bool hil_running = false;
    void on(const lcm::ReceiveBuffer* rb, const std::string& channel) {
      const auto* p = static_cast<const uint8_t*>(rb->data);
      std::vector<uint8_t> d(p, p + rb->data_size);
      if (channel == "WHEEL_CMD") {
        auto c = decode_cmd(d);
        if (!c) return;
        auto it = index.find(c->tick);
        if (it == index.end()) return;
        ReplayTick& t = out->ticks[it->second];
        if (t.cmd) {
          t.extra_cmds++;
          return;
        }
        t.cmd = c;
        t.rtt_us = secs(Clock::now() - sent_at) * 1e6;
      } else if (channel == "CONTROLLER_STATUS") {
        auto s = decode_as<echorig::controller_status_t>(d);
        if (!s) return;
        auto it = index.find(s->tick);
        if (it == index.end()) return;
        ReplayTick& t = out->ticks[it->second];
        if (t.step < 0) t.step = s->step;
      } else if (channel == "HIL_STATS") {
        auto s = decode_as<echorig::hil_stats_t>(d);
        if (s && s->state == "running") hil_running = true;
      }
    }
    Clock::time_point sent_at;
  } st;
  Replay out;
  size_t n = rec.ticks.size();
  if (opt.max_ticks > 0 && opt.max_ticks < n) n = opt.max_ticks;
  out.ticks.resize(n);
  st.out = &out;
  for (size_t i = 0; i < n; i++) st.index[rec.ticks[i].tick] = i;
  for (const char* ch : {"WHEEL_CMD", "CONTROLLER_STATUS", "HIL_STATS"})
    lcm.subscribe(ch, &State::on, &st)->setQueueCapacity(0);

  if (opt.wait_hil_running) {
    const auto end = Clock::now() + std::chrono::duration<double>(opt.ready_timeout_s);
    while (!st.hil_running && Clock::now() < end) lcm.handleTimeout(20);
    if (!st.hil_running) {
      *err = "no HIL_STATS with state \"running\" within " + std::to_string(opt.ready_timeout_s) +
             " s (adapter link not up)";
      return std::nullopt;
    }
  }
  // The run's MISSION goes with the first tick, as the sim sends it (a
  // controller's first lockstep step waits for it).
  auto publish_tick = [&](size_t i) {
    if (i == 0 && rec.mission)
      lcm.publish(rec.mission->channel, rec.mission->data.data(),
                  static_cast<unsigned>(rec.mission->data.size()));
    for (const auto& m : rec.ticks[i].sensors)
      lcm.publish(m.channel, m.data.data(), static_cast<unsigned>(m.data.size()));
  };
  const auto t0 = Clock::now();
  bool first_answer = false;
  for (size_t i = 0; i < n; i++) {
    st.sent_at = Clock::now();
    publish_tick(i);
    const auto deadline = st.sent_at + std::chrono::duration<double>(opt.tick_timeout_s);
    auto resend = st.sent_at + std::chrono::duration<double>(opt.handshake_resend_s);
    while (!out.ticks[i].cmd && Clock::now() < deadline) {
      lcm.handleTimeout(5);
      if (!first_answer && !out.ticks[i].cmd && Clock::now() >= resend) {
        publish_tick(i);  // keeps sent_at: the round trip counts from the first copy
        resend = Clock::now() + std::chrono::duration<double>(opt.handshake_resend_s);
      }
    }
    if (out.ticks[i].cmd) {
      first_answer = true;
      out.answered++;
    }
    if (opt.gap_s > 0) {
      const auto until = Clock::now() + std::chrono::duration<double>(opt.gap_s);
      while (Clock::now() < until) lcm.handleTimeout(2);
    }
  }
  out.wall_s = secs(Clock::now() - t0);
  // late CONTROLLER_STATUS of the last tick
  for (int i = 0; i < 10; i++) lcm.handleTimeout(10);
  if (opt.send_finish && rec.run_finished) {
    const auto& m = *rec.run_finished;
    lcm.publish(m.channel, m.data.data(), static_cast<unsigned>(m.data.size()));
    for (int i = 0; i < 5; i++) lcm.handleTimeout(10);
  }
  return out;
}

size_t count_mismatches(const std::vector<std::optional<Cmd>>& ref,
                        const std::vector<std::optional<Cmd>>& got, std::string* report,
                        size_t max_lines) {
  size_t bad = 0;
  const size_t n = std::max(ref.size(), got.size());
  auto fmt = [](const std::optional<Cmd>& c) {
    if (!c) return std::string("(none)");
    return "tick " + std::to_string(c->tick) + " utime " + std::to_string(c->utime) + " L " +
           std::to_string(c->left) + " R " + std::to_string(c->right);
  };
  for (size_t i = 0; i < n; i++) {
    const std::optional<Cmd> a = i < ref.size() ? ref[i] : std::nullopt;
    const std::optional<Cmd> b = i < got.size() ? got[i] : std::nullopt;
    if (a && b && *a == *b) continue;
    if (bad < max_lines && report)
      *report += "  #" + std::to_string(i) + ": want " + fmt(a) + ", got " + fmt(b) + "\n";
    bad++;
  }
  return bad;
}

}  // namespace echorig::loop
