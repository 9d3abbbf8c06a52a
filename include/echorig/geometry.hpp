// echorig geometry: pure 2-D helpers on plain values (no Box2D, no state).
//
// Used by the World (footprint, obstacle distance, triangulation) and by the
// scenario loader for validation (simple polygons, start/target clearance).
// Units: metres and radians unless a name ends in _deg. World frame: x east,
// y north. Every function is pure and thread-safe; nothing here allocates
// beyond the returned containers.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "echorig/scenario.hpp"

namespace echorig {

// ---------------------------------------------------------------- primitives
inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

// Distance (m) from p to the closed segment [a, b] (a == b allowed).
double distance_point_segment(Vec2 p, Vec2 a, Vec2 b);
namespace geometry_detail {
// Sign of the orientation of (a, b, c): +1 CCW, -1 CW, 0 collinear.
inline int orient(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  return (v > 0.0) - (v < 0.0);
}
// c lies in the bounding box of [a, b] (used only when collinear).
inline bool on_box(Vec2 a, Vec2 b, Vec2 c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}
}  // namespace geometry_detail
// True if the closed segments [a, b] and [c, d] share at least one point
// (touching and collinear overlap count). Inline: the echo model's
// visibility test calls it for every surface on every path.
inline bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  using geometry_detail::on_box;
  using geometry_detail::orient;
  const int o1 = orient(a, b, c), o2 = orient(a, b, d);
  const int o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
  if (o1 == 0 && on_box(a, b, c)) return true;
  if (o2 == 0 && on_box(a, b, d)) return true;
  if (o3 == 0 && on_box(c, d, a)) return true;
  if (o4 == 0 && on_box(c, d, b)) return true;
  return o1 * o2 < 0 && o3 * o4 < 0;
}
// Shortest distance (m) between two closed segments; 0 if they intersect.
double distance_segment_segment(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// ---------------------------------------------------------------- polygons
// A polygon is a closed ring of vertices (last connects to first; do not
// repeat the first vertex). Either winding.

// Signed area (m^2): positive for counter-clockwise rings.
double polygon_signed_area(const std::vector<Vec2>& ring);
// Simple = >= 3 vertices, finite, no zero-length edge, no two non-adjacent
// edges touching, adjacent edges meeting only at their shared vertex, and a
// non-zero area (tolerance: area > 1e-12 m^2).
bool polygon_is_simple(const std::vector<Vec2>& ring);
// Convex (strictly or with collinear vertices); assumes a simple ring.
bool polygon_is_convex(const std::vector<Vec2>& ring);
// Even-odd point-in-polygon test; points on the boundary count as inside.
bool point_in_polygon(Vec2 p, const std::vector<Vec2>& ring);
// Distance (m) from p to the ring's boundary (ignores inside/outside).
double distance_to_ring(Vec2 p, const std::vector<Vec2>& ring);
// Distance (m) from p to an open polyline (>= 1 point).
double distance_to_polyline(Vec2 p, const std::vector<Vec2>& line);
// True if two non-adjacent segments of an open polyline touch or cross, or a
// segment has zero length.
bool polyline_self_intersects(const std::vector<Vec2>& line);
// Ear-clipping triangulation of a simple ring (either winding). Returns
// counter-clockwise triangles covering the polygon; degenerate (collinear)
// ears are dropped. Empty if the ring is not simple.
std::vector<std::array<Vec2, 3>> triangulate_polygon(const std::vector<Vec2>& ring);

// ---------------------------------------------------------------- obstacles
// Vertices of a regular polygon, counter-clockwise: vertex i at angle
// rotation_deg + i*360/sides from +x, at distance `radius` from `center`.
std::vector<Vec2> regular_polygon_vertices(Vec2 center, double radius, int sides,
                                           double rotation_deg);

// True for RegularPolygon, Polygon and Circle (they have an inside); false
// for Wall (a zero-thickness polyline).
bool obstacle_is_closed(const Obstacle& o);

// The obstacle's outline as points (m): RegularPolygon -> its vertices (CCW);
// Polygon -> its points as given; Wall -> its polyline points (open);
// Circle -> `circle_segments` points on the circle (for drawing only; the
// distance/inside functions treat circles exactly).
std::vector<Vec2> obstacle_outline(const Obstacle& o, int circle_segments = 32);

// Distance (m) from p to the obstacle: 0 inside (or on) a closed obstacle;
// distance to the polyline for a wall.
double distance_to_obstacle(Vec2 p, const Obstacle& o);
// True if p is inside or on a closed obstacle; always false for walls.
bool point_inside_obstacle(Vec2 p, const Obstacle& o);

// The arena boundary as a closed Wall obstacle (5 points, first repeated).
Obstacle arena_as_wall(const Arena& arena);

// ---------------------------------------------------------------- the robot
// Body centre (m) for a robot pose: the pose is the axle centre Q_r and the
// axle is `robot.axle_offset` ahead of the body centre.
Vec2 robot_body_center(double x, double y, double theta_rad, const RobotConfig& robot);
// The four corners (m) of the l x w body rectangle, counter-clockwise,
// starting front-left: front-left, rear-left, rear-right, front-right.
std::array<Vec2, 4> robot_footprint(double x, double y, double theta_rad,
                                    const RobotConfig& robot);
std::array<Vec2, 4> robot_footprint(const Pose2& pose, const RobotConfig& robot);

// Shortest distance (m) between a convex quadrilateral footprint and an
// obstacle; 0 if they touch or overlap (including the footprint entirely
// inside a closed obstacle or the obstacle entirely inside the footprint).
double footprint_distance_to_obstacle(const std::array<Vec2, 4>& footprint,
                                      const Obstacle& o);
// An obstacle prepared for repeated distance queries (outline computed
// once). Value type; holds its own copy of the points.
struct ObstacleShape {
  ObstacleType type = ObstacleType::Polygon;
  std::vector<Vec2> points;  // outline (closed ring, or the wall polyline)
  Vec2 center;               // circles
  double radius = 0.0;       // circles, m
  Vec2 bound_center;         // a circle holding the whole obstacle
  double bound_radius = -1.0;  // m; < 0: none
};
ObstacleShape make_obstacle_shape(const Obstacle& o);
double footprint_distance(const std::array<Vec2, 4>& footprint, const ObstacleShape& shape);
// The least footprint_distance over `shapes` (kFarDistance for none): the
// same value, with shapes whose bounding circle is farther than the nearest
// so far skipped.
double footprint_distance_min(const std::array<Vec2, 4>& footprint,
                              const std::vector<ObstacleShape>& shapes);

// Same for the robot at a pose.
double robot_distance_to_obstacle(double x, double y, double theta_rad,
                                  const RobotConfig& robot, const Obstacle& o);
// Minimum over all obstacles and the arena walls (if enabled); returns
// kFarDistance when there is nothing.
constexpr double kFarDistance = 1.0e9;  // m
double robot_distance_to_obstacles(double x, double y, double theta_rad,
                                   const RobotConfig& robot,
                                   const std::vector<Obstacle>& obstacles,
                                   const Arena& arena);

// Degrees <-> radians.
constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double d) { return d * kPi / 180.0; }
constexpr double rad2deg(double r) { return r * 180.0 / kPi; }
// Wraps an angle to (-pi, pi].
double wrap_pi(double a);

}  // namespace echorig
