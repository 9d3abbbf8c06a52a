# The paper's experiment (Wu et al. 2017, Figs. 10-12): a hexagonal obstacle of
# circumradius 0.5 m, the robot starting south of it heading north, the target
# area north of it on the same line. Every value here is the built-in default
# (this file loads to exactly default_scenario()), so it doubles as the
# reference of every key. Omit a key to keep its default. Types, units, bounds
# and defaults of every key: docs/scenario-keys.md (generated from the schema).
#
# Units: lengths in metres (m), times in seconds (s), angles in degrees (keys
# ending in _deg), servo pulse widths in microseconds (us), wheel speeds in
# rad/s. World frame: x east, y north; headings counter-clockwise from +x
# (90 = north); compass azimuths clockwise from north.

name: paper-hexagon              # label (A-Z a-z 0-9 . _ -): logs, reports, out/NAME;
                                 # default: the file name without .yaml

start:                           # initial pose of the axle centre Q_r
  x: 0.0                         # m (default 0.0)
  y: -1.3                        # m (default -1.3)
  heading_deg: 90.0              # deg counter-clockwise from +x (default 90 = north)

target:                          # the target area; reached when the robot centre is inside
  x: 0.0                         # m (default 0.0)
  y: 1.5                         # m (default 1.5)
  radius: 0.4                    # m, > 0 (default 0.4)

# Obstacles (default: this one hexagon). Types:
#   regular_polygon {center: [x, y], radius, sides, rotation_deg}
#   polygon {points: [[x, y], ...]}     (>= 3 points, simple, convex or concave)
#   circle {center: [x, y], radius}
#   wall {points: [[x, y], ...]}        (>= 2 points, open polyline, zero thickness)
# See example-*.yaml for each type. "obstacles: []" means none.
obstacles:
  - type: regular_polygon
    center: [0.0, 0.0]           # m (default [0, 0])
    radius: 0.5                  # m, circumradius, > 0 (default 0.5)
    sides: 6                     # >= 3 (default 6)
    rotation_deg: 0.0            # deg: vertex i at rotation + i*360/sides from +x;
                                 # 0 = a flat side faces south, toward the robot (default 0)

# arena: {min: [-2.0, -2.5], max: [2.0, 2.5]}   # m; boundary walls, off unless present

robot:
  wheel_radius: 0.033            # m, r (default 0.033, paper: 3.3 cm)
  track: 0.1057                  # m, 2b between the wheels (default 0.1057, paper: 10.57 cm)
  length: 0.15                   # m, body l along the heading (default 0.15)
  width: 0.12                    # m, body w (default 0.12)
  axle_offset: 0.0               # m, axle ahead of the body centre (default 0.0)
  mass: 0.6                      # kg, contact response only (default 0.6)
  encoder_ticks_per_rev: 32      # encoder ticks per wheel revolution (default 32)

sensors:
  sonar:                         # six SRF05, U1..U6
    # mounts: exactly 6 of {x, y, yaw_deg} in the robot frame at the axle centre
    # (x forward m, y left m, yaw deg counter-clockwise from forward). Default
    # (derived from the robot's length, width and axle_offset; shown for the
    # default robot):
    #   - {x: 0.075, y: 0.03, yaw_deg: 0}      # U1 front-left, looking forward
    #   - {x: 0.075, y: -0.03, yaw_deg: 0}     # U2 front-right, looking forward
    #   - {x: 0.045, y: -0.06, yaw_deg: -90}   # U3 right side, front
    #   - {x: 0.045, y: 0.06, yaw_deg: 90}     # U4 left side, front
    #   - {x: -0.045, y: -0.06, yaw_deg: -90}  # U5 right side, rear
    #   - {x: -0.045, y: 0.06, yaw_deg: 90}    # U6 left side, rear
    cone_deg: 30.0               # deg, full beam cone (default 30)
    rays: 7                      # rays cast across the cone, >= 1 (default 7)
    max_incidence_deg: 22.5      # deg, steeper incidence = specular loss (default 22.5)
    us_per_cm: 60.0              # us of echo per cm of range (default 60)
    min_echo_us: 100.0           # us, shorter echoes not reported (default 100, ~1.67 cm)
    max_echo_us: 25000.0         # us, longer = no echo (default 25000, ~4.17 m)
    noise_frac: 0.01             # Gaussian sigma as a fraction of range (default 0.01: 3 sigma = 3 %)
    # groups: sensor indices 0..5 fired together, in turn (default [[0, 1, 2, 3, 4, 5]])
    ping_interval_s: 0.05        # s between group firings (default 0.05, SRF05 minimum)
    model: rays                  # rays | echo (default rays; docs/sonar.md)
    # The echo model's constants (model: echo; the rays model ignores them):
    beam_deg: 55.0               # deg, full beam width at -6 dB (default 55, Devantech)
    specular_max_deg: 27.5       # deg, planes/circles silent beyond this incidence (default 27.5)
    plane_range_m: 4.0           # m, a normal plane heard on axis up to here (default 4, SRF05)
    corner_gain: 1.0             # concave 90-degree corner vs plane (default 1, estimate)
    corner_tolerance_deg: 30.0   # deg, corners of 90 +- this retro-reflect (default 30, estimate)
    edge_range_m: 1.0            # m, a convex edge/vertex heard on axis up to here (default 1, estimate)
    edge_visibility_deg: 60.0    # deg, edge heard within +- this of its bisector (default 60, estimate)
    echo_delay_us: 700.0         # us, trigger -> echo line high (default 700, SRF05)
    crosstalk: true              # sensors of one group hear each other's pings (default true)
  compass:                       # TDCM3-like
    resolution_deg: 0.1          # deg (default 0.1)
    noise_deg: 0.3               # deg, Gaussian sigma (default 0.3)
    bias_deg: 0.0                # deg, constant offset (default 0.0)
    hard_iron_deg: 0.0           # deg, amplitude of the once-per-revolution error (default 0.0)
    hard_iron_phase_deg: 0.0     # deg (default 0.0)
    rate_hz: 10.0                # Hz, new readings per second (default 10)

servos:                          # continuous-rotation servos (Parallax-style)
  left:
    # curve: [[pulse_us, wheel_rad_s], ...] sorted by pulse, monotone, wheel
    # speed in the robot's forward sense (measure it with the paper's Fig. 6
    # method). Default: stop at 1500 us, dead band +-4 us, 1520 us -> 1.0 rad/s,
    # about 5.03 rad/s (48 rpm) at 1700 us; the right curve is mirrored
    # (1480 us drives the right wheel forward).
    time_constant_s: 0.05        # s, first-order lag (default 0.05)
    min_pulse_us: 1300.0         # us, commands clamped to [min, max] (default 1300)
    max_pulse_us: 1700.0         # us (default 1700)
  right:
    time_constant_s: 0.05        # s (default 0.05)
    min_pulse_us: 1300.0         # us (default 1300)
    max_pulse_us: 1700.0         # us (default 1700)

controller:                      # the paper's wall-following algorithm (section 4, Table 1)
  target_heading_deg: 0.0        # deg, compass azimuth of the target (default 0 = north)
  wall_side: right               # right | left: the side the obstacle is kept on (default right)
  safe_D: 0.25                   # m, Step 1 stop distance, Eq. 6 (default 0.25)
  d: 0.10                        # m, safety distance to the wall, Eq. 8 (default 0.10)
  kp1: 0.5                       # PD gains (defaults 0.5, 0.1, 0.2, 0.04, the paper's)
  kd1: 0.1
  kp2: 0.2
  kd2: 0.04
  step1_v1: 1.0                  # rad/s, Step 1 wheel speed v1 (default 1.0)
  step1_v2: 0.0                  # rad/s, Step 1 yaw rate v2 (default 0.0)
  step2_v1: 0.6                  # rad/s, Step 2 v1 (default 0.6)
  step2_v2: 0.2                  # rad/s, Step 2 v2; sign follows wall_side (default 0.2)
  step3_v1: 1.5                  # rad/s, Step 3 v1 (default 1.5)
  v2_limit: 0.25                 # rad/s, |v2| saturation in Step 3 (default 0.25)
  leave_window_deg: 2.0          # deg, Step 4 window around the leave heading (default 2)
  sensor_timeout_s: 0.5          # s, stale sensors -> stop (default 0.5)
  # Beyond the paper (docs/paper-reproduction.md); the value in brackets gives
  # the paper's behaviour back:
  gate_margin: 0.20              # m, Steps 2-3 ignore side echoes beyond safe_D + this (< 0: off)
  align_fallback_deg: 150.0      # deg, Step 2 turned this far: Step 3 anyway (0: off)
  blind_v2: 0.0                  # rad/s, |v2| with both side sonars blind (0: v2_limit)
  front_guard: 0.12              # m, U1/U2 closer: turn away / a hit (0: off)
  max_hits: 8                    # obstacle encounters before a safe stop (0: no bound)
  goal: area                     # area (the paper) | point (reach target.x/y, dead reckoning)
  goal_tolerance: 0.05           # m, point goal: stop this close (default 0.05)
  turn_v2: 0.4                   # rad/s, |v2| of a turn on the spot (default 0.4)

sim:
  physics_dt: 0.005              # s, fixed physics step, <= control_period (default 0.005)
  control_period: 0.1            # s, sensor/command period, a multiple of physics_dt (default 0.1)
  duration: 300.0                # s of simulated time, then the run ends (default 300)
  seed: 1                        # one seed for every noise stream (default 1)
  mode: lockstep                 # lockstep | realtime (default lockstep)
  command_timeout_s: -1.0        # s of wall time without WHEEL_CMD before the servos stop;
                                 # < 0 = default: 1 s in lockstep, 3 control periods in realtime
  stop_at_target: true           # end the run when the target is reached (default true)
