# The paper's experiment turned a quarter turn clockwise: the robot starts
# heading east, the hexagon (circumradius 0.5 m, a flat side toward the
# start) 1.3 m east of it, the target area 2.8 m east of the start. The
# target's compass azimuth is 90 (east).
name: target-east
start:
  x: -1.3
  y: 0.0
  heading_deg: 0.0               # deg counter-clockwise from +x: east
target:
  x: 1.5
  y: 0.0
  radius: 0.4
obstacles:
  - type: regular_polygon
    center: [0.0, 0.0]           # m
    radius: 0.5                  # m
    sides: 6
    rotation_deg: 30.0           # deg: a flat side faces west, toward the start
controller:
  target_heading_deg: 90.0       # deg, compass azimuth: east
