# A regular octagon (circumradius 0.5 m, a flat side toward the start) inside
# a room: the paper's start and target, boundary walls 1.4 m from the
# octagon's faces east and west, 1.84 m south and 1.94 m north of them.
name: room-octagon
obstacles:
  - type: regular_polygon
    center: [0.0, 0.0]           # m
    radius: 0.5                  # m, circumradius (faces 0.462 m from the centre)
    sides: 8
    rotation_deg: 22.5           # deg: a flat side faces south
arena:
  min: [-1.862, -2.3]            # m
  max: [1.862, 2.4]              # m
