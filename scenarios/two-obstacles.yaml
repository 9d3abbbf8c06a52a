# Two obstacles one after another on the way north: a square (circumradius
# 0.4 m, axis-aligned faces) and 1.1 m beyond it a hexagon (circumradius
# 0.4 m, a flat side toward the start), both on the start-target line. The
# robot goes round the first, drives on toward the target and meets the
# second.
name: two-obstacles
start:
  x: 0.0
  y: -1.5
  heading_deg: 90.0
target:
  x: 0.0
  y: 2.6
  radius: 0.4
obstacles:
  - type: regular_polygon
    center: [0.0, -0.3]          # m
    radius: 0.4                  # m
    sides: 4
    rotation_deg: 45.0           # deg: faces axis-aligned (south face at y = -0.583)
  - type: regular_polygon
    center: [0.0, 1.1]           # m
    radius: 0.4                  # m
    sides: 6
    rotation_deg: 0.0            # deg: a flat side faces south (y = 0.754)
