// echorig report: what one run did, computed from the stream of its LCM
// messages (live, or read back from run.lcmlog), and written as
// summary.json, trajectory.csv and trajectory.svg.
//
// Pure library: no sockets, no clocks, no processes. RunRecorder is fed the
// messages (raw bytes by channel name, or the core's plain structs, so a
// caller without LCM -- an in-process sweep -- builds the same Summary), in
// any order and with gaps; it keys everything by control tick. Summaries are
// computed on demand from what was fed so far.
//
// Units: SI (m, s, rad) unless a name says otherwise (_us microseconds,
// _deg degrees). World frame as in scenario.hpp: x east, y north.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "echorig/bridge/messages.hpp"
#include "echorig/scenario.hpp"
#include "echorig/world.hpp"

namespace echorig::report {

// What a controller decided at a tick (CONTROLLER_STATUS), the bridge's
// plain struct.
using ControllerStatus = bridge::ControllerStatus;
constexpr int kEventHit = ControllerStatus::kEventHit;      // Step 1 stopped at an obstacle (H)
constexpr int kEventLeave = ControllerStatus::kEventLeave;  // Step 4 left the obstacle (L)

struct Point {
  double x = 0.0;  // m
  double y = 0.0;  // m
};

// Everything known about one control tick k. Each part is present only if
// its message arrived (has_*).
struct TickRow {
  int64_t tick = 0;

  bool has_state = false;      // ROBOT_STATE
  int64_t utime = 0;           // sim time, us
  double x = 0.0, y = 0.0;     // axle centre, m
  double theta = 0.0;          // rad
  double obstacle_distance_m = 0.0;
  bool in_contact = false;

  bool has_sonar = false;      // SONAR
  // Range of U1..U6 in m; std::nullopt for "no echo" (or an invalid status).
  std::array<std::optional<double>, 6> range_m{};

  bool has_cmd = false;        // WHEEL_CMD
  int32_t left_pulse_us = 0, right_pulse_us = 0;

  bool has_status = false;     // CONTROLLER_STATUS
  int step = 0;                // controller step after this tick (0..4)
  int events = 0;              // controller_status_t::EVENT_* bits
  double e_k_m = 0.0;
  bool sensors_stale = false;
};

// A discrete SIM_EVENT, as received.
struct Event {
  int type = 0;          // sim_event_t constants (COLLISION = 1, ...)
  int64_t tick = 0;
  int64_t utime = 0;     // us
  double x = 0.0, y = 0.0;
  std::string detail;
};

// Wall-following quality: obstacle_distance_m of the ROBOT_STATE at every
// tick the controller reports Step 3 (true distance robot body <-> nearest
// obstacle). samples == 0 means the robot never followed a wall; then the
// other members are meaningless (written as null).
struct WallDistance {
  int samples = 0;
  double mean = 0.0, min = 0.0, max = 0.0;  // m
  double rms_error = 0.0;                   // m, RMS of (distance - d)
};

struct Summary {
  std::string scenario;          // scenario name
  std::string controller;        // "native", "hil", "firmware"
  bool success = false;          // reached target, no collision, run finished
  bool reached_target_area = false;
  bool run_finished = false;     // SIM_EVENT RUN_FINISHED seen
  std::string finish_reason;     // its detail ("target", "duration", ...)
  int collisions = 0;
  int command_timeouts = 0;      // SIM_EVENT COMMAND_TIMEOUT count
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;      // whole run: process start-up to the end
  double sim_wall_time_s = 0.0;  // wall time the sim process ran (0: unknown)
  double real_time_factor = 0.0; // sim_time_s / sim_wall_time_s (or / wall_time_s)
  double path_length_m = 0.0;
  std::optional<Point> hit_point;    // ROBOT_STATE at the first HIT event
  std::optional<Point> leave_point;  // ROBOT_STATE at the last LEAVE event
  int hit_count = 0, leave_count = 0;
  WallDistance wall_distance;
  double d = 0.10;               // m, scenario controller.d (the reference)
  std::array<int, 5> ticks_in_step{};  // from CONTROLLER_STATUS, index = step
  int64_t ticks = 0;             // ROBOT_STATE messages received
  int64_t first_tick = 0, last_tick = -1;
  int64_t missing_state_ticks = 0;  // gaps in the ROBOT_STATE tick sequence
  int64_t malformed_messages = 0;   // undecodable messages fed
  std::optional<Point> final_position;
  std::vector<std::string> failures;  // why success is false, human-readable

  // Set by the caller, not by summarize(): who ran it and what else was on
  // the bus (written to summary.json; 0 / empty = not applicable).
  int64_t run_id = 0;                  // the run id every program followed
  std::string controller_command;      // the external controller's command line
  int64_t foreign_messages = 0;        // messages of other runs, ignored
  std::vector<int64_t> other_run_ids;  // their run ids (the first few)
};

// Accumulates a run's messages. Copies what it needs from the scenario.
class RunRecorder {
 public:
  explicit RunRecorder(const Scenario& scenario);

  // Decodes `size` bytes of channel `channel` (ROBOT_STATE, SONAR,
  // WHEEL_CMD, CONTROLLER_STATUS, SIM_EVENT) and feeds it. Returns false
  // (and counts it malformed) when the bytes do not decode; other channels
  // are ignored and return true. Never throws, whatever the bytes.
  bool feed_raw(const std::string& channel, const void* data, int size);

  // The same as plain structs (what the sim publishes and the controller
  // reports at a tick). Ranges are used as given (the sim sends them as
  // float).
  void feed(const RobotState& m);                                    // ROBOT_STATE
  void feed(int64_t tick, const std::array<SonarReading, kSonarCount>& sonar);  // SONAR
  void feed(int64_t tick, const ServoCommand& cmd);                  // WHEEL_CMD
  void feed(const ControllerStatus& m);                              // CONTROLLER_STATUS
  void feed(const SimEvent& m);                                      // SIM_EVENT
  // Counts messages the caller could not decode.
  void note_malformed(int64_t n = 1) { malformed_ += n; }

  bool run_finished() const { return run_finished_; }
  const std::map<int64_t, TickRow>& rows() const { return rows_; }
  // Hands the rows over (the recorder is left without any): for a caller
  // that has summarized and keeps only the rows.
  std::map<int64_t, TickRow> take_rows() { return std::move(rows_); }
  const std::vector<Event>& events() const { return events_; }
  // Latest ROBOT_STATE, or nullptr before the first.
  const TickRow* latest_state() const;
  int64_t state_count() const { return state_count_; }
  int64_t malformed() const { return malformed_; }
  const Scenario& scenario() const { return scenario_; }

  // Metrics of everything fed so far.
  // wall_time_s: the whole run; sim_wall_time_s: the sim's own running time
  // (<= 0: unknown, the real-time factor then uses wall_time_s).
  Summary summarize(const std::string& controller, double wall_time_s,
                    double sim_wall_time_s = 0.0) const;

 private:
  TickRow& row(int64_t tick);
  Scenario scenario_;
  std::map<int64_t, TickRow> rows_;
  std::vector<Event> events_;
  bool run_finished_ = false;
  int64_t state_count_ = 0;
  int64_t latest_state_tick_ = -1;
  int64_t malformed_ = 0;
};

// Reads an LCM event log (run.lcmlog) into `rec`. Returns the number of
// events read; throws std::runtime_error when the file cannot be opened.
int64_t read_lcm_log(const std::string& path, RunRecorder& rec);

// summary.json: one JSON object (UTF-8, pretty-printed, written with
// nlohmann/json). Numbers are rounded to 6 decimals (real_time_factor to 2);
// non-finite numbers and absent points are written as null.
void write_summary_json(std::ostream& os, const Summary& s);

// trajectory.csv: header line, then one row per tick with a ROBOT_STATE:
// tick,t,x,y,theta,step,u1..u6 (m, empty = no echo / missing),
// left_pulse_us,right_pulse_us (empty if missing),obstacle_distance_m,in_contact
void write_trajectory_csv(std::ostream& os, const std::map<int64_t, TickRow>& rows);

// trajectory.svg: the counterpart of the paper's Figs. 10-11: obstacles,
// safety band (offset d), start, target area, the path coloured by step with
// a legend, H and L, axes in metres with ticks, north up.
void write_trajectory_svg(std::ostream& os, const Scenario& scenario,
                          const std::map<int64_t, TickRow>& rows,
                          const Summary& s);

// `s` fit for XML/HTML text and attribute values (< > & " escaped).
std::string xml_escape(const std::string& s);

// The one-screen human-readable summary printed at the end of a run.
std::string format_summary(const Summary& s);

// Closed outline (or open polyline for walls) of one obstacle in world
// coordinates, m. Circles are approximated with `circle_segments` points.
// `closed` tells whether the last point connects back to the first.
struct Outline {
  std::vector<Point> points;
  bool closed = true;
};
Outline obstacle_outline(const Obstacle& o, int circle_segments = 72);

}  // namespace echorig::report
