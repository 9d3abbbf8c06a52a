// echorig SimNode: the World on LCM, free of I/O. The shell (echorig-sim's
// main) owns the lcm::LCM object, the clock and the CSV file; it feeds the
// node and drains its outbox (the pattern of hil::AdapterCore):
//   start(now)                    publishes MISSION and tick 0
//   on_message(channel, bytes)    a WHEEL_CMD or MISSION from LCM
//   on_timer(now)                 call at next_deadline_us() (or earlier)
//   stop(now, "signal")           ends the run (SIGINT/SIGTERM)
//   take_outbox() / take_states() datagrams to publish, log lines, and one
//                                 RobotState per tick for --state-csv
// `now_us` is a monotonic wall clock in microseconds; it only paces
// real-time mode and drives re-sends and the give-up. Not thread-safe.
//
// Lockstep (sim.mode: lockstep): after tick k's sensors the node waits for a
// WHEEL_CMD of its run with tick k, however long: no wall-clock timeout
// changes the trajectory. While it waits it re-sends tick k's sensors and
// MISSION every resend_period_s (idempotent: a controller answers the same
// tick again). After give_up_s without an answer the run ends as failed
// (RUN_FINISHED "give-up"); that can end a run, never alter it.
// Real time: paced by now_us, the latest command wins, and no command for
// the command timeout stops the servos (COMMAND_TIMEOUT) until commands
// come back (COMMAND_RESUMED); MISSION is re-sent every second of simulated
// time (at least every resend_period_s), for controllers that join late.
//
// Run identity: every message carries config.run_id; WHEEL_CMDs of other
// runs are ignored and counted, and the first message of another run (a
// WHEEL_CMD or another sim's MISSION) is reported once as a warning.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "echorig/bridge/bridge.hpp"
#include "echorig/scenario.hpp"
#include "echorig/world.hpp"

namespace echorig {
namespace sim {

struct SimNodeConfig {
  int64_t run_id = 1;            // nonzero; echorig-sim picks a random one
  double resend_period_s = 0.1;  // lockstep: re-send an unanswered tick
  double give_up_s = 30.0;       // lockstep: end as failed after this; <= 0: never
};

struct SimCounters {
  uint64_t malformed = 0;    // undecodable / invalid WHEEL_CMDs
  uint64_t other_run = 0;    // WHEEL_CMDs of another run
  uint64_t ignored = 0;      // WHEEL_CMDs of this run for another tick
  uint64_t implausible = 0;  // of those: ticks far ahead of the current one
  uint64_t resends = 0;      // lockstep re-sends of a tick
  int64_t timeouts = 0;      // real time: COMMAND_TIMEOUT events
  int64_t other_run_id = 0;  // the first other run seen, 0 if none
};

// --state-csv: the header line and one line per tick (both end in '\n').
const char* state_csv_header();
std::string state_csv_row(const RobotState& s);

// The MISSION of a scenario's run (utime 0, curves from the servo config).
bridge::Mission mission_of(const Scenario& s);

class SimNode {
 public:
  // `scenario` must have passed validation. Throws what World throws.
  SimNode(const Scenario& scenario, SimNodeConfig config);
  ~SimNode();

  void start(int64_t now_us);
  void on_message(const std::string& channel, const void* data, size_t size, int64_t now_us);
  void on_timer(int64_t now_us);
  // Earliest time on_timer has work; INT64_MAX when finished.
  int64_t next_deadline_us() const;
  void stop(int64_t now_us, const std::string& reason);

  bridge::Outbox take_outbox();
  std::vector<RobotState> take_states();

  bool finished() const { return finished_; }
  // "target", "duration", "signal" (success) or "give-up" (failed).
  const std::string& finish_reason() const { return reason_; }
  bool failed() const { return finished_ && reason_ == "give-up"; }

  const World& world() const { return *world_; }
  const SimCounters& counters() const { return counters_; }
  int64_t final_tick() const { return final_tick_; }
  double command_timeout_s() const { return timeout_s_; }
  bool lockstep() const { return lockstep_; }
  int64_t run_id() const { return cfg_.run_id; }

 private:
  void publish_event(const SimEvent& e);
  void own_event(SimEventType type, const std::string& detail);
  void begin_tick(int64_t now_us);
  void publish_sensors();
  void finish(const std::string& reason);
  void accept(const ServoCommand& c);
  void enter_timeout();
  void note_other_run(int64_t id, const char* what);
  void on_wheel_cmd(const void* data, size_t size, int64_t now_us);
  void realtime_step(int64_t now_us);
  void log(bridge::LogLine::Level l, std::string text);

  SimNodeConfig cfg_;
  std::unique_ptr<World> world_;
  bridge::Mission mission_;
  bool lockstep_ = true;
  double timeout_s_ = 1.0;
  int64_t final_tick_ = 0;
  int64_t period_us_ = 100000, dt_us_ = 5000, resend_us_ = 100000, give_up_us_ = 0;

  bool started_ = false, finished_ = false;
  std::string reason_;
  SensorFrame frame_;           // sensors of the current tick
  int64_t want_tick_ = -1;      // lockstep: the tick awaiting its command
  int64_t waiting_since_us_ = 0, next_resend_us_ = 0;
  // Real time.
  int64_t next_step_us_ = 0, last_cmd_us_ = 0, last_rt_tick_ = 0;
  std::optional<ServoCommand> got_;
  bool timed_out_ = false;

  SimCounters counters_;
  bridge::Outbox out_;
  std::vector<RobotState> states_;
};

}  // namespace sim
}  // namespace echorig
