# The scenes of the integration tests (tests/run/test_run_scenes.cpp) and the
# seven paper scenarios plus paper-ts2, over seeds 1-8, with both sonar
# models, judged by the strict criterion of the paper's experiment: target
# reached, no collision, mean Step-3 wall distance within 2 cm of d, minimum
# >= 4 cm. The tables of docs/paper-reproduction.md ("Scenes beyond the
# paper") and docs/sonar.md ("Why rays stays the default").
#   echorig sweep scenarios/sweeps/scenes.yaml --jobs 2
name: scenes
seeds: {first: 1, count: 8}
families:
  - {name: room-hexagon, base: ../room-hexagon.yaml}
  - {name: room-circle, base: ../room-circle.yaml}
  - {name: room-octagon, base: ../room-octagon.yaml}
  - {name: two-obstacles, base: ../two-obstacles.yaml}
  - {name: target-east, base: ../target-east.yaml}
  - {name: box-point, base: ../box-point.yaml}
  - {name: paper, base: ../paper-hexagon.yaml}
  - {name: rot30, base: ../hexagon-rot30.yaml}
  - {name: left, base: ../hexagon-left.yaml}
  - {name: square, base: ../square.yaml}
  - {name: circle, base: ../circle.yaml}
  - {name: offset, base: ../offset-start.yaml}
  - {name: rectangle, base: ../rectangle-long.yaml}
  - {name: ts2, base: ../paper-ts2.yaml}
grid:
  sensors.sonar.model: [rays, echo]
criteria:
  wall_mean_within: 0.02
  wall_min_at_least: 0.04
