# The v2_limit window on the generated family: the layouts of
# convex-family-area.yaml (area goal, 100 seeds per family instead of 500)
# over Step 3's |v2| saturation. Each grid value has its own layouts (the
# case index differs), so compare rates, not cases.
#   echorig sweep scenarios/sweeps/convex-family-v2.yaml --jobs 2
#   convex-family-v2-echo.yaml: the same with sensors.sonar.model: echo
name: convex-family-v2
base: builtin
seed: 2026
seeds: {first: 1, count: 100}
set:
  sim.duration: 300
  controller.goal: area
grid:
  controller.v2_limit: [0.18, 0.22, 0.25, 0.28, 0.32, 0.35]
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
