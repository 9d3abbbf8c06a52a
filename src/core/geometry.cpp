// Pure 2-D geometry helpers; see include/echorig/geometry.hpp.
#include "echorig/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace echorig {

namespace {
using geometry_detail::on_box;
using geometry_detail::orient;
bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
bool same(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

std::vector<Vec2> ccw(const std::vector<Vec2>& ring) {
  std::vector<Vec2> r = ring;
  if (polygon_signed_area(r) < 0.0) std::reverse(r.begin(), r.end());
  return r;
}

// Inclusive point-in-triangle for a CCW triangle.
bool in_triangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  return cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 &&
         cross(a - c, p - c) >= 0.0;
}

template <typename Ring>
double ring_pair_distance(const Ring& a, const std::vector<Vec2>& b, bool b_closed) {
  double best = kFarDistance;
  const size_t na = a.size();
  const size_t nb = b.size();
  if (nb == 1) return distance_to_ring(b[0], std::vector<Vec2>(a.begin(), a.end()));
  const size_t eb = b_closed ? nb : (nb == 0 ? 0 : nb - 1);
  for (size_t i = 0; i < na; ++i) {
    const Vec2 p0 = a[i];
    const Vec2 p1 = a[(i + 1) % na];
    for (size_t j = 0; j < eb; ++j) {
      best = std::min(best, distance_segment_segment(p0, p1, b[j], b[(j + 1) % nb]));
      if (best == 0.0) return 0.0;
    }
  }
  return best;
}
}  // namespace


namespace {
double dist2_point_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const Vec2 ap = p - a;
  const double len2 = dot(ab, ab);
  if (len2 <= 0.0) return dot(ap, ap);
  const double t = std::clamp(dot(ap, ab) / len2, 0.0, 1.0);
  const Vec2 d = ap - t * ab;
  return dot(d, d);
}
// p lies exactly on the closed segment [a, b].
bool on_segment(Vec2 p, Vec2 a, Vec2 b) { return orient(a, b, p) == 0 && on_box(a, b, p); }
}  // namespace

double distance_point_segment(Vec2 p, Vec2 a, Vec2 b) {
  return std::sqrt(dist2_point_segment(p, a, b));
}

double distance_segment_segment(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::sqrt(std::min(std::min(dist2_point_segment(a, c, d), dist2_point_segment(b, c, d)),
                            std::min(dist2_point_segment(c, a, b), dist2_point_segment(d, a, b))));
}

double polygon_signed_area(const std::vector<Vec2>& ring) {
  const size_t n = ring.size();
  if (n < 3) return 0.0;
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * s;
}

bool polygon_is_simple(const std::vector<Vec2>& ring) {
  const size_t n = ring.size();
  if (n < 3) return false;
  for (const Vec2& p : ring)
    if (!finite(p)) return false;
  for (size_t i = 0; i < n; ++i)
    if (same(ring[i], ring[(i + 1) % n])) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % n];
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 c = ring[j], d = ring[(j + 1) % n];
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) {
        // The edges share one vertex s; they must not fold back onto each
        // other (collinear and pointing the same way from s).
        const bool next = (j == i + 1);
        const Vec2 u = next ? a - b : b - a;  // edge i seen from s
        const Vec2 w = next ? d - c : c - d;  // edge j seen from s
        if (cross(u, w) == 0.0 && dot(u, w) > 0.0) return false;
        continue;
      }
      if (segments_intersect(a, b, c, d)) return false;
    }
  }
  return std::fabs(polygon_signed_area(ring)) > 1e-12;
}

bool polygon_is_convex(const std::vector<Vec2>& ring) {
  const size_t n = ring.size();
  if (n < 3) return false;
  int sign = 0;
  for (size_t i = 0; i < n; ++i) {
    const int o = orient(ring[i], ring[(i + 1) % n], ring[(i + 2) % n]);
    if (o == 0) continue;
    if (sign == 0) sign = o;
    else if (o != sign) return false;
  }
  return sign != 0;
}

namespace {
template <typename Ring>
bool point_in_ring(Vec2 p, const Ring& ring) {
  const size_t n = ring.size();
  if (n < 3) return false;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if (on_segment(p, a, b)) return true;
    if ((a.y > p.y) != (b.y > p.y)) {
      const double xint = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < xint) inside = !inside;
    }
  }
  return inside;
}

template <typename Ring>
double ring_distance(Vec2 p, const Ring& ring) {
  const size_t n = ring.size();
  if (n == 0) return kFarDistance;
  if (n == 1) return norm(p - ring[0]);
  double best = kFarDistance * kFarDistance;
  for (size_t i = 0; i < n; ++i)
    best = std::min(best, dist2_point_segment(p, ring[i], ring[(i + 1) % n]));
  return std::sqrt(best);
}
}  // namespace

bool point_in_polygon(Vec2 p, const std::vector<Vec2>& ring) { return point_in_ring(p, ring); }

double distance_to_ring(Vec2 p, const std::vector<Vec2>& ring) { return ring_distance(p, ring); }

double distance_to_polyline(Vec2 p, const std::vector<Vec2>& line) {
  const size_t n = line.size();
  if (n == 0) return kFarDistance;
  if (n == 1) return norm(p - line[0]);
  double best = kFarDistance * kFarDistance;
  for (size_t i = 0; i + 1 < n; ++i)
    best = std::min(best, dist2_point_segment(p, line[i], line[i + 1]));
  return std::sqrt(best);
}

bool polyline_self_intersects(const std::vector<Vec2>& line) {
  const size_t n = line.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    if (same(line[i], line[i + 1])) return true;
    for (size_t j = i + 1; j + 1 < n; ++j) {
      const Vec2 a = line[i], b = line[i + 1], c = line[j], d = line[j + 1];
      if (j == i + 1) {
        // Adjacent: only the shared vertex b == c may be common.
        if (cross(a - b, d - c) == 0.0 && dot(a - b, d - c) > 0.0) return true;
        continue;
      }
      // A closed polyline (last point == first) shares that one point.
      if (i == 0 && j + 2 == n && same(line[0], line[n - 1])) {
        if (cross(b - a, c - d) == 0.0 && dot(b - a, c - d) > 0.0) return true;
        continue;
      }
      if (segments_intersect(a, b, c, d)) return true;
    }
  }
  return false;
}

std::vector<std::array<Vec2, 3>> triangulate_polygon(const std::vector<Vec2>& ring) {
  std::vector<std::array<Vec2, 3>> out;
  if (!polygon_is_simple(ring)) return out;
  std::vector<Vec2> v = ccw(ring);
  const double area = std::fabs(polygon_signed_area(v));
  const double eps = 1e-12 * std::max(1.0, area);
  while (v.size() > 3) {
    const size_t n = v.size();
    bool clipped = false;
    for (size_t i = 0; i < n; ++i) {
      const Vec2 a = v[(i + n - 1) % n], b = v[i], c = v[(i + 1) % n];
      const double cr = cross(b - a, c - b);
      if (cr == 0.0) {  // collinear vertex: drop it, the outline is unchanged
        v.erase(v.begin() + static_cast<long>(i));
        clipped = true;
        break;
      }
      if (cr < 0.0) continue;  // reflex
      bool empty = true;
      for (size_t k = 0; k < n && empty; ++k) {
        const Vec2 p = v[k];
        if (same(p, a) || same(p, b) || same(p, c)) continue;
        if (in_triangle(p, a, b, c)) empty = false;
      }
      if (!empty) continue;
      if (0.5 * cr > eps) out.push_back({a, b, c});
      v.erase(v.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) return {};  // numerically stuck: report failure
  }
  if (v.size() == 3 && 0.5 * cross(v[1] - v[0], v[2] - v[1]) > eps)
    out.push_back({v[0], v[1], v[2]});
  return out;
}

std::vector<Vec2> regular_polygon_vertices(Vec2 center, double radius, int sides,
                                           double rotation_deg) {
  std::vector<Vec2> out;
  if (sides < 3) return out;
  out.reserve(static_cast<size_t>(sides));
  for (int i = 0; i < sides; ++i) {
    const double a = deg2rad(rotation_deg + 360.0 * i / sides);
    out.push_back({center.x + radius * std::cos(a), center.y + radius * std::sin(a)});
  }
  return out;
}

bool obstacle_is_closed(const Obstacle& o) { return o.type != ObstacleType::Wall; }

std::vector<Vec2> obstacle_outline(const Obstacle& o, int circle_segments) {
  switch (o.type) {
    case ObstacleType::RegularPolygon:
      return regular_polygon_vertices(o.center, o.radius, o.sides, o.rotation_deg);
    case ObstacleType::Circle:
      return regular_polygon_vertices(o.center, o.radius, std::max(3, circle_segments), 0.0);
    case ObstacleType::Polygon:
    case ObstacleType::Wall:
      return o.points;
  }
  return {};
}

bool point_inside_obstacle(Vec2 p, const Obstacle& o) {
  switch (o.type) {
    case ObstacleType::Circle:
      return norm(p - o.center) <= o.radius;
    case ObstacleType::Wall:
      return false;
    default:
      return point_in_polygon(p, obstacle_outline(o));
  }
}

double distance_to_obstacle(Vec2 p, const Obstacle& o) {
  switch (o.type) {
    case ObstacleType::Circle:
      return std::max(0.0, norm(p - o.center) - o.radius);
    case ObstacleType::Wall:
      return distance_to_polyline(p, o.points);
    default: {
      const std::vector<Vec2> ring = obstacle_outline(o);
      if (point_in_polygon(p, ring)) return 0.0;
      return distance_to_ring(p, ring);
    }
  }
}

Obstacle arena_as_wall(const Arena& arena) {
  Obstacle w;
  w.type = ObstacleType::Wall;
  w.points = {{arena.min.x, arena.min.y},
              {arena.max.x, arena.min.y},
              {arena.max.x, arena.max.y},
              {arena.min.x, arena.max.y},
              {arena.min.x, arena.min.y}};
  return w;
}

Vec2 robot_body_center(double x, double y, double theta_rad, const RobotConfig& robot) {
  return {x - robot.axle_offset * std::cos(theta_rad),
          y - robot.axle_offset * std::sin(theta_rad)};
}

std::array<Vec2, 4> robot_footprint(double x, double y, double theta_rad,
                                    const RobotConfig& robot) {
  const Vec2 c = robot_body_center(x, y, theta_rad, robot);
  const double cs = std::cos(theta_rad), sn = std::sin(theta_rad);
  const double hl = 0.5 * robot.length, hw = 0.5 * robot.width;
  auto at = [&](double fx, double fy) {
    return Vec2{c.x + cs * fx - sn * fy, c.y + sn * fx + cs * fy};
  };
  return {at(hl, hw), at(-hl, hw), at(-hl, -hw), at(hl, -hw)};
}

std::array<Vec2, 4> robot_footprint(const Pose2& pose, const RobotConfig& robot) {
  return robot_footprint(pose.x, pose.y, deg2rad(pose.heading_deg), robot);
}

namespace {
// Smallest circle about the points' mean holding them all.
template <typename Pts>
void bound(const Pts& pts, Vec2& c, double& r) {
  c = {0.0, 0.0};
  r = 0.0;
  if (pts.size() == 0) return;
  for (const Vec2& p : pts) c = c + p;
  c = (1.0 / static_cast<double>(pts.size())) * c;
  for (const Vec2& p : pts) r = std::max(r, norm(p - c));
}

// Gap between the bounding circles; well above rounding, a positive gap
// means no contact test (point inside, segments crossing) can succeed.
constexpr double kApartMargin = 1e-9;  // m
double bound_gap(Vec2 c1, double r1, const ObstacleShape& sh) {
  if (!(sh.bound_radius >= 0.0)) return -kFarDistance;
  return norm(sh.bound_center - c1) - r1 - sh.bound_radius;
}

// Boxes of [a, b] and [c, d] are apart by more than the margin.
bool boxes_apart(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return std::max(a.x, b.x) + kApartMargin < std::min(c.x, d.x) ||
         std::max(c.x, d.x) + kApartMargin < std::min(a.x, b.x) ||
         std::max(a.y, b.y) + kApartMargin < std::min(c.y, d.y) ||
         std::max(c.y, d.y) + kApartMargin < std::min(a.y, b.y);
}

// ring_pair_distance of the footprint and an outline with at least two
// points: 0 if an edge pair intersects, else the square root of the least
// squared end point to edge distance (sqrt is monotone, so this is the
// minimum of the per-pair distances), each end point tested once.
double footprint_pair_distance(const std::array<Vec2, 4>& a, const std::vector<Vec2>& b,
                               bool b_closed, bool apart) {
  const size_t na = a.size(), nb = b.size();
  const size_t eb = b_closed ? nb : nb - 1;
  if (!apart) {
    for (size_t i = 0; i < na; ++i)
      for (size_t j = 0; j < eb; ++j) {
        const Vec2 p0 = a[i], p1 = a[(i + 1) % na], q0 = b[j], q1 = b[(j + 1) % nb];
        if (!boxes_apart(p0, p1, q0, q1) && segments_intersect(p0, p1, q0, q1)) return 0.0;
      }
  }
  double best2 = kFarDistance * kFarDistance;
  for (size_t i = 0; i < na; ++i)
    for (size_t j = 0; j < eb; ++j) best2 = std::min(best2, dist2_point_segment(a[i], b[j], b[(j + 1) % nb]));
  for (size_t j = 0; j < nb; ++j)
    for (size_t i = 0; i < na; ++i) best2 = std::min(best2, dist2_point_segment(b[j], a[i], a[(i + 1) % na]));
  return std::sqrt(best2);
}

double footprint_distance_gap(const std::array<Vec2, 4>& fp, const ObstacleShape& sh, double gap) {
  const bool apart = gap > kApartMargin;
  switch (sh.type) {
    case ObstacleType::Circle: {
      if (!apart && point_in_ring(sh.center, fp)) return 0.0;
      return std::max(0.0, ring_distance(sh.center, fp) - sh.radius);
    }
    case ObstacleType::Wall: {
      for (size_t k = 0; !apart && k < sh.points.size(); ++k)
        if (point_in_ring(sh.points[k], fp)) return 0.0;
      if (sh.points.size() < 2) return ring_pair_distance(fp, sh.points, false);
      return std::min(kFarDistance, footprint_pair_distance(fp, sh.points, false, apart));
    }
    default: {
      for (size_t k = 0; !apart && k < fp.size(); ++k)
        if (point_in_ring(fp[k], sh.points)) return 0.0;
      for (size_t k = 0; !apart && k < sh.points.size(); ++k)
        if (point_in_ring(sh.points[k], fp)) return 0.0;
      if (sh.points.size() < 2) return ring_pair_distance(fp, sh.points, true);
      return std::min(kFarDistance, footprint_pair_distance(fp, sh.points, true, apart));
    }
  }
}
}  // namespace

ObstacleShape make_obstacle_shape(const Obstacle& o) {
  ObstacleShape sh;
  sh.type = o.type;
  sh.center = o.center;
  sh.radius = o.radius;
  if (o.type != ObstacleType::Circle) {
    sh.points = obstacle_outline(o);
    bound(sh.points, sh.bound_center, sh.bound_radius);
  } else {
    sh.bound_center = o.center;
    sh.bound_radius = std::fabs(o.radius);
  }
  if ((o.type != ObstacleType::Circle && sh.points.empty()) || !std::isfinite(sh.bound_center.x) ||
      !std::isfinite(sh.bound_center.y) ||
      !std::isfinite(sh.bound_radius))
    sh.bound_radius = -1.0;  // no bound: always tested in full
  return sh;
}

double footprint_distance(const std::array<Vec2, 4>& fp, const ObstacleShape& sh) {
  Vec2 c;
  double r = 0.0;
  bound(fp, c, r);
  return footprint_distance_gap(fp, sh, bound_gap(c, r, sh));
}

double footprint_distance_min(const std::array<Vec2, 4>& fp, const std::vector<ObstacleShape>& shapes) {
  Vec2 c;
  double r = 0.0;
  bound(fp, c, r);
  double best = kFarDistance;
  for (const ObstacleShape& sh : shapes) {
    const double gap = bound_gap(c, r, sh);
    if (gap > best + kApartMargin) continue;  // farther than the nearest so far
    best = std::min(best, footprint_distance_gap(fp, sh, gap));
  }
  return best;
}

double footprint_distance_to_obstacle(const std::array<Vec2, 4>& fp, const Obstacle& o) {
  return footprint_distance(fp, make_obstacle_shape(o));
}

double robot_distance_to_obstacle(double x, double y, double theta_rad,
                                  const RobotConfig& robot, const Obstacle& o) {
  return footprint_distance_to_obstacle(robot_footprint(x, y, theta_rad, robot), o);
}

double robot_distance_to_obstacles(double x, double y, double theta_rad,
                                   const RobotConfig& robot,
                                   const std::vector<Obstacle>& obstacles,
                                   const Arena& arena) {
  const std::array<Vec2, 4> fp = robot_footprint(x, y, theta_rad, robot);
  double best = kFarDistance;
  for (const Obstacle& o : obstacles) best = std::min(best, footprint_distance_to_obstacle(fp, o));
  if (arena.enabled) best = std::min(best, footprint_distance_to_obstacle(fp, arena_as_wall(arena)));
  return best;
}

double wrap_pi(double a) {
  double r = std::remainder(a, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

}  // namespace echorig
