# The cases of convex-family-area.yaml (the same layouts and seeds, the
# target heading the start's bearing to the target, target area radius
# 0.4 m) with controller.goal: line -- the area goal with the encoders' pose
# estimate, leaving the obstacle where the line from the hit point along
# the target heading is met again farther on (the paper's Fig. 8) instead
# of at the paper's leave heading.
#   echorig sweep scenarios/sweeps/convex-family-line.yaml --jobs 2
name: convex-family-line
base: builtin
seed: 2026
seeds: {first: 1, count: 500}
set:
  sim.duration: 300
  controller.goal: line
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
