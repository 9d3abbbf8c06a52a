# The cases of convex-family-area.yaml (the same layouts and seeds) heard with the echo
# sonar model (sensors.sonar.model: echo, docs/sonar.md).
# The cases of convex-family.yaml with the paper's area goal
# (controller.goal: area, the default; target area radius 0.4 m).
# 1,000 generated layouts: 1-3 convex obstacles (random convex polygons and
# circles, 0.2-0.7 m radius, random rotation) between a random start and
# target, half of them inside a room (walls 0.4-1.0 m beyond everything),
# each with its own noise seed. The target heading is the start's bearing to
# the target. Cases 0-499: open floor; 500-999: in a room.
#   echorig sweep scenarios/sweeps/convex-family-area-echo.yaml --jobs 2
name: convex-family-area-echo
base: builtin
seed: 2026
seeds: {first: 1, count: 500}
set:
  sim.duration: 300
  sensors.sonar.model: echo
  controller.goal: area
families:
  - name: open
    generate:
      obstacles: [1, 3]          # count, uniform
      shapes: [polygon, circle]  # each obstacle one of these, 50/50
      radius: [0.2, 0.7]         # m: circle radius / polygon circumradius
      vertices: [3, 8]           # polygon vertex count
      aspect: [0.6, 1.0]         # polygon squash before its random rotation
      distance: [2.5, 4.0]       # m, start to target centre
      lateral: 0.6               # m, sideways offset of the 2nd and 3rd obstacle
      clearance: 0.3             # m, start / target area to any obstacle
      gap: 0.4                   # m, between obstacles
  - name: room
    generate:
      obstacles: [1, 3]
      shapes: [polygon, circle]
      radius: [0.2, 0.7]
      vertices: [3, 8]
      aspect: [0.6, 1.0]
      distance: [2.5, 4.0]
      lateral: 0.6
      clearance: 0.3
      gap: 0.4
      room: {margin: [0.4, 1.0]} # m, walls beyond everything else
