// echorig ControllerNode: the control core (wallfollow.c) on LCM, free of
// I/O. The shell (echorig-controller's main) owns lcm::LCM and the clock,
// feeds messages in and publishes the outbox (the pattern of
// hil::AdapterCore):
//   on_message(channel, bytes, now)  SONAR/COMPASS/ENCODERS/MISSION/SIM_EVENT
//   on_timer(now)                    call at next_deadline_us() (or earlier)
//   take_outbox()                    WHEEL_CMD + CONTROLLER_STATUS, log lines
// `now_us` is a monotonic wall clock in microseconds (the stale watchdog).
//
// Run identity: the node follows exactly one run: config.run_id, or (0) the
// run of the first MISSION or tick-0 sensor message it sees. It answers with
// that run id, ignores and counts messages of other runs (and says so once),
// and finishes on that run's RUN_FINISHED.
//
// Each complete tick (TickAssembler) runs one wf_step and is answered with
// WHEEL_CMD and CONTROLLER_STATUS. A SONAR of the tick answered last (the
// sim re-sends a tick whose answer it did not get) is answered again with
// the same WHEEL_CMD, without a new step.
//
// Stale sensors (no complete tick for sensor_timeout_s after the first): in
// real time the node commands stop (1500/1500) for the last tick and repeats
// that every timeout until sensors return. In lockstep the sim waits for
// the controller, so stale sensors only mean the sim is slow or paused: the
// node says so and sends nothing (no wall-clock timeout alters the run).
//
// MISSION: with config.scenario set (echorig-controller always sets it), the
// run's MISSION says where to go -- start pose, target, target azimuth,
// control period, wheel geometry -- and the parameters are rebuilt from the
// scenario with those values before the first step; the scenario keeps what
// is the controller's own (gains, speeds, thresholds, servo curves). So a
// scenario's target is given once, to the sim. In lockstep the first
// complete tick waits for the MISSION (the sim re-sends both until
// answered), so the result never depends on which datagram came first.
// A MISSION that differs from the scenario is reported; one that cannot give
// valid parameters, or comes after the first step, is reported and ignored.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "echorig/bridge/bridge.hpp"
#include "echorig/control/wallfollow.h"
#include "echorig/scenario.hpp"

namespace echorig {
namespace controller {

struct ControllerNodeConfig {
  int64_t run_id = 0;             // 0: follow the first run seen
  double sensor_timeout_s = 0.5;  // stale watchdog (wall time)
  bool lockstep = true;           // until the run's MISSION says otherwise
  // What this controller's scenario says, compared with the MISSION.
  double target_azimuth_deg = 0.0;
  double control_period_s = 0.1;
  // The controller's scenario, to rebuild the parameters from the MISSION;
  // unset: the parameters given are used as they are.
  std::optional<Scenario> scenario;
};

struct ControllerCounters {
  uint64_t answered = 0;      // ticks stepped and answered
  uint64_t reanswered = 0;    // re-sent ticks answered again
  int32_t dropped = 0;        // malformed / wrong-type messages
  uint64_t other_run = 0;     // messages of another run
  uint64_t before_run = 0;    // sensors seen before the run to follow was known
  int64_t other_run_id = 0;   // first other run seen
  bool mission_seen = false;
  bool mission_mismatch = false;
  bool mission_applied = false;  // parameters rebuilt from the MISSION
};

class ControllerNode {
 public:
  ControllerNode(const wf_params_t& params, ControllerNodeConfig config);

  void on_message(const std::string& channel, const void* data, size_t size, int64_t now_us);
  void on_timer(int64_t now_us);
  int64_t next_deadline_us() const;

  bridge::Outbox take_outbox();
  bool finished() const { return finished_; }
  int64_t run_id() const { return run_id_; }
  const ControllerCounters& counters() const { return counters_; }
  const bridge::TickAssembler& assembler() const { return assembler_; }

 private:
  template <class Part>
  void on_part(const char* channel, const bridge::Decoded<bridge::InRun<Part>>& d,
               bool is_sonar, int64_t now_us);
  void on_mission(const void* data, size_t size, int64_t now_us);
  void on_sim_event(const void* data, size_t size);
  // False if a message of run `id` (tick `tick`, -1 if none) is not ours.
  bool follow(int64_t id, int64_t tick, const char* what);
  void drop(const char* channel, const std::string& why);
  void apply_mission(const bridge::Mission& m);
  // A complete tick: stepped, or held until the MISSION (lockstep).
  void ready(const SensorFrame& f, int64_t now_us);
  void act(const SensorFrame& f, int64_t now_us);
  void publish(int64_t tick, int64_t utime, const wf_output_t& out, bool stale);
  void log(bridge::LogLine::Level l, std::string text);

  wf_params_t params_;
  wf_state_t state_{};
  ControllerNodeConfig cfg_;
  int64_t run_id_ = 0;
  int64_t timeout_us_ = 500000;
  bridge::TickAssembler assembler_;
  int64_t last_tick_ = -1, last_utime_ = 0;
  std::optional<bridge::Datagram> last_answer_;  // WHEEL_CMD of last_tick_
  std::optional<SensorFrame> held_;               // waiting for the MISSION
  int64_t last_frame_us_ = 0, last_stop_us_ = 0;
  bool stale_ = false, finished_ = false;
  ControllerCounters counters_;
  bridge::Outbox out_;
};

}  // namespace controller
}  // namespace echorig
