# Test spec for the report page: small.yaml's cases, plus the paper hexagon
# with too little time to get there, so the failing-runs gallery is never
# empty whatever the controller manages.
name: report
seed: 5
seeds: {first: 1, count: 4}
set:
  sim.duration: 100
grid:
  controller.v2_limit: [0.25, 0.5]
families:
  - name: paper
  - name: gen
    generate: {obstacles: [1, 2], radius: [0.2, 0.5], distance: [2.5, 3.0]}
  - name: out-of-time
    set: {sim.duration: 20}
