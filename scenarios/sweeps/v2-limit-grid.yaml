# The v2 saturation table of docs/paper-reproduction.md: Step 3's |v2| limit
# over the seven closed-loop scenarios (e_k in cm, control period 0.1 s,
# seed 1), judged by the strict criterion: target reached, no collision,
# mean Step-3 wall distance within 2 cm of d, minimum >= 4 cm, leave point
# on the far side (y > 0).
#   echorig sweep scenarios/sweeps/v2-limit-grid.yaml
#   v2-limit-grid-echo.yaml: the same with sensors.sonar.model: echo
name: v2-limit-grid
seeds: [1]
families:
  - {name: paper, base: ../paper-hexagon.yaml}
  - {name: rot30, base: ../hexagon-rot30.yaml}
  - {name: left, base: ../hexagon-left.yaml}
  - {name: square, base: ../square.yaml}
  - {name: circle, base: ../circle.yaml}
  - {name: offset, base: ../offset-start.yaml}
  - {name: rectangle, base: ../rectangle-long.yaml}
grid:
  controller.v2_limit: [0.15, 0.18, 0.20, 0.22, 0.25, 0.28, 0.30, 0.32, 0.35, 0.50, 1.0]
criteria:
  wall_mean_within: 0.02
  wall_min_at_least: 0.04
  leave_y_above: 0.0
