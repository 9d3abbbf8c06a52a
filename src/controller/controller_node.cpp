// ControllerNode: the control core on LCM without I/O (controller_node.hpp).
#include "echorig/controller/controller_node.hpp"

#include <climits>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "echorig/control/core_io.hpp"

namespace echorig {
namespace controller {

namespace bb = echorig::bridge;

using bb::textf;

ControllerNode::ControllerNode(const wf_params_t& params, ControllerNodeConfig config)
    : params_(params), cfg_(config), run_id_(config.run_id) {
  wf_init(&state_, &params_);
  timeout_us_ = static_cast<int64_t>(std::llround(cfg_.sensor_timeout_s * 1e6));
  if (timeout_us_ < 1000) timeout_us_ = 1000;
}

void ControllerNode::log(bb::LogLine::Level l, std::string text) {
  out_.logs.push_back(bb::LogLine{l, std::move(text)});
}

bb::Outbox ControllerNode::take_outbox() {
  bb::Outbox o;
  std::swap(o, out_);
  return o;
}

void ControllerNode::drop(const char* channel, const std::string& why) {
  ++counters_.dropped;
  if (counters_.dropped <= 10 || counters_.dropped % 100 == 0)
    log(bb::LogLine::Info,
        textf("dropped message %d on %s: %s", counters_.dropped, channel, why.c_str()));
}

bool ControllerNode::follow(int64_t id, int64_t tick, const char* what) {
  if (run_id_ == 0) {
    // Not following a run yet: only the start of one (MISSION, tick 0).
    if (tick > 0) {
      ++counters_.before_run;
      return false;
    }
    run_id_ = id;
    log(bb::LogLine::Info, textf("following run %lld (from its %s)", static_cast<long long>(id), what));
    return true;
  }
  if (id == run_id_) return true;
  ++counters_.other_run;
  if (counters_.other_run_id == 0) {
    counters_.other_run_id = id;
    log(bb::LogLine::Warn,
        textf("warning: another run (run id %lld) is on this LCM URL (its %s seen); following "
               "run %lld only",
               static_cast<long long>(id), what, static_cast<long long>(run_id_)));
  }
  return false;
}

void ControllerNode::on_message(const std::string& channel, const void* data, size_t size,
                                int64_t now_us) {
  if (finished_) return;
  if (channel == bb::kChannelSonar)
    on_part(bb::kChannelSonar, bb::decode_sonar(data, size), true, now_us);
  else if (channel == bb::kChannelCompass)
    on_part(bb::kChannelCompass, bb::decode_compass(data, size), false, now_us);
  else if (channel == bb::kChannelEncoders)
    on_part(bb::kChannelEncoders, bb::decode_encoders(data, size), false, now_us);
  else if (channel == bb::kChannelMission)
    on_mission(data, size, now_us);
  else if (channel == bb::kChannelSimEvent)
    on_sim_event(data, size);
}

template <class Part>
void ControllerNode::on_part(const char* channel, const bb::Decoded<bb::InRun<Part>>& d,
                             bool is_sonar, int64_t now_us) {
  if (!d) return drop(channel, d.error);
  if (!follow(d->run_id, d->msg.tick, channel)) return;
  if (d->msg.tick == 0 && assembler_.last_complete_tick() > 0) {
    // The same run id started again (a sim restarted with --run-id).
    log(bb::LogLine::Info, "tick 0 again: the run restarted, core reset");
    assembler_.reset();
    wf_init(&state_, &params_);
    last_tick_ = -1;
    last_answer_.reset();
  }
  if (d->msg.tick == last_tick_ && last_answer_) {
    // A re-sent tick we answered already: the answer may have been lost.
    if (is_sonar) {
      out_.datagrams.push_back(*last_answer_);
      ++counters_.reanswered;
    }
    return;
  }
  if (auto f = assembler_.add(d->msg)) ready(*f, now_us);
}

void ControllerNode::ready(const SensorFrame& f, int64_t now_us) {
  if (cfg_.scenario && cfg_.lockstep && !counters_.mission_seen) {
    if (!held_)
      log(bb::LogLine::Info, textf("tick %lld complete before the run's MISSION: waiting for it",
                                    static_cast<long long>(f.tick)));
    held_ = f;
    return;
  }
  act(f, now_us);
}

void ControllerNode::on_mission(const void* data, size_t size, int64_t now_us) {
  const auto d = bb::decode_mission(data, size);
  if (!d) return drop(bb::kChannelMission, d.error);
  if (!follow(d->run_id, -1, bb::kChannelMission) || counters_.mission_seen) return;
  counters_.mission_seen = true;
  const bb::Mission& m = d->msg;
  cfg_.lockstep = m.lockstep;
  std::string diff;
  if (std::fabs(m.target_azimuth_deg - cfg_.target_azimuth_deg) > 1e-9)
    diff += textf(" target azimuth %.3f deg (mine %.3f deg);", m.target_azimuth_deg,
                   cfg_.target_azimuth_deg);
  if (std::fabs(m.control_period_s - cfg_.control_period_s) > 1e-9)
    diff += textf(" control period %.4f s (mine %.4f s);", m.control_period_s,
                   cfg_.control_period_s);
  if (!diff.empty()) {
    counters_.mission_mismatch = true;
    log(bb::LogLine::Warn,
        "warning: the MISSION of run \"" + m.scenario_name + "\" differs from this controller's "
        "scenario:" + diff + (cfg_.scenario ? " following the MISSION" : " give both programs the same scenario file"));
  }
  if (cfg_.scenario) apply_mission(m);
  if (held_) {
    const SensorFrame f = *held_;
    held_.reset();
    act(f, now_us);
  }
}

namespace {

// The controller's scenario with where to go taken from the run's MISSION.
Scenario with_mission(Scenario sc, const bb::Mission& m) {
  sc.start = Pose2{m.start_x, m.start_y, m.start_heading_deg};
  sc.target.center = Vec2{m.target_x, m.target_y};
  sc.target.radius = m.target_radius;
  sc.controller.target_heading_deg = m.target_azimuth_deg;
  sc.sim.control_period = m.control_period_s;
  sc.robot.wheel_radius = m.wheel_radius_m;
  sc.robot.track = m.track_m;
  sc.robot.encoder_ticks_per_rev = m.encoder_ticks_per_rev;
  return sc;
}

}  // namespace

void ControllerNode::apply_mission(const bb::Mission& m) {
  if (counters_.answered > 0) {
    log(bb::LogLine::Warn, "warning: the run's MISSION came after the first step: ignored, "
                           "parameters from this controller's scenario");
    return;
  }
  try {
    params_ = to_core_params(with_mission(*cfg_.scenario, m));
  } catch (const std::exception& e) {
    log(bb::LogLine::Warn, std::string("warning: the run's MISSION gives no valid parameters (") +
                               e.what() + "): parameters from this controller's scenario");
    return;
  }
  wf_init(&state_, &params_);
  counters_.mission_applied = true;
  log(bb::LogLine::Info,
      textf("MISSION of run \"%s\": target (%.3f, %.3f) m, azimuth %.1f deg",
             m.scenario_name.c_str(), m.target_x, m.target_y, m.target_azimuth_deg));
}

void ControllerNode::on_sim_event(const void* data, size_t size) {
  const auto d = bb::decode_sim_event(data, size);
  if (!d) return drop(bb::kChannelSimEvent, d.error);
  if (run_id_ == 0 || d->run_id != run_id_) return;
  if (d->msg.type != SimEventType::RunFinished) return;
  log(bb::LogLine::Info, textf("RUN_FINISHED (%s) at tick %lld", d->msg.detail.c_str(),
                                static_cast<long long>(d->msg.tick)));
  finished_ = true;
}

void ControllerNode::act(const SensorFrame& f, int64_t now_us) {
  last_frame_us_ = now_us;
  if (stale_) {
    stale_ = false;
    log(bb::LogLine::Warn,
        textf("sensors back at tick %lld, resuming", static_cast<long long>(f.tick)));
  }
  const wf_input_t in = to_core_input(f);
  wf_output_t out{};
  wf_step(&state_, &params_, &in, &out);
  last_tick_ = f.tick;
  last_utime_ = f.utime;
  ++counters_.answered;
  publish(f.tick, f.utime, out, false);
  if (out.events & WF_EVENT_HIT)
    log(bb::LogLine::Info,
        textf("tick %lld: obstacle ahead (H), Step 2", static_cast<long long>(f.tick)));
  if (out.events & WF_EVENT_LEAVE)
    log(bb::LogLine::Info,
        textf("tick %lld: leave heading (L), Step 4", static_cast<long long>(f.tick)));
}

void ControllerNode::publish(int64_t tick, int64_t utime, const wf_output_t& out, bool stale) {
  const ServoCommand cmd{static_cast<int32_t>(out.left_pulse_us),
                         static_cast<int32_t>(out.right_pulse_us)};
  bb::Datagram w = bb::to_datagram(run_id_, bb::WheelCommand{tick, utime, cmd});
  if (!stale) last_answer_ = w;
  out_.datagrams.push_back(std::move(w));
  bb::ControllerStatus s;
  s.tick = tick;
  s.utime = utime;
  s.step = out.step;
  s.events = out.events;
  s.e_k_m = static_cast<double>(static_cast<float>(out.e_k_mm) / 1000.0f);
  s.v1_rad_s = static_cast<double>(static_cast<float>(out.v1_mrad_s) / 1000.0f);
  s.v2_rad_s = static_cast<double>(static_cast<float>(out.v2_mrad_s) / 1000.0f);
  s.cmd = cmd;
  s.sensors_stale = stale;
  s.dropped_messages = counters_.dropped;
  out_.datagrams.push_back(bb::to_datagram(run_id_, s));
}

void ControllerNode::on_timer(int64_t now_us) {
  if (last_tick_ < 0 || finished_) return;  // no sensors yet: nothing to answer
  const int64_t since = now_us - last_frame_us_;
  if (since < timeout_us_) return;
  if (!stale_) {
    stale_ = true;
    last_stop_us_ = now_us;
    if (cfg_.lockstep) {
      log(bb::LogLine::Warn,
          textf("no complete sensor tick for %.2f s (last tick %lld): the sim is slow or "
                 "paused; lockstep, so nothing is sent",
                 static_cast<double>(since) * 1e-6, static_cast<long long>(last_tick_)));
      return;
    }
    log(bb::LogLine::Warn,
        textf("no complete sensor tick for %.2f s (last tick %lld): sensors stale, commanding "
               "stop (1500/1500 us)",
               static_cast<double>(since) * 1e-6, static_cast<long long>(last_tick_)));
  } else if (cfg_.lockstep || now_us - last_stop_us_ < timeout_us_) {
    return;
  }
  last_stop_us_ = now_us;
  wf_output_t out{};
  wf_output_stop(&out);
  publish(last_tick_, last_utime_, out, true);  // keep the sim informed while stale
}

int64_t ControllerNode::next_deadline_us() const {
  if (last_tick_ < 0 || finished_) return INT64_MAX;
  if (!stale_) return last_frame_us_ + timeout_us_;
  return cfg_.lockstep ? INT64_MAX : last_stop_us_ + timeout_us_;
}

}  // namespace controller
}  // namespace echorig
