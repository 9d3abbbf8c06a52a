# The paper's hexagon with the paper's sampling time t_s = 2 s (section 5):
# one sensor tick and one command every 2 s of simulated time. At Table 1's
# speeds the robot moves 6.6 cm per tick in Step 1 (v1 = 1 rad/s), 9.9 cm per
# tick in Step 3 (v1 = 1.5 rad/s) and turns 23 deg per tick in Step 2
# (v2 = 0.2 rad/s), so the control is coarse - as in the paper's Matlab
# simulation. Why Table 1's Step 2 fails at 2 s and how these values were
# chosen: docs/paper-reproduction.md, "The paper's t_s = 2 s", and the sweep
# program tests/control/ts2_sweep.cpp (build target ts2_sweep).
#
# Everything not listed here is the paper's value or our 0.1 s default: d =
# 0.10 m; kp1 0.5, kd1 0.1, kp2 0.2, kd2 0.04 (e_k in cm); Step 1 v1 = 1 and
# Step 3 v1 = 1.5 rad/s (Table 1); leave window +-2 deg (paper); safe_D 0.25 m
# and v2_limit 0.25 rad/s (ours, not in the paper); the SRF05-like sonar.
name: paper-ts2
controller:
  # DIFFERS FROM THE PAPER (Table 1, Step 2: v1 = 0.6, v2 = 0.2 rad/s).
  # At v2 = 0.2 the Step 2 turn is 23 deg per 2 s sample, while the side sonar
  # U5 only echoes within ~22.5 deg of parallel to the wall; the core ends
  # Step 2 two samples after U5's (filtered) minimum, so the robot over-turns
  # by ~70 deg and Step 3 starts with both side sonars blind (collision or
  # target missed in every obstacle scenario). A slow turn alone (v2 0.08 at
  # v1 0.6) aligns, but its ~0.3 m turning radius needs safe_D 0.35 and sweeps
  # the body to 2.6 cm of the hexagon. Halving v1 as well keeps the turn tight:
  # the core commands 1505 / 1493 us, which our servo model turns into about
  # 7 deg and 1.3 cm per sample (turning radius ~0.1 m; Table 1's is 0.15 m).
  # 1505 us is only 1 us outside the modelled +-4 us dead band: on a real
  # servo this speed is the least reliable part of the setting.
  step2_v1: 0.3                  # rad/s (paper 0.6)
  step2_v2: 0.04                 # rad/s (paper 0.2); also the Step 4 turn rate
  sensor_timeout_s: 5.0          # s: sensors arrive every 2 s, so "stale" must be longer
  scan_deg: 0                    # straight Steps 1/4 as the paper: the scan swings at
                                 # step2_v2 (0.04 rad/s here, 4.6 deg per sample), far
                                 # too slow to look anywhere at t_s = 2 s
sim:
  physics_dt: 0.005              # s (400 steps per control period)
  control_period: 2.0            # s, the paper's t_s
  duration: 600.0                # s of simulated time: 300 ticks
