// SimNode: the World on LCM without I/O (see sim_node.hpp).
#include "echorig/sim/sim_node.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "echorig/control/wallfollow.h"

namespace echorig {
namespace sim {

namespace bb = echorig::bridge;

namespace {

using bb::textf;

int64_t to_us(double s) { return static_cast<int64_t>(std::llround(s * 1e6)); }

int8_t forward_sign(const std::vector<ServoCurvePoint>& c) {
  return c.empty() || c.back().wheel_rad_s >= c.front().wheel_rad_s ? 1 : -1;
}

}  // namespace

const char* state_csv_header() {
  return "tick,t,x,y,theta,v,omega,left_pulse_us,right_pulse_us,in_contact,"
         "obstacle_distance_m\n";
}

std::string state_csv_row(const RobotState& s) {
  return textf("%lld,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%.9g\n",
                static_cast<long long>(s.tick), static_cast<double>(s.utime) * 1e-6, s.x, s.y,
                s.theta, s.v, s.omega, s.applied.left_pulse_us, s.applied.right_pulse_us,
                s.in_contact ? 1 : 0, s.obstacle_distance_m);
}

bb::Mission mission_of(const Scenario& s) {
  bb::Mission m;
  m.scenario_name = s.name;
  m.start_x = s.start.x;
  m.start_y = s.start.y;
  m.start_heading_deg = s.start.heading_deg;
  m.target_x = s.target.center.x;
  m.target_y = s.target.center.y;
  m.target_radius = s.target.radius;
  m.target_azimuth_deg = s.controller.target_heading_deg;
  m.control_period_s = s.sim.control_period;
  m.lockstep = s.sim.mode == SimMode::Lockstep;
  m.command_timeout_s =
      m.lockstep ? 0.0 : (s.sim.command_timeout_s > 0.0 ? s.sim.command_timeout_s
                                                        : 3.0 * s.sim.control_period);
  m.wheel_radius_m = s.robot.wheel_radius;
  m.track_m = s.robot.track;
  m.encoder_ticks_per_rev = s.robot.encoder_ticks_per_rev;
  m.stop_pulse_us = static_cast<int32_t>(WF_STOP_PULSE_US);
  m.min_pulse_us = static_cast<int32_t>(
      std::lround(std::max(s.left_servo.min_pulse_us, s.right_servo.min_pulse_us)));
  m.max_pulse_us = static_cast<int32_t>(
      std::lround(std::min(s.left_servo.max_pulse_us, s.right_servo.max_pulse_us)));
  m.left_curve = s.left_servo.curve.empty() ? default_left_servo_curve() : s.left_servo.curve;
  m.right_curve =
      s.right_servo.curve.empty() ? default_right_servo_curve() : s.right_servo.curve;
  m.left_forward_sign = forward_sign(m.left_curve);
  m.right_forward_sign = forward_sign(m.right_curve);
  return m;
}

SimNode::SimNode(const Scenario& scenario, SimNodeConfig config)
    : cfg_(config), world_(std::make_unique<World>(scenario)), mission_(mission_of(scenario)) {
  const SimConfig& sc = scenario.sim;
  lockstep_ = sc.mode == SimMode::Lockstep;
  timeout_s_ = sc.command_timeout_s > 0.0 ? sc.command_timeout_s
                                          : (lockstep_ ? 1.0 : 3.0 * sc.control_period);
  const double ticks = sc.duration / sc.control_period;
  const double r = std::round(ticks);
  final_tick_ = static_cast<int64_t>(
      std::fabs(ticks - r) < 1e-6 * std::max(1.0, r) ? r : std::ceil(ticks));
  period_us_ = to_us(sc.control_period);
  dt_us_ = std::max<int64_t>(1, to_us(sc.physics_dt));
  resend_us_ = std::max<int64_t>(1000, to_us(cfg_.resend_period_s));
  give_up_us_ = cfg_.give_up_s > 0.0 ? to_us(cfg_.give_up_s) : 0;
}

SimNode::~SimNode() = default;

void SimNode::log(bb::LogLine::Level l, std::string text) {
  out_.logs.push_back(bb::LogLine{l, std::move(text)});
}

bb::Outbox SimNode::take_outbox() {
  bb::Outbox o;
  std::swap(o, out_);
  return o;
}

std::vector<RobotState> SimNode::take_states() {
  std::vector<RobotState> s;
  std::swap(s, states_);
  return s;
}

void SimNode::publish_event(const SimEvent& e) {
  out_.datagrams.push_back(bb::to_datagram(cfg_.run_id, e));
  log(bb::LogLine::Info, textf("tick %lld t=%.3f s %s %s", static_cast<long long>(e.tick),
                                static_cast<double>(e.utime) * 1e-6, bb::sim_event_name(e.type),
                                e.detail.c_str()));
}

void SimNode::own_event(SimEventType type, const std::string& detail) {
  SimEvent e;
  e.type = type;
  e.tick = world_->tick();
  e.utime = world_->utime();
  const RobotState st = world_->state();
  e.x = st.x;
  e.y = st.y;
  e.detail = detail;
  publish_event(e);
}

void SimNode::finish(const std::string& reason) {
  if (finished_) return;
  finished_ = true;
  reason_ = reason;
  own_event(SimEventType::RunFinished, reason);
}

void SimNode::stop(int64_t, const std::string& reason) { finish(reason); }

void SimNode::publish_sensors() {
  for (bb::Datagram& g : bb::sensor_datagrams(cfg_.run_id, frame_))
    out_.datagrams.push_back(std::move(g));
}

// Publishes what happened and the state of the current tick; ends the run
// here, or publishes the tick's sensors and starts waiting for its answer.
void SimNode::begin_tick(int64_t now_us) {
  for (const SimEvent& e : world_->take_events()) publish_event(e);
  const RobotState st = world_->state();
  out_.datagrams.push_back(bb::to_datagram(cfg_.run_id, st));
  states_.push_back(st);
  if (world_->scenario().sim.stop_at_target && world_->target_reached()) return finish("target");
  if (world_->tick() >= final_tick_) return finish("duration");
  frame_ = world_->sense();
  publish_sensors();
  want_tick_ = world_->tick();
  waiting_since_us_ = now_us;
  next_resend_us_ = now_us + resend_us_;
}

void SimNode::start(int64_t now_us) {
  if (started_) return;
  started_ = true;
  mission_.utime = world_->utime();
  out_.datagrams.push_back(bb::to_datagram(cfg_.run_id, mission_));
  last_cmd_us_ = now_us;
  next_step_us_ = now_us + dt_us_;
  begin_tick(now_us);
}

void SimNode::accept(const ServoCommand& c) {
  if (timed_out_) {
    timed_out_ = false;
    own_event(SimEventType::CommandResumed, "commands arrive again");
  }
  world_->set_command(c);
}

void SimNode::enter_timeout() {
  world_->set_command(ServoCommand{1500, 1500});
  if (timed_out_) return;
  timed_out_ = true;
  ++counters_.timeouts;
  own_event(SimEventType::CommandTimeout,
            textf("no WHEEL_CMD for %.3f s: servos stopped", timeout_s_));
}

void SimNode::note_other_run(int64_t id, const char* what) {
  if (counters_.other_run_id != 0) return;
  counters_.other_run_id = id;
  log(bb::LogLine::Warn,
      textf("warning: another run (run id %lld) is on this LCM URL (its %s seen); its messages "
             "are ignored. Runs sharing a URL need distinct run ids.",
             static_cast<long long>(id), what));
}

void SimNode::on_message(const std::string& channel, const void* data, size_t size,
                         int64_t now_us) {
  if (channel == bb::kChannelWheelCmd) return on_wheel_cmd(data, size, now_us);
  if (channel == bb::kChannelMission) {
    const auto m = bb::decode_mission(data, size);
    if (m && m->run_id != cfg_.run_id) note_other_run(m->run_id, bb::kChannelMission);
  }
}

void SimNode::on_wheel_cmd(const void* data, size_t size, int64_t now_us) {
  const auto d = bb::decode_wheel_cmd(data, size);
  if (!d) {
    if (counters_.malformed++ < 5)
      log(bb::LogLine::Info, "ignoring malformed WHEEL_CMD: " + d.error);
    return;
  }
  if (d->run_id != cfg_.run_id) {
    ++counters_.other_run;
    return note_other_run(d->run_id, bb::kChannelWheelCmd);
  }
  if (finished_ || !started_) return;
  const int64_t tick = d->msg.tick;
  if (tick > want_tick_ + bb::kTickWindow) ++counters_.implausible;
  if (lockstep_) {
    if (tick != want_tick_) {
      ++counters_.ignored;
      return;
    }
    accept(d->msg.cmd);
    world_->advance_control_period();
    return begin_tick(now_us);
  }
  if (tick > want_tick_ || tick < last_rt_tick_) {
    ++counters_.ignored;
    return;
  }
  last_rt_tick_ = tick;
  got_ = d->msg.cmd;
}

void SimNode::realtime_step(int64_t now_us) {
  if (got_) {
    last_cmd_us_ = now_us;
    accept(*got_);
    got_.reset();
  } else if (now_us - last_cmd_us_ > to_us(timeout_s_)) {
    enter_timeout();
  }
  world_->step();
  next_step_us_ += dt_us_;
  // Fell more than one control period behind the wall clock (machine
  // overloaded, process stopped): drop the lag instead of bursting.
  if (now_us - next_step_us_ > period_us_) next_step_us_ = now_us;
  if (world_->utime() >= (world_->tick() + 1) * period_us_) {
    world_->advance_control_period();  // no further steps: bumps the tick
    if (world_->utime() - mission_.utime >= std::max<int64_t>(resend_us_, 1000000)) {
      mission_.utime = world_->utime();
      out_.datagrams.push_back(bb::to_datagram(cfg_.run_id, mission_));
    }
    begin_tick(now_us);
  }
}

void SimNode::on_timer(int64_t now_us) {
  if (!started_ || finished_) return;
  if (!lockstep_) {
    while (!finished_ && now_us >= next_step_us_) realtime_step(now_us);
    return;
  }
  if (give_up_us_ > 0 && now_us - waiting_since_us_ >= give_up_us_) {
    std::string why = textf("no WHEEL_CMD for tick %lld in %.1f s of wall time: giving up, the "
                             "run failed",
                             static_cast<long long>(want_tick_), cfg_.give_up_s);
    if (counters_.other_run_id != 0)
      why += textf(" (another run, run id %lld, is on this LCM URL)",
                    static_cast<long long>(counters_.other_run_id));
    log(bb::LogLine::Error, why);
    return finish("give-up");
  }
  if (now_us >= next_resend_us_) {
    ++counters_.resends;
    mission_.utime = world_->utime();
    out_.datagrams.push_back(bb::to_datagram(cfg_.run_id, mission_));
    publish_sensors();
    next_resend_us_ = now_us + resend_us_;
  }
}

int64_t SimNode::next_deadline_us() const {
  if (!started_ || finished_) return INT64_MAX;
  if (!lockstep_) return next_step_us_;
  const int64_t give_up = give_up_us_ > 0 ? waiting_since_us_ + give_up_us_ : INT64_MAX;
  return std::min(next_resend_us_, give_up);
}

}  // namespace sim
}  // namespace echorig
