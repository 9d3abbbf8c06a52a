// Geometry helpers: distances, inside tests, simplicity, triangulation, footprint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "echorig/geometry.hpp"

using namespace echorig;

namespace {
Obstacle hexagon() { return Obstacle{}; }  // centre 0,0, r 0.5, 6 sides, rot 0
Obstacle poly(std::vector<Vec2> pts) {
  Obstacle o;
  o.type = ObstacleType::Polygon;
  o.points = std::move(pts);
  return o;
}
}  // namespace

TEST(CoreGeometry, RegularPolygonVerticesFollowTheScenarioConvention) {
  const auto v = regular_polygon_vertices({1.0, 2.0}, 0.5, 6, 0.0);
  ASSERT_EQ(v.size(), 6u);
  EXPECT_NEAR(v[0].x, 1.5, 1e-12);  // vertex 0 points east
  EXPECT_NEAR(v[0].y, 2.0, 1e-12);
  EXPECT_GT(polygon_signed_area(v), 0.0);  // counter-clockwise
  // Area of a regular hexagon: 3 sqrt(3)/2 r^2.
  EXPECT_NEAR(polygon_signed_area(v), 1.5 * std::sqrt(3.0) * 0.25, 1e-12);
  const auto t = regular_polygon_vertices({0.0, 0.0}, 1.0, 6, 30.0);
  // rotation 30: vertex at 270 deg points south.
  EXPECT_NEAR(t[4].x, 0.0, 1e-12);
  EXPECT_NEAR(t[4].y, -1.0, 1e-12);
}

TEST(CoreGeometry, DistanceToHexagonFlatSideAndInside) {
  const Obstacle h = hexagon();
  const double apothem = 0.5 * std::cos(kPi / 6.0);
  EXPECT_NEAR(distance_to_obstacle({0.0, -1.0}, h), 1.0 - apothem, 1e-12);
  EXPECT_NEAR(distance_to_obstacle({2.0, 0.0}, h), 1.5, 1e-12);  // to the east vertex
  EXPECT_EQ(distance_to_obstacle({0.1, 0.1}, h), 0.0);
  EXPECT_TRUE(point_inside_obstacle({0.1, 0.1}, h));
  EXPECT_FALSE(point_inside_obstacle({0.0, -apothem - 1e-9}, h));
  EXPECT_TRUE(point_inside_obstacle({0.0, -apothem + 1e-9}, h));
}

TEST(CoreGeometry, CircleIsExact) {
  Obstacle c;
  c.type = ObstacleType::Circle;
  c.center = {1.0, 1.0};
  c.radius = 0.25;
  EXPECT_NEAR(distance_to_obstacle({1.0, 2.0}, c), 0.75, 1e-12);
  EXPECT_NEAR(distance_to_obstacle({1.0 + 0.3 / std::sqrt(2.0), 1.0 + 0.3 / std::sqrt(2.0)}, c),
              0.05, 1e-12);
  EXPECT_EQ(distance_to_obstacle({1.1, 1.0}, c), 0.0);
  EXPECT_TRUE(point_inside_obstacle({1.2, 1.0}, c));
  EXPECT_FALSE(point_inside_obstacle({1.26, 1.0}, c));
  EXPECT_EQ(obstacle_outline(c, 16).size(), 16u);
}

TEST(CoreGeometry, WallHasNoInside) {
  Obstacle w;
  w.type = ObstacleType::Wall;
  w.points = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  EXPECT_FALSE(obstacle_is_closed(w));
  EXPECT_FALSE(point_inside_obstacle({0.9, 0.1}, w));
  EXPECT_NEAR(distance_to_obstacle({0.9, 0.1}, w), 0.1, 1e-12);
  EXPECT_NEAR(distance_to_obstacle({-0.3, 0.4}, w), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_obstacle({2.0, 0.5}, w), 1.0, 1e-12);
}

TEST(CoreGeometry, ConcavePolygonInsideAndDistance) {
  // L shape: the notch (1..2, 1..2) is outside.
  const Obstacle l = poly({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_TRUE(point_inside_obstacle({0.5, 1.5}, l));
  EXPECT_FALSE(point_inside_obstacle({1.5, 1.5}, l));
  EXPECT_NEAR(distance_to_obstacle({1.5, 1.5}, l), 0.5, 1e-12);
  EXPECT_NEAR(distance_to_obstacle({1.2, 1.3}, l), 0.2, 1e-12);
}

TEST(CoreGeometry, SimplicityChecks) {
  EXPECT_TRUE(polygon_is_simple({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_TRUE(polygon_is_simple({{0, 0}, {0, 1}, {1, 1}, {1, 0}}));  // clockwise is fine
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));  // bow tie
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {1, 0}}));                  // too few
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {1, 0}, {2, 0}}));          // zero area
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {1, 0}, {1, 0}, {0, 1}}));  // repeated vertex
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));  // edge folds back
  // Touching at a vertex (pinched "figure 8" through one point).
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {1, 1}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}));
  EXPECT_FALSE(polygon_is_simple({{0, 0}, {1, 0}, {std::nan(""), 1}}));
  EXPECT_TRUE(polygon_is_convex({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_FALSE(polygon_is_convex({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  EXPECT_FALSE(polyline_self_intersects({{0, 0}, {1, 0}, {1, 1}}));
  EXPECT_TRUE(polyline_self_intersects({{0, 0}, {2, 0}, {1, 1}, {1, -1}}));
  EXPECT_TRUE(polyline_self_intersects({{0, 0}, {1, 0}, {1, 0}}));
  // A closed polyline (first == last) is allowed.
  EXPECT_FALSE(polyline_self_intersects({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}));
}

TEST(CoreGeometry, TriangulationCoversTheArea) {
  const std::vector<Vec2> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  const auto tris = triangulate_polygon(l);
  ASSERT_EQ(tris.size(), 4u);
  double area = 0.0;
  for (const auto& t : tris) {
    const double a = polygon_signed_area({t[0], t[1], t[2]});
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
  // Clockwise star-ish concave shape with a collinear vertex.
  const std::vector<Vec2> cw = {{0, 0}, {0, 2}, {1, 1}, {2, 2}, {2, 0}, {1, 0}};
  double a2 = 0.0;
  for (const auto& t : triangulate_polygon(cw)) a2 += polygon_signed_area({t[0], t[1], t[2]});
  EXPECT_NEAR(a2, std::fabs(polygon_signed_area(cw)), 1e-12);
  EXPECT_TRUE(triangulate_polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}).empty());
}

TEST(CoreGeometry, FootprintAndRobotDistance) {
  RobotConfig r;  // 0.15 x 0.12
  const auto fp = robot_footprint(Pose2{0.0, 0.0, 90.0}, r);
  // Heading north: front-left corner is at (-w/2, +l/2).
  EXPECT_NEAR(fp[0].x, -0.06, 1e-12);
  EXPECT_NEAR(fp[0].y, 0.075, 1e-12);
  EXPECT_NEAR(fp[2].x, 0.06, 1e-12);
  EXPECT_NEAR(fp[2].y, -0.075, 1e-12);
  EXPECT_GT(polygon_signed_area({fp.begin(), fp.end()}), 0.0);
  // The paper start: (0, -1.3) facing north, hexagon's flat side at -apothem.
  const double apothem = 0.5 * std::cos(kPi / 6.0);
  EXPECT_NEAR(robot_distance_to_obstacle(0.0, -1.3, kPi / 2, r, Obstacle{}),
              1.3 - 0.075 - apothem, 1e-12);
  // Overlap -> 0; obstacle entirely inside the footprint -> 0.
  EXPECT_EQ(robot_distance_to_obstacle(0.0, -0.45, kPi / 2, r, Obstacle{}), 0.0);
  Obstacle small;
  small.type = ObstacleType::Circle;
  small.center = {0.0, 0.0};
  small.radius = 0.01;
  EXPECT_EQ(robot_distance_to_obstacle(0.0, 0.0, 0.3, r, small), 0.0);
  small.center = {0.2, 0.0};
  EXPECT_NEAR(robot_distance_to_obstacle(0.0, 0.0, 0.0, r, small), 0.2 - 0.075 - 0.01, 1e-12);
  // Axle offset moves the body backwards.
  r.axle_offset = 0.02;
  EXPECT_NEAR(robot_distance_to_obstacle(0.0, 0.0, 0.0, r, small), 0.2 - 0.055 - 0.01, 1e-12);
  // Arena walls count.
  Arena a;
  a.enabled = true;
  a.min = {-1.0, -1.0};
  a.max = {1.0, 1.0};
  RobotConfig r0;
  EXPECT_NEAR(robot_distance_to_obstacles(0.0, 0.5, kPi / 2, r0, {}, a), 0.425, 1e-12);
  EXPECT_EQ(robot_distance_to_obstacles(0.0, 0.5, kPi / 2, r0, {}, Arena{}), kFarDistance);
}

TEST(CoreGeometry, SegmentPrimitives) {
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 1}, {0, 1}, {1, 0}));
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {1, 0}, {2, 5}));  // touching end
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));  // collinear overlap
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));
  EXPECT_NEAR(distance_segment_segment({0, 0}, {1, 0}, {0, 1}, {1, 1}), 1.0, 1e-12);
  EXPECT_NEAR(distance_point_segment({0.5, 2.0}, {0, 0}, {1, 0}), 2.0, 1e-12);
  EXPECT_NEAR(wrap_pi(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(-0.5), -0.5, 1e-15);
}

namespace {
// The footprint distance by its definition: 0 when a vertex of one is
// inside the other, else the least distance over every pair of edges.
double reference_footprint_distance(const std::array<Vec2, 4>& fp, const Obstacle& o) {
  const std::vector<Vec2> f(fp.begin(), fp.end());
  if (o.type == ObstacleType::Circle) {
    if (point_in_polygon(o.center, f)) return 0.0;
    return std::max(0.0, distance_to_ring(o.center, f) - o.radius);
  }
  const std::vector<Vec2> b = obstacle_outline(o);
  const bool closed = o.type != ObstacleType::Wall;
  if (closed)
    for (const Vec2& p : f)
      if (point_in_polygon(p, b)) return 0.0;
  for (const Vec2& p : b)
    if (point_in_polygon(p, f)) return 0.0;
  double best = kFarDistance;
  const size_t eb = closed ? b.size() : b.size() - 1;
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = 0; j < eb; ++j)
      best = std::min(best, distance_segment_segment(f[i], f[(i + 1) % 4], b[j], b[(j + 1) % b.size()]));
  return best;
}
}  // namespace

// The prepared distance (bounding-circle culling, each end point tested
// once) gives bit for bit the definition's value, far, near, touching and
// overlapping, for polygons, walls and circles; the minimum over shapes
// equals the minimum of the definition.
TEST(CoreGeometry, FootprintDistanceEqualsTheDefinitionBitForBit) {
  uint64_t s = 12345;
  auto u = [&s] {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0);
  };
  const RobotConfig robot;
  int touching = 0, apart = 0;
  for (int n = 0; n < 4000; ++n) {
    std::vector<Obstacle> obs;
    std::vector<ObstacleShape> shapes;
    for (int k = 0; k < 3; ++k) {
      Obstacle o;
      const int kind = static_cast<int>(u() * 4.0);
      o.center = {u() * 2.0 - 1.0, u() * 2.0 - 1.0};
      o.radius = 0.05 + 0.5 * u();
      o.rotation_deg = 360.0 * u();
      if (kind == 1) o.type = ObstacleType::Circle;
      if (kind >= 2) {
        o.type = kind == 2 ? ObstacleType::Wall : ObstacleType::Polygon;
        o.points = regular_polygon_vertices(o.center, o.radius, 3 + static_cast<int>(u() * 5), 0.0);
        if (kind == 2) o.points.resize(2 + static_cast<size_t>(u() * 2.0));
      }
      obs.push_back(o);
      shapes.push_back(make_obstacle_shape(o));
    }
    const auto fp = robot_footprint(u() * 3.0 - 1.5, u() * 3.0 - 1.5, 2.0 * kPi * u(), robot);
    double ref_min = kFarDistance;
    for (size_t k = 0; k < obs.size(); ++k) {
      const double ref = reference_footprint_distance(fp, obs[k]);
      const double got = footprint_distance(fp, shapes[k]);
      ASSERT_EQ(std::memcmp(&ref, &got, sizeof ref), 0) << n << "/" << k << ": " << ref << " vs " << got;
      ref_min = std::min(ref_min, ref);
      (ref == 0.0 ? touching : apart) += 1;
    }
    const double got_min = footprint_distance_min(fp, shapes);
    ASSERT_EQ(std::memcmp(&ref_min, &got_min, sizeof ref_min), 0) << n;
  }
  EXPECT_GT(touching, 500);
  EXPECT_GT(apart, 2000);
}
