// echorig scenario: everything one run needs, as plain configuration data.
//
// These structs are the immutable "model" of a run (MuJoCo's mjModel idea):
// loaded once, validated once, then only read. Mutable run state lives in
// World (world.hpp) and in the controller core. Every member has the default
// that reproduces the paper's experiment (Wu et al. 2017, Figs. 10-12), so a
// default-constructed Scenario *is* the built-in paper scenario.
//
// Frames and units (REP-103 style): SI inside (m, s, rad); world x east,
// y north, z up; heading theta counter-clockwise from +x (paper Eqs. 1-3).
// Degrees appear only where a user or a device speaks degrees, and the member
// name then ends in _deg. Compass azimuth is clockwise from north.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace echorig {

struct Vec2 {
  double x = 0.0;  // m
  double y = 0.0;  // m
};

struct Pose2 {
  double x = 0.0;            // m
  double y = 0.0;            // m
  double heading_deg = 90.0; // degrees, counter-clockwise from +x (90 = north)
};

// ---------------------------------------------------------------- obstacles
enum class ObstacleType { RegularPolygon, Polygon, Circle, Wall };

// One obstacle. Which members matter depends on `type`:
//  RegularPolygon: center, radius (circumradius), sides (>= 3), rotation_deg
//                  (vertex i is at angle rotation_deg + i*360/sides from +x;
//                  with sides = 6 and rotation 0 a vertex points east and a
//                  flat side faces south, toward a robot coming from the
//                  south; with rotation 30 a vertex points south).
//  Polygon:        points (>= 3, convex or concave, simple, either winding)
//  Circle:         center, radius
//  Wall:           points (>= 2): an open polyline of zero thickness
struct Obstacle {
  ObstacleType type = ObstacleType::RegularPolygon;
  Vec2 center{0.0, 0.0};
  double radius = 0.5;        // m
  int sides = 6;
  double rotation_deg = 0.0;  // the paper's hexagon: flat side toward the start
  std::vector<Vec2> points;   // m
};

// Axis-aligned rectangular boundary walls. Disabled by default.
struct Arena {
  bool enabled = false;
  Vec2 min{-2.0, -2.5};  // m
  Vec2 max{2.0, 2.5};    // m
};

struct TargetArea {
  Vec2 center{0.0, 1.5};  // m: north of the hexagon, on the start's line
  double radius = 0.40;   // m: reached when the robot centre is inside
};

// ---------------------------------------------------------------- robot
struct RobotConfig {
  double wheel_radius = 0.033;  // m, r
  double track = 0.1057;        // m, 2b (distance between the wheels)
  double length = 0.15;         // m, body l (along heading)
  double width = 0.12;          // m, body w
  // Offset of the wheel axle from the body centre along the heading (m); the
  // robot pose is the axle centre Q_r. Positive: the axle is ahead of centre.
  double axle_offset = 0.0;
  double mass = 0.6;            // kg (only contact response uses it)
  int encoder_ticks_per_rev = 32;
};

// Pulse width -> wheel speed of one servo, as measured with the paper's Fig. 6
// method. `points` are (pulse_us, wheel_rad_s) pairs sorted by pulse, with the
// wheel speed signed in the *robot's forward* sense for that wheel (so the
// mirrored mounting of the right servo shows as a falling curve). Between
// points the curve is linear; outside it is held at the end values.
struct ServoCurvePoint {
  double pulse_us = 1500.0;
  double wheel_rad_s = 0.0;
};
struct ServoConfig {
  std::vector<ServoCurvePoint> curve;  // empty = default_left/right_servo_curve()
  double time_constant_s = 0.05;       // first-order lag of the wheel speed
  double min_pulse_us = 1300.0;        // commands are clamped to this range
  double max_pulse_us = 1700.0;
};
// Parallax-style defaults: stop at 1500 us, dead band +-4 us, near-linear to
// about +-100 us, saturating at about 48 rpm (5.03 rad/s) at 1300/1700 us.
// Consistent with Table 1 (1.52 ms left -> 1 rad/s, 1.53 ms -> 1.5 rad/s).
std::vector<ServoCurvePoint> default_left_servo_curve();
std::vector<ServoCurvePoint> default_right_servo_curve();  // mirrored

// ---------------------------------------------------------------- sensors
// Mounting pose of one sonar on the body, relative to the axle centre, in
// the robot frame (x forward, y left), yaw counter-clockwise from forward.
struct SonarMount {
  double x = 0.0;        // m
  double y = 0.0;        // m
  double yaw_deg = 0.0;  // degrees
};

enum class SonarModel { Rays, Echo };

struct SonarConfig {
  // U1..U6. Default (paper Fig. 9, with U3/U5 on the right as Eq. 8 needs):
  // U1 front-left and U2 front-right looking forward; U3 front-right side and
  // U5 rear-right side looking right; U4 front-left side and U6 rear-left side
  // looking left. Empty = default_sonar_mounts(robot).
  std::vector<SonarMount> mounts;
  double cone_deg = 30.0;             // full beam cone
  int rays = 7;                       // rays cast across the cone (>= 1)
  double max_incidence_deg = 22.5;    // specular loss beyond this incidence
  double us_per_cm = 60.0;            // echo scale: range_cm = echo_us / 60
  double min_echo_us = 100.0;         // shorter echoes are not reported
  double max_echo_us = 25000.0;       // longer ones are "no echo"
  double noise_frac = 0.01;           // Gaussian sigma as a fraction of range
                                      // (3 sigma = the paper's 3 % error)
  // Firing schedule: groups of sensor indices (0-based) fired together; the
  // groups fire in turn, one every ping_interval_s, so one sensor is pinged
  // every groups.size() * ping_interval_s (SRF05: at most once per 50 ms).
  // Empty = one group of all six.
  std::vector<std::vector<int>> groups;
  double ping_interval_s = 0.05;

  // Which model turns the scene into a reading (docs/sonar.md):
  //  Rays: the ray cone above (cone_deg, rays, max_incidence_deg).
  //  Echo: each ping gathers the returns of planes, concave corners, convex
  //        edges/vertices and circles inside the beam, gives each an
  //        amplitude, and reads the first one above the detection threshold.
  SonarModel model = SonarModel::Rays;
  // Echo model. Amplitudes are normalised so that 1 is the detection
  // threshold; each *_range_m is the on-axis range at which that target's
  // echo falls to the threshold.
  double beam_deg = 55.0;          // full beam width at -6 dB (Devantech, SRF04/05 transducers)
  double specular_max_deg = 27.5;  // planes and circles: no echo beyond this incidence (half beam)
  double plane_range_m = 4.0;      // normal plane on axis (SRF05 rated range)
  double corner_gain = 1.0;        // 90-degree corner vs plane (estimate: ideal retro-reflector)
  double corner_tolerance_deg = 30.0;  // corners within 90 +- this are retro-reflectors (estimate)
  double edge_range_m = 1.0;       // convex edge/vertex on axis (estimate: diffraction is weak)
  double edge_visibility_deg = 60.0;   // heard within +- this of the edge's outward bisector (estimate)
  double echo_delay_us = 700.0;    // trigger -> burst and echo line high (SRF05)
  bool crosstalk = true;           // sensors of one group hear each other's pings
};

struct CompassConfig {
  double resolution_deg = 0.1;
  double noise_deg = 0.3;        // Gaussian sigma
  double bias_deg = 0.0;         // constant offset
  double hard_iron_deg = 0.0;    // amplitude of the once-per-revolution error
  double hard_iron_phase_deg = 0.0;
  double rate_hz = 10.0;         // new readings per second; held in between
};

// ---------------------------------------------------------------- controller
enum class WallSide { Right, Left };  // which side of the robot the obstacle is on
// What the controller drives to: the paper's target area (leave on the
// heading, go on), or the target point (dead reckoning, its further work).
enum class Goal { Area, Point, Line };

// The paper's algorithm parameters (section 4, Table 1), in SI units. The
// control core works in fixed point; src/control converts these.
struct ControllerConfig {
  double target_heading_deg = 0.0;  // compass azimuth of the target (0 = north)
  WallSide wall_side = WallSide::Right;
  double safe_D = 0.25;     // m, Eq. 6 (not given by the paper; see docs)
  double d = 0.10;          // m, Eq. 8 safety distance
  double kp1 = 0.5, kd1 = 0.1, kp2 = 0.2, kd2 = 0.04;
  double step1_v1 = 1.0, step1_v2 = 0.0;   // rad/s (Table 1)
  double step2_v1 = 0.6, step2_v2 = 0.2;   // rad/s; v2 sign follows wall_side
  double step3_v1 = 1.5;                   // rad/s
  double v2_limit = 0.25;                  // rad/s, |v2| saturation in Step 3 (see docs)
  double leave_window_deg = 2.0;           // Step 4 window around leave heading
  double sensor_timeout_s = 0.5;           // stale sensors -> stop
  // Beyond the paper (docs/paper-reproduction.md, "Differences"); each has
  // a value that gives the paper's behaviour back, named here.
  double gate_margin = 0.20;        // m: Steps 2-3 ignore side readings beyond
                                    // safe_D + gate_margin; < 0: off (paper)
  double align_fallback_deg = 150.0; // Step 2 turned this far without Eq. 7's
                                    // end: Step 3 anyway; 0: off (paper: stop at 180)
  double blind_v2 = 0.0;            // rad/s, |v2| at a corner with no side echo;
                                    // 0: v2_limit (paper)
  double front_guard = 0.12;        // m: in Steps 2-4, U1 or U2 closer than this
                                    // turns on the spot away first; in Steps 1/4
                                    // it is a hit; 0: off (paper)
  int max_hits = 8;                 // obstacle encounters before a safe stop; 0: no bound
  Goal goal = Goal::Area;           // area: the paper; point: reach target.center
  double goal_tolerance = 0.05;     // m, point goal: stop this close (estimate)
  double turn_v2 = 0.4;             // rad/s, a turn on the spot (front guard, point goal)
  double scan_deg = 20.0;           // deg: Steps 1/4 swing the heading +-scan_deg about
                                    // the goal heading; 0: off (paper: straight)
  double blind_arc = 0.02;          // m: Step 3's blind turn no tighter than a circle
                                    // of last side range + blind_arc about the
                                    // vertex, none in once the front guard hears
                                    // something; 0: off (paper: v2_limit)
  double guard_turn_deg = 45.0;     // deg: Step 3's front-guard turn on the spot goes
                                    // on until the heading has turned this far since
                                    // U1/U2 last heard the edge; 0: the tick hold alone
  bool lost_leave = true;           // Step 3 lost the wall, or Step 4's turn past 180 deg:
                                    // go on toward the target; false: safe stop (paper)
  bool loop_leave = true;           // point/line goals: once round the obstacle,
                                    // the hit-target line met again is a leave
                                    // even if not closer; false: off (Bug2)
  double side_guard = 0.07;         // m: Steps 1/4's drive on: U3 (wall side) closer is a
                                    // hit, U4 closer swings the scan away; 0: off (paper)
  bool leave_spin = false;          // Step 4's turn on the spot at turn_v2; false: Step 2's
                                    // forward arc
  double align_spin = 0.15;         // m: Step 2 after a hit with U1/U2 closer than this
                                    // turns on the spot at turn_v2; 0: off (paper: the arc)
  double back_off = 0.10;           // m: a turn on the spot with U1/U2 closer than this
                                    // backs straight off instead; 0: off (the turn)
  double side_spin = 0.10;          // m: a turn away from the obstacle (Steps 2, 4) once
                                    // the other side's front side sonar was closer than
                                    // this: on the spot for the rest of it; 0: off (the arc)
  double scan_side = 0.14;          // m: Steps 1/4's scan swings away from a face closer than
                                    // this on the wall side's front side sonar; 0: off
};

// ---------------------------------------------------------------- sim
enum class SimMode { Lockstep, Realtime };

struct SimConfig {
  double physics_dt = 0.005;       // s, fixed Box2D step
  double control_period = 0.1;     // s, sensors published / command applied
  double duration = 300.0;         // s of simulated time, then the run ends
  uint64_t seed = 1;               // one seed; each sensor derives its stream
  SimMode mode = SimMode::Lockstep;
  double command_timeout_s = -1.0; // < 0: default (1 s lockstep, 3 periods rt)
  bool stop_at_target = true;      // end the run when the target is reached
};

// Keys, units, bounds and help of every member: the schema rows in
// src/scenario/scenario_schema.cpp (docs/scenario-keys.md). A new member
// needs its default here and one row there.
struct Scenario {
  std::string name = "paper-hexagon";  // a label: [A-Za-z0-9._-], no leading dot
  std::string source = "<built-in>";   // file it came from, for messages
  Pose2 start{0.0, -1.3, 90.0};
  TargetArea target;
  std::vector<Obstacle> obstacles{Obstacle{}};
  Arena arena;
  RobotConfig robot;
  SonarConfig sonar;
  CompassConfig compass;
  ServoConfig left_servo;
  ServoConfig right_servo;
  ControllerConfig controller;
  SimConfig sim;
};

// The built-in paper scenario with every default filled in (servo curves,
// sonar mounts, firing groups): what the world and controllers consume.
Scenario default_scenario();

// Fills every "empty = default" member (curves, mounts, groups). Idempotent.
void fill_defaults(Scenario& s);

std::vector<SonarMount> default_sonar_mounts(const RobotConfig& robot);

}  // namespace echorig
