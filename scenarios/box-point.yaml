# The point goal (the paper's further work): a wide box (1.4 x 0.4 m,
# rotated 20 degrees) across the way, and a target POINT beyond it, north of
# the start and 0.3 m east of its line. With the paper's area goal the robot
# would leave on the heading and pass the point by; with controller.goal
# point it keeps a dead-reckoning pose (encoders + compass), leaves the box
# where the hit-target line is met again, and stops within goal_tolerance.
# The target area is the 5 cm circle around the point, so "reached" means
# the true centre within 5 cm; the run goes on to sim.duration, so the final
# position shows where the controller itself stopped.
name: box-point
start:
  x: 0.0
  y: -1.3
  heading_deg: 90.0
target:
  x: 0.3
  y: 1.2
  radius: 0.05                   # m: the goal tolerance
obstacles:
  - type: polygon                # 1.4 x 0.4 m, centred at the origin, rotated 20 deg
    points: [[-0.589, -0.427], [0.726, 0.051], [0.589, 0.427], [-0.726, -0.051]]
controller:
  target_heading_deg: 6.84       # deg, compass azimuth from the start to the point
  goal: point
  goal_tolerance: 0.05           # m
sim:
  stop_at_target: false          # run on: the robot must stop at the point by itself
