// echorig report: metrics, JSON, CSV and the text summary (see report.hpp).
#include "echorig/report/report.hpp"
#ifdef ECHORIG_HAVE_GEOMETRY
#include "echorig/geometry.hpp"
#endif

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "echorig/report/wire.hpp"

namespace echorig::report {
namespace {

constexpr double kPi = 3.14159265358979323846;

// CSV numbers: fixed `prec` decimals (as printf's %.*f), trailing zeros
// trimmed to one digit after the point, -0.0 as 0.0; appended to `out`.
// Written with std::to_chars: the CSV of a run is tens of thousands of
// numbers, and snprintf cost more than the run's in-process simulation.
void append_num(std::string& out, double v, int prec = 6) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, prec);
  if (r.ec != std::errc()) return;  // cannot happen for a finite double below 1e40
  size_t n = static_cast<size_t>(r.ptr - buf);
  const char* dot = static_cast<const char*>(std::memchr(buf, '.', n));
  if (dot != nullptr) {
    const size_t keep = static_cast<size_t>(dot - buf) + 2;
    while (n > keep && buf[n - 1] == '0') --n;
  }
  if (n == 4 && std::memcmp(buf, "-0.0", 4) == 0) {
    out += "0.0";
    return;
  }
  out.append(buf, n);
}

void append_csv_num(std::string& out, double v, int prec = 6) {
  if (std::isfinite(v) && std::fabs(v) < 1e40) {
    append_num(out, v, prec);
  } else if (std::isfinite(v)) {  // far beyond any run; printf's form
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.*f", prec, v);
    out += buf;
  }
}

// summary.json numbers: rounded to `prec` decimals, so the file shows what
// the text summary means, not float noise; null when not finite.
nlohmann::ordered_json jnum(double v, int prec = 6) {
  if (!std::isfinite(v)) return nullptr;
  const double scale = std::pow(10.0, prec);
  const double r = std::round(v * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no -0.0
}

nlohmann::ordered_json jpoint(const std::optional<Point>& p) {
  if (!p) return nullptr;
  return nlohmann::ordered_json::array({jnum(p->x), jnum(p->y)});
}

// The metrics of the ROBOT_STATE path, one tick row after the other in
// tick order.
struct PathMetrics {
  PathMetrics(Summary& summary, const TargetArea& target)
      : s(summary), tx(target.center.x), ty(target.center.y), tr(target.radius) {}
  void add(int64_t tick, const TickRow& r);
  void add_wall_sample(double dist);
  void add_events(const TickRow& r, const Point& p);

  Summary& s;
  const double tx, ty, tr;
  int contact_rises = 0;
  bool prev_contact = false;
  bool have_prev = false;
  Point prev{};
  int64_t prev_tick = -1;
  double sum = 0.0, sum_sq_err = 0.0;
  bool inside_target = false;
};

void PathMetrics::add(int64_t tick, const TickRow& r) {
  if (r.has_status && r.step >= 0 && r.step <= 4) {
    ++s.ticks_in_step[static_cast<size_t>(r.step)];
  }
  if (!r.has_state) return;
  ++s.ticks;
  if (s.ticks == 1) s.first_tick = tick;
  if (prev_tick >= 0 && tick > prev_tick + 1) s.missing_state_ticks += tick - prev_tick - 1;
  prev_tick = tick;
  s.last_tick = tick;
  s.sim_time_s = static_cast<double>(r.utime) * 1e-6;
  const Point p{r.x, r.y};
  if (have_prev) s.path_length_m += std::hypot(p.x - prev.x, p.y - prev.y);
  prev = p;
  have_prev = true;
  s.final_position = p;
  if (r.in_contact && !prev_contact) ++contact_rises;
  prev_contact = r.in_contact;
  if (std::hypot(r.x - tx, r.y - ty) <= tr) inside_target = true;
  add_events(r, p);
  if (r.has_status && r.step == 3 && std::isfinite(r.obstacle_distance_m)) {
    add_wall_sample(r.obstacle_distance_m);
  }
}

void PathMetrics::add_events(const TickRow& r, const Point& p) {
  if ((r.events & kEventHit) != 0) {
    ++s.hit_count;
    if (!s.hit_point) s.hit_point = p;
  }
  if ((r.events & kEventLeave) != 0) {
    ++s.leave_count;
    s.leave_point = p;  // the last leave is the one that counts
  }
}

void PathMetrics::add_wall_sample(double dist) {
  auto& w = s.wall_distance;
  if (w.samples == 0) {
    w.min = w.max = dist;
  } else {
    w.min = std::min(w.min, dist);
    w.max = std::max(w.max, dist);
  }
  ++w.samples;
  sum += dist;
  sum_sq_err += (dist - s.d) * (dist - s.d);
}

// SIM_EVENTs: command timeouts, the finish, and what collisions and the
// target need.
void apply_events(const std::vector<Event>& events, Summary& s, int& collision_events,
                  bool& target_event) {
  for (const auto& e : events) {
    switch (e.type) {
      case static_cast<int>(SimEventType::Collision): ++collision_events; break;
      case static_cast<int>(SimEventType::CommandTimeout): ++s.command_timeouts; break;
      case static_cast<int>(SimEventType::TargetReached): target_event = true; break;
      case static_cast<int>(SimEventType::RunFinished):
        s.run_finished = true;
        s.finish_reason = e.detail;
        s.sim_time_s = std::max(s.sim_time_s, static_cast<double>(e.utime) * 1e-6);
        break;
      default: break;
    }
  }
}

void finish_wall_distance(WallDistance& w, double sum, double sum_sq_err) {
  if (w.samples > 0) {
    const double n = static_cast<double>(w.samples);
    w.mean = sum / n;
    w.rms_error = std::sqrt(sum_sq_err / n);
  }
}

void add_failures(Summary& s) {
  if (!s.run_finished) s.failures.push_back("run did not finish (no SIM_EVENT RUN_FINISHED)");
  if (!s.reached_target_area) s.failures.push_back("target area not reached");
  if (s.collisions > 0) s.failures.push_back(std::to_string(s.collisions) + " collision(s)");
  if (s.ticks == 0) s.failures.push_back("no ROBOT_STATE received");
}

}  // namespace

// ---------------------------------------------------------------- recorder
RunRecorder::RunRecorder(const Scenario& scenario) : scenario_(scenario) {}

TickRow& RunRecorder::row(int64_t tick) {
  // Messages come mostly in tick order: the newest row, or one after it,
  // needs no search of the map.
  if (!rows_.empty() && rows_.rbegin()->first == tick) return rows_.rbegin()->second;
  auto it = (rows_.empty() || rows_.rbegin()->first < tick) ? rows_.end() : rows_.find(tick);
  if (it == rows_.end()) {
    it = rows_.emplace_hint(rows_.end(), tick, TickRow{});
    it->second.tick = tick;
  }
  return it->second;
}

const TickRow* RunRecorder::latest_state() const {
  if (latest_state_tick_ < 0) return nullptr;
  auto it = rows_.find(latest_state_tick_);
  return it == rows_.end() ? nullptr : &it->second;
}

bool RunRecorder::feed_raw(const std::string& channel, const void* data, int size) {
  const size_t n = size > 0 ? static_cast<size_t>(size) : 0;
  bool ok = true;
  switch (wire::channel_of(channel)) {
    case wire::Channel::RobotState:
      if (const auto m = wire::decode_robot_state(data, n)) feed(*m); else ok = false;
      break;
    case wire::Channel::Sonar:
      if (const auto m = wire::decode_sonar(data, n)) feed(m->tick, m->sonar); else ok = false;
      break;
    case wire::Channel::WheelCmd:
      if (const auto m = wire::decode_wheel_cmd(data, n)) feed(m->tick, m->cmd); else ok = false;
      break;
    case wire::Channel::ControllerStatus:
      if (const auto m = wire::decode_controller_status(data, n)) feed(*m); else ok = false;
      break;
    case wire::Channel::SimEvent:
      if (const auto m = wire::decode_sim_event(data, n)) feed(*m); else ok = false;
      break;
    default:
      break;
  }
  if (!ok) ++malformed_;
  return ok;
}

void RunRecorder::feed(const RobotState& m) {
  if (m.tick < 0 || !std::isfinite(m.x) || !std::isfinite(m.y)) {
    ++malformed_;
    return;
  }
  TickRow& r = row(m.tick);
  r.has_state = true;
  r.utime = m.utime;
  r.x = m.x;
  r.y = m.y;
  r.theta = m.theta;
  r.obstacle_distance_m = m.obstacle_distance_m;
  r.in_contact = m.in_contact;
  ++state_count_;
  if (m.tick >= latest_state_tick_) latest_state_tick_ = m.tick;
}

void RunRecorder::feed(int64_t tick, const std::array<SonarReading, kSonarCount>& sonar) {
  if (tick < 0) {
    ++malformed_;
    return;
  }
  TickRow& r = row(tick);
  r.has_sonar = true;
  for (size_t i = 0; i < sonar.size(); ++i) {
    const SonarReading& s = sonar[i];
    if (s.echo && std::isfinite(s.range_m) && s.range_m >= 0.0) {
      r.range_m[i] = s.range_m;
    } else {
      r.range_m[i] = std::nullopt;
    }
  }
}

void RunRecorder::feed(int64_t tick, const ServoCommand& cmd) {
  if (tick < 0) {
    ++malformed_;
    return;
  }
  TickRow& r = row(tick);
  r.has_cmd = true;
  r.left_pulse_us = cmd.left_pulse_us;
  r.right_pulse_us = cmd.right_pulse_us;
}

void RunRecorder::feed(const ControllerStatus& m) {
  if (m.tick < 0) {
    ++malformed_;
    return;
  }
  TickRow& r = row(m.tick);
  r.has_status = true;
  r.step = m.step;
  r.events |= m.events;
  r.e_k_m = m.e_k_m;
  r.sensors_stale = m.sensors_stale;
}

void RunRecorder::feed(const SimEvent& m) {
  Event e;
  e.type = static_cast<int>(m.type);
  e.tick = m.tick;
  e.utime = m.utime;
  e.x = m.x;
  e.y = m.y;
  e.detail = m.detail;
  events_.push_back(std::move(e));
  if (m.type == SimEventType::RunFinished) run_finished_ = true;
}

Summary RunRecorder::summarize(const std::string& controller, double wall_time_s,
                               double sim_wall_time_s) const {
  Summary s;
  s.scenario = scenario_.name;
  s.controller = controller;
  s.d = scenario_.controller.d;
  s.wall_time_s = wall_time_s;
  s.sim_wall_time_s = sim_wall_time_s > 0.0 ? sim_wall_time_s : 0.0;
  s.malformed_messages = malformed_;

  PathMetrics pm(s, scenario_.target);
  for (const auto& [tick, r] : rows_) pm.add(tick, r);
  finish_wall_distance(s.wall_distance, pm.sum, pm.sum_sq_err);

  int collision_events = 0;
  bool target_event = false;
  apply_events(events_, s, collision_events, target_event);
  s.collisions = std::max(collision_events, pm.contact_rises);
  s.reached_target_area = target_event || pm.inside_target;
  const double rt_wall = s.sim_wall_time_s > 0.0 ? s.sim_wall_time_s : wall_time_s;
  if (rt_wall > 0.0) s.real_time_factor = s.sim_time_s / rt_wall;

  add_failures(s);
  s.success = s.failures.empty();
  return s;
}

// ---------------------------------------------------------------- log file
int64_t read_lcm_log(const std::string& path, RunRecorder& rec) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open LCM log");
  int64_t n = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    rec.feed_raw(ev->channel, ev->data, ev->datalen);
    ++n;
  }
  return n;
}

// ---------------------------------------------------------------- JSON
void write_summary_json(std::ostream& os, const Summary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["controller"] = s.controller;
  if (!s.controller_command.empty()) j["controller_command"] = s.controller_command;
  j["success"] = s.success;
  j["reached_target_area"] = s.reached_target_area;
  j["collisions"] = s.collisions;
  j["run_finished"] = s.run_finished;
  j["finish_reason"] = s.finish_reason;
  j["command_timeouts"] = s.command_timeouts;
  j["sim_time_s"] = jnum(s.sim_time_s);
  j["wall_time_s"] = jnum(s.wall_time_s);
  j["sim_wall_time_s"] = jnum(s.sim_wall_time_s);
  j["real_time_factor"] = jnum(s.real_time_factor, 2);
  j["path_length_m"] = jnum(s.path_length_m);
  j["hit_point"] = jpoint(s.hit_point);
  j["leave_point"] = jpoint(s.leave_point);
  j["hit_count"] = s.hit_count;
  j["leave_count"] = s.leave_count;
  j["final_position"] = jpoint(s.final_position);
  j["d"] = jnum(s.d);
  const auto& w = s.wall_distance;
  const bool any = w.samples > 0;
  j["wall_distance_m"] = {{"mean", any ? jnum(w.mean) : nullptr},
                          {"min", any ? jnum(w.min) : nullptr},
                          {"max", any ? jnum(w.max) : nullptr},
                          {"rms_error", any ? jnum(w.rms_error) : nullptr},
                          {"samples", w.samples}};
  j["ticks_in_step"] = s.ticks_in_step;
  j["ticks"] = s.ticks;
  j["missing_state_ticks"] = s.missing_state_ticks;
  j["malformed_messages"] = s.malformed_messages;
  j["run_id"] = s.run_id;
  j["foreign_messages"] = s.foreign_messages;
  j["other_run_ids"] = s.other_run_ids;
  j["failures"] = s.failures;
  // Invalid UTF-8 (a detail string from the bus) is replaced, never thrown.
  os << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
}

// ---------------------------------------------------------------- CSV
void write_trajectory_csv(std::ostream& os, const std::map<int64_t, TickRow>& rows) {
  os << "tick,t,x,y,theta,step,u1,u2,u3,u4,u5,u6,left_pulse_us,right_pulse_us,"
        "obstacle_distance_m,in_contact\n";
  std::string line;
  for (const auto& [tick, r] : rows) {
    if (!r.has_state) continue;
    line.clear();
    line += std::to_string(tick);
    line += ',';
    append_csv_num(line, static_cast<double>(r.utime) * 1e-6);
    for (const double v : {r.x, r.y, r.theta}) {
      line += ',';
      append_csv_num(line, v);
    }
    line += ',';
    if (r.has_status) line += std::to_string(r.step);
    for (const auto& u : r.range_m) {
      line += ',';
      if (r.has_sonar && u) append_csv_num(line, *u, 4);
    }
    line += ',';
    if (r.has_cmd) line += std::to_string(r.left_pulse_us);
    line += ',';
    if (r.has_cmd) line += std::to_string(r.right_pulse_us);
    line += ',';
    append_csv_num(line, r.obstacle_distance_m);
    line += r.in_contact ? ",1\n" : ",0\n";
    os.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

// ---------------------------------------------------------------- outline
Outline obstacle_outline(const Obstacle& o, int circle_segments) {
  Outline out;
#ifdef ECHORIG_HAVE_GEOMETRY
  // The shared geometry helpers (include/echorig/geometry.hpp).
  for (const auto& p : echorig::obstacle_outline(o, circle_segments)) out.points.push_back({p.x, p.y});
  out.closed = echorig::obstacle_is_closed(o);
  return out;
#endif
  switch (o.type) {
    case ObstacleType::RegularPolygon: {
      const int n = std::max(3, o.sides);
      for (int i = 0; i < n; ++i) {
        const double a = (o.rotation_deg + 360.0 * i / n) * kPi / 180.0;
        out.points.push_back({o.center.x + o.radius * std::cos(a),
                              o.center.y + o.radius * std::sin(a)});
      }
      break;
    }
    case ObstacleType::Circle: {
      const int n = std::max(8, circle_segments);
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * i / n;
        out.points.push_back({o.center.x + o.radius * std::cos(a),
                              o.center.y + o.radius * std::sin(a)});
      }
      break;
    }
    case ObstacleType::Polygon:
      for (const auto& p : o.points) out.points.push_back({p.x, p.y});
      break;
    case ObstacleType::Wall:
      for (const auto& p : o.points) out.points.push_back({p.x, p.y});
      out.closed = false;
      break;
  }
  return out;
}

// ---------------------------------------------------------------- text
std::string format_summary(const Summary& s) {
  std::ostringstream os;
  const auto pt = [](const std::optional<Point>& p) {
    if (!p) return std::string("-");
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f) m", p->x, p->y);
    return std::string(buf);
  };
  char buf[256];
  os << "echorig run: " << s.scenario << " [" << s.controller << "]  "
     << (s.success ? "SUCCESS" : "FAILED") << "\n";
  if (s.sim_wall_time_s > 0.0) {
    std::snprintf(buf, sizeof buf,
                  "  sim time     %.2f s in %.2f s wall (sim ran %.2f s: %.0fx real time), "
                  "%lld ticks\n",
                  s.sim_time_s, s.wall_time_s, s.sim_wall_time_s, s.real_time_factor,
                  static_cast<long long>(s.ticks));
  } else {  // the sim's own running time is not known: no figure made up
    std::snprintf(buf, sizeof buf, "  sim time     %.2f s in %.2f s wall, %lld ticks\n",
                  s.sim_time_s, s.wall_time_s, static_cast<long long>(s.ticks));
  }
  os << buf;
  os << "  target area  " << (s.reached_target_area ? "reached" : "NOT reached")
     << "   collisions " << s.collisions;
  if (!s.finish_reason.empty()) os << "   finished: " << s.finish_reason;
  os << "\n";
  std::snprintf(buf, sizeof buf, "  path length  %.3f m\n", s.path_length_m);
  os << buf;
  os << "  hit point H  " << pt(s.hit_point) << "   leave point L  " << pt(s.leave_point) << "\n";
  if (s.wall_distance.samples > 0) {
    std::snprintf(buf, sizeof buf,
                  "  wall dist.   mean %.3f  min %.3f  max %.3f  rms err %.3f m (d = %.3f m, %d "
                  "ticks in Step 3)\n",
                  s.wall_distance.mean, s.wall_distance.min, s.wall_distance.max,
                  s.wall_distance.rms_error, s.d, s.wall_distance.samples);
    os << buf;
  } else {
    os << "  wall dist.   - (never in Step 3)\n";
  }
  os << "  ticks/step   ";
  for (size_t i = 0; i < s.ticks_in_step.size(); ++i) {
    os << (i ? "  " : "") << i << ":" << s.ticks_in_step[i];
  }
  os << "\n";
  if (s.command_timeouts > 0 || s.missing_state_ticks > 0 || s.malformed_messages > 0) {
    os << "  link         command timeouts " << s.command_timeouts << ", missing ticks "
       << s.missing_state_ticks << ", malformed " << s.malformed_messages << "\n";
  }
  for (const auto& f : s.failures) os << "  failure: " << f << "\n";
  return os.str();
}

}  // namespace echorig::report
