# A column inside a room: the circle of circle.yaml (radius 0.4 m) with the
# paper's start and target, and boundary walls 1.4 m from the circle east and
# west, 1.9 m south and north of it.
name: room-circle
obstacles:
  - type: circle
    center: [0.0, 0.0]           # m
    radius: 0.4                  # m
arena:
  min: [-1.8, -2.3]              # m
  max: [1.8, 2.3]                # m
