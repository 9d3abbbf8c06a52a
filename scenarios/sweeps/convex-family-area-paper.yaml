# The cases of convex-family-area.yaml (the same layouts and seeds) with the
# paper's own rule: every controller parameter beyond the paper at the value
# that gives the paper's behaviour back (docs/paper-reproduction.md, "Beyond
# the paper"): no range gate, no Step 2 fallback, no front guard, no scan, no blind
# arc, the safe stop when Step 3 loses the wall, Step 2 always on its arc, no bound
# on the hits. What those parameters buy on the family.
#   echorig sweep scenarios/sweeps/convex-family-area-paper.yaml --jobs 2
name: convex-family-area-paper
base: builtin
seed: 2026
seeds: {first: 1, count: 500}
set:
  sim.duration: 300
  controller.goal: area
  controller.gate_margin: -1
  controller.align_fallback_deg: 0
  controller.front_guard: 0
  controller.blind_v2: 0
  controller.max_hits: 0
  controller.scan_deg: 0
  controller.blind_arc: 0
  controller.lost_leave: false
  controller.loop_leave: false
  controller.guard_turn_deg: 0
  controller.side_guard: 0
  controller.leave_spin: false
  controller.align_spin: 0
  controller.back_off: 0
  controller.side_spin: 0
  controller.scan_side: 0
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
