// echorig World: the Box2D model of the paper's robot among obstacles, with its
// servos, sonars, compass and encoders. Pure core: no LCM, no sockets, no
// clocks, no files. Time advances only through step().
//
// Ownership: World owns its b2World and every body in it. It copies the
// Scenario it is given and never changes it (immutable model vs mutable data).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "echorig/scenario.hpp"

namespace echorig {

constexpr int kSonarCount = 6;

// One sonar reading as the SRF05 reports it. `echo` false means "no echo"
// (nothing in range, specular loss, or the 30 ms timeout); then echo_us is
// kNoEchoPulseUs and range_m is -1, neither a valid distance.
constexpr int32_t kNoEchoPulseUs = 30000;
struct SonarReading {
  bool echo = false;
  int32_t echo_us = kNoEchoPulseUs;  // quantised to 1 us
  double range_m = -1.0;             // echo_us / us_per_cm / 100
  int64_t ping_utime = 0;            // sim time of the ping, us
};

struct SensorFrame {
  int64_t tick = 0;    // control tick k
  int64_t utime = 0;   // sim time of the tick, us
  std::array<SonarReading, kSonarCount> sonar{};
  double azimuth_deg = 0.0;   // compass, [0, 360), clockwise from north
  int32_t left_ticks = 0;     // cumulative, forward positive
  int32_t right_ticks = 0;
  int32_t ticks_per_rev = 32;
};

struct ServoCommand {
  int32_t left_pulse_us = 1500;
  int32_t right_pulse_us = 1500;
};

struct RobotState {
  int64_t tick = 0;
  int64_t utime = 0;
  double x = 0.0, y = 0.0;  // axle centre, m
  double theta = 0.0;       // rad, (-pi, pi], counter-clockwise from +x
  double v = 0.0;           // m/s forward
  double omega = 0.0;       // rad/s
  double left_wheel_rad_s = 0.0, right_wheel_rad_s = 0.0;
  ServoCommand applied;     // pulse widths the servos see now
  bool in_contact = false;
  double obstacle_distance_m = 0.0;  // robot body <-> nearest obstacle; large if none
};

enum class SimEventType : int8_t {
  Collision = 1,
  CollisionEnd = 2,
  CommandTimeout = 3,
  CommandResumed = 4,
  TargetReached = 5,
  RunFinished = 6,
};
struct SimEvent {
  SimEventType type = SimEventType::Collision;
  int64_t tick = 0;
  int64_t utime = 0;
  double x = 0.0, y = 0.0;
  std::string detail;
};

class World {
 public:
  // `scenario` must have passed validation; defaults are filled in here.
  explicit World(const Scenario& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const Scenario& scenario() const;

  // Servo pulse widths to apply from now on (clamped to the servo range).
  void set_command(const ServoCommand& cmd);

  // One physics step of scenario().sim.physics_dt: servo lag, kinematics,
  // Box2D contacts, and any sonar pings that fall due.
  void step();

  // Steps until the next control tick boundary (control_period), then
  // increments tick(). Returns the number of physics steps taken.
  int advance_control_period();

  // Sensor values at the current tick, as the devices report them now.
  SensorFrame sense();

  // Pin-level co-simulation, where the robot's own firmware decides when
  // each sonar pings: off = step() no longer fires the scheduled groups
  // (the readings then change only through ping_now()). On by default.
  void set_sonar_schedule(bool on);
  // Pings `sensors` (indices 0..5) together at the current pose and sim
  // time, as one group (the echo model's cross-talk applies among them),
  // and returns their readings in that order; sense() holds them too.
  // Draws each sensor's noise from its own stream, as a scheduled ping.
  std::vector<SonarReading> ping_now(const std::vector<int>& sensors);

  RobotState state() const;

  // Events since the last call (collisions, target reached), oldest first.
  std::vector<SimEvent> take_events();

  int64_t tick() const;
  int64_t utime() const;   // sim time, us
  double time_s() const;
  bool target_reached() const;

  // Shortest distance from the robot body to any obstacle (m) at the current
  // pose; the ground truth for "wall distance" metrics.
  double obstacle_distance() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace echorig
