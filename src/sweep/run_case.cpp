// One case in-process (run_case.hpp). The loop mirrors echorig-sim's
// lockstep loop and echorig-controller's reply, message for message; each
// message takes the values its receiver would decode (wire_values.hpp).
#include "echorig/sweep/run_case.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "echorig/bridge/tick_assembler.hpp"
#include "echorig/control/core_io.hpp"
#include "echorig/sweep/wire_values.hpp"
#include "echorig/world.hpp"


namespace echorig::sweep {
namespace {

// The sim's last tick: sim.duration in control periods, rounded up unless
// it is a whole number to within rounding (as echorig-sim computes it).
int64_t final_tick(const SimConfig& sc) {
  const double ticks = sc.duration / sc.control_period;
  const double r = std::round(ticks);
  return static_cast<int64_t>(std::fabs(ticks - r) < 1e-6 * std::max(1.0, r) ? r : std::ceil(ticks));
}

// echorig-controller's CONTROLLER_STATUS for one answered tick (e_k as the
// message's float carries it).
report::ControllerStatus status_of(int64_t tick, int64_t utime, const wf_output_t& out) {
  report::ControllerStatus s;
  s.utime = utime;
  s.tick = tick;
  s.step = out.step;
  s.events = out.events;
  s.e_k_m = static_cast<double>(static_cast<float>(out.e_k_mm) / 1000.0f);
  s.sensors_stale = false;
  return s;
}

class Loop {
 public:
  Loop(const Scenario& sc) : world_(sc), rec_(sc), params_(to_core_params(sc)) {
    wf_init(&state_, &params_);
  }

  report::RunRecorder& run() {
    const int64_t last = final_tick(world_.scenario().sim);
    std::string reason;
    while (true) {
      for (const SimEvent& e : world_.take_events()) rec_.feed(e);
      rec_.feed(world_.state());
      if (world_.scenario().sim.stop_at_target && world_.target_reached()) {
        reason = "target";
        break;
      }
      if (world_.tick() >= last) {
        reason = "duration";
        break;
      }
      if (const std::optional<SensorFrame> f = sensors()) answer(*f);
      world_.advance_control_period();
    }
    finish(reason);
    return rec_;
  }

 private:
  // The three sensor messages of this tick, as the controller decodes and
  // assembles them.
  std::optional<SensorFrame> sensors() {
    const SensorFrame f = world_.sense();
    std::optional<SensorFrame> out;
    // The recorder gets the ranges as the SONAR message carries them.
    if (const auto m = sonar_as_received(bridge::sonar_part(f))) {
      rec_.feed(m->tick, m->sonar);
      out = asm_.add(*m);
    }
    if (const auto m = compass_as_received(bridge::compass_part(f))) out = asm_.add(*m);
    if (const auto m = encoders_as_received(bridge::encoders_part(f))) out = asm_.add(*m);
    return out;
  }

  void answer(const SensorFrame& f) {
    const wf_input_t in = to_core_input(f);
    wf_output_t out{};
    wf_step(&state_, &params_, &in, &out);
    const ServoCommand cmd{static_cast<int32_t>(out.left_pulse_us),
                           static_cast<int32_t>(out.right_pulse_us)};
    rec_.feed(f.tick, cmd);
    rec_.feed(status_of(f.tick, f.utime, out));
    const auto w = wheel_cmd_as_received(bridge::WheelCommand{f.tick, f.utime, cmd});
    if (w && w->tick == world_.tick()) world_.set_command(w->cmd);
  }

  void finish(const std::string& reason) {
    SimEvent e;
    e.type = SimEventType::RunFinished;
    e.tick = world_.tick();
    e.utime = world_.utime();
    const RobotState st = world_.state();
    e.x = st.x;
    e.y = st.y;
    e.detail = reason;
    rec_.feed(e);
  }

  World world_;
  report::RunRecorder rec_;
  wf_params_t params_;
  wf_state_t state_{};
  bridge::TickAssembler asm_;
};

}  // namespace

CaseRun run_case(const Scenario& sc, bool keep_rows) {
  Loop loop(sc);
  report::RunRecorder& rec = loop.run();
  CaseRun r;
  r.summary = rec.summarize("native", 0.0, 0.0);
  if (keep_rows) r.rows = rec.take_rows();
  return r;
}

}  // namespace echorig::sweep
