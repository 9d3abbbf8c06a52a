// The Box2D world; see include/echorig/world.hpp.
//
// Scaling: Box2D works in its own length unit; 1 unit = 0.1 m (kUnitsPerMeter
// = 10), so the 0.15 m robot is 1.5 units, well inside Box2D's "0.1 to 10
// units" guidance, and its 0.005-unit slop is 0.5 mm. Time and angles are not
// scaled. Nothing outside this file sees Box2D units. b2_maxTranslation (2
// units = 0.2 m per step, 40 m/s at 5 ms) is far above any servo speed.
//
// Robot: one dynamic body whose origin is the axle centre Q_r (the pose), a
// box fixture l x w centred axle_offset behind it. Each step sets its
// velocity from the servo speeds by Eqs. (1)-(3) (no lateral slip) and Box2D
// resolves contacts (continuous collision against static bodies).
// Free flight: while the robot is provably >= 1 cm clear of every obstacle
// (clearance minus the worst-case travel since it was computed), the step
// integrates the body exactly as an unconstrained Box2D step would
// (c += h v, a += h w) and skips b2World::Step; Box2D steps whenever the
// robot is near or touching something. Deterministic either way.
//
// Events: Collision when the robot begins touching an obstacle (one per
// obstacle and contact episode, however many Box2D fixtures/triangles the
// obstacle has; the arena counts as one obstacle), CollisionEnd when it no
// longer touches it, TargetReached once when the axle centre enters the
// target circle. Event tick = tick() while the step ran (the tick being
// advanced from); utime = sim time after the step.
//
// Sensors: sonar ping k at k * ping_interval fires group k % groups (ping 0
// at t = 0, in the constructor); readings are held until the sensor's next
// ping. Compass samples at t = 0 and every 1/rate_hz, held in between.
#include "echorig/world.hpp"

#include <box2d/box2d.h>

#include "box2d_ray.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "echorig/compass.hpp"
#include "echorig/encoders.hpp"
#include "echorig/geometry.hpp"
#include "echorig/kinematics.hpp"
#include "echorig/rng.hpp"
#include "echorig/servo.hpp"
#include "echorig/sonar.hpp"
#include "echorig/sonar_echo.hpp"

namespace echorig {

namespace {

constexpr double kUnitsPerMeter = 10.0;
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
// Obstacle tags: 0 = robot, i + 1 = obstacle i, obstacles.size() + 1 = the
// arena. A fixture's user data is 0 for the robot and k + 1 for the k-th
// static fixture (World::Impl::statics, which holds its tag).
constexpr uintptr_t kRobotTag = 0;
constexpr uintptr_t kNoTag = ~uintptr_t{0};
// Where Box2D asserts or produces NaN. Validation is the scenario schema's
// (validate_scenario, whose bounds lie well inside these); this guard only
// keeps a World built from an unchecked Scenario from aborting the process.
bool box2d_can_model(const Scenario& sc) {
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  const RobotConfig& r = sc.robot;
  return sc.sim.physics_dt > 0.0 && sc.sim.control_period > 0.0 &&
         in(r.length, 0.01, 10.0) && in(r.width, 0.01, 10.0) && in(r.mass, 0.001, 1.0e4) &&
         r.wheel_radius > 0.0 && r.track > 0.0 && std::fabs(sc.start.x) < 1e6 &&
         std::fabs(sc.start.y) < 1e6 && std::fabs(sc.start.heading_deg) < 1e6;
}

b2Vec2 to_b2(Vec2 p) {
  return b2Vec2(static_cast<float>(p.x * kUnitsPerMeter), static_cast<float>(p.y * kUnitsPerMeter));
}
Vec2 from_b2(const b2Vec2& p) {
  return {static_cast<double>(p.x) / kUnitsPerMeter, static_cast<double>(p.y) / kUnitsPerMeter};
}

bool finite_point(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::fabs(p.x) < 1e6 && std::fabs(p.y) < 1e6;
}

const char* type_name(ObstacleType t) {
  switch (t) {
    case ObstacleType::RegularPolygon: return "regular_polygon";
    case ObstacleType::Polygon: return "polygon";
    case ObstacleType::Circle: return "circle";
    case ObstacleType::Wall: return "wall";
  }
  return "obstacle";
}

// Box2D silently replaces degenerate polygons by a box; refuse them here.
bool polygon_ok_for_box2d(const std::vector<b2Vec2>& v) {
  if (v.size() < 3 || v.size() > static_cast<size_t>(b2_maxPolygonVertices)) return false;
  const float min_edge = 4.0f * b2_linearSlop;
  for (size_t i = 0; i < v.size(); ++i) {
    if ((v[(i + 1) % v.size()] - v[i]).Length() < min_edge) return false;
  }
  double area = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const b2Vec2& a = v[i];
    const b2Vec2& b = v[(i + 1) % v.size()];
    area += static_cast<double>(a.x) * b.y - static_cast<double>(a.y) * b.x;
  }
  return std::fabs(0.5 * area) > 1e-4;
}

// A static fixture: the obstacle it belongs to and its ray target.
struct StaticFixture {
  uintptr_t tag = kNoTag;
  detail::RayTarget ray;
};

// Collects, in the broad phase's order, the static fixtures whose box meets
// a sonar cone's box (never the robot's own): the few candidates every ray
// of that scan is then tested against directly (b2World::RayCast would walk
// the tree per ray).
class ConeCandidates : public b2QueryCallback {
 public:
  ConeCandidates(const std::vector<StaticFixture>& statics, std::vector<size_t>& out)
      : statics_(statics), out_(out) {}
  bool ReportFixture(b2Fixture* fixture) override {
    const uintptr_t k = fixture->GetUserData().pointer;
    if (k >= 1 && k <= statics_.size()) out_.push_back(k - 1);
    return true;
  }

 private:
  const std::vector<StaticFixture>& statics_;
  std::vector<size_t>& out_;
};

}  // namespace

struct World::Impl : public b2ContactListener {
  explicit Impl(const Scenario& s);

  // b2ContactListener
  void BeginContact(b2Contact* c) override { on_contact(c, +1); }
  void EndContact(b2Contact* c) override { on_contact(c, -1); }

  void on_contact(b2Contact* c, int delta);
  void build_obstacles();
  void add_closed_polygon(b2Body* body, const std::vector<Vec2>& ring, uintptr_t tag);
  void add_edge(b2Body* body, Vec2 a, Vec2 b, uintptr_t tag);
  void add_static_fixture(b2Body* body, b2FixtureDef& fd, uintptr_t tag);
  void ping_group(size_t g);
  bool cone_rays(const SonarPose& sp, size_t sensor);
  double nearest_ray_range(const SonarPose& sp, size_t sensor);
  double one_target_range(const SonarPose& sp, size_t sensor);
  double nearer_echo(double best, const Vec2& dir, const b2Vec2& normal, float fraction) const;
  const Vec2* turned_rays(size_t sensor, double angle);
  bool ends_finite(Vec2 origin) const;
  void update_compass();
  void emit(SimEventType type, std::string detail);
  std::string body_name(uintptr_t tag) const;

  double x() const { return from_b2(rb.p).x; }
  double y() const { return from_b2(rb.p).y; }
  double theta() const { return wrap_pi(static_cast<double>(rb.a)); }
  void push_body();
  // cos and sin of an angle, remembered: the heading changes only while
  // turning, and a ping asks for the robot's angle and its sensors' axes,
  // which coincide for sensors of equal yaw (a yaw of 0 is the heading).
  struct Trig {
    double angle = 0.0, c = 1.0, s = 0.0;
    bool same(double a) const { return angle == a && std::signbit(angle) == std::signbit(a); }
  };
  // One slot for the step's heading, a ring for the angles of the pings
  // (room for the robot and every sensor).
  Trig heading_memo;
  std::array<Trig, kSonarCount + 2> trig_memo{};
  size_t trig_next = 0;
  const Trig& heading_trig(double angle) {
    if (!heading_memo.same(angle)) heading_memo = {angle, std::cos(angle), std::sin(angle)};
    return heading_memo;
  }
  const Trig& trig(double angle) {
    for (const Trig& t : trig_memo)
      if (t.same(angle)) return t;
    Trig& t = trig_memo[trig_next];
    trig_next = (trig_next + 1) % trig_memo.size();
    t = {angle, std::cos(angle), std::sin(angle)};
    return t;
  }
  void move(double vx, double vy, double w);
  void pull_body();

  Scenario sc;
  DiffDrive dd;
  ServoModel left_model, right_model;
  ServoState left_state, right_state;
  EncoderState enc;
  ServoCommand cmd;
  double left_target = 0.0, right_target = 0.0;  // rad/s for cmd
  double left_alpha = 0.0, right_alpha = 0.0;    // lag per physics step
  double dt_s = 0.0;

  // The robot body as Box2D would hold it. Free flight advances this copy
  // alone; Box2D is brought up to date only before a b2World::Step
  // (push_body) and read back after it (pull_body), with the same float
  // operations Box2D's own setters would have done step by step.
  struct Body {
    b2Vec2 p{0.0f, 0.0f};  // origin = axle centre, units
    float a = 0.0f;        // angle, rad
    b2Vec2 c{0.0f, 0.0f};  // centre of mass, units
    b2Vec2 lc{0.0f, 0.0f}; // local centre of mass
    b2Vec2 v{0.0f, 0.0f};  // velocity of the centre of mass, units/s
    float w = 0.0f;        // rad/s
    bool awake = true;
    bool moved = false;    // pose changed since the last push
    bool woke = false;     // a non-zero velocity was set since the last push
  } rb;

  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* robot = nullptr;
  b2Fixture* robot_fixture = nullptr;
  std::vector<StaticFixture> statics;  // user data k + 1 = statics[k]
  std::vector<int> contacts;  // per tag (obstacles..., arena)
  int total_contacts = 0;

  int64_t tick = 0;
  int64_t utime = 0;
  int64_t dt_us = 0;
  int64_t period_us = 0;
  int64_t ping_us = 0;
  int64_t next_ping_k = 0;
  int64_t compass_us = 0;
  int64_t next_compass_utime = 0;
  float dt_f = 0.0f;

  std::array<SonarReading, kSonarCount> sonar{};
  std::vector<Vec2> ray_dirs;  // sensor-frame ray directions
  double ray_reach = 0.0;      // m, cast length (see sonar_ray_reach_m)
  double ray_min_cos = 0.0;    // cos of max_incidence_deg
  // Per sensor: its rays' world directions for the axis angle last used
  // (axis_angle[i]); valid while that angle does not change.
  std::array<std::vector<Vec2>, kSonarCount> axis_dirs{};
  std::array<Trig, kSonarCount> axis_angle{};
  std::array<bool, kSonarCount> axis_dirs_ok{};
  // Scratch of one scan (sized once, so pings do not allocate).
  std::vector<b2Vec2> ray_p2;
  std::vector<char> ray_ok;
  b2Vec2 ray_p1{0.0f, 0.0f};
  b2AABB cone_box;
  std::vector<size_t> candidate_index;          // into statics
  std::vector<detail::ScanTarget> candidates;  // [0, n_candidates) in use
  size_t n_candidates = 0;
  void find_candidates();
  // Echo model: the scene as sonar targets, the group's poses, scratch.
  std::unique_ptr<SonarEcho> echo;
  std::vector<SonarEcho::View> group_poses;
  std::vector<size_t> group_index;
  EchoScratch echo_scratch;
  std::vector<std::vector<char>> echo_meet;  // per group (mounts are rigid)
  std::vector<double> echo_ranges;
  void ping_group_echo(size_t g);
  void ping_list_echo(const std::vector<int>& sensors);
  bool sonar_schedule = true;
  std::array<Rng, kSonarCount> sonar_rng{};
  Rng compass_rng;
  double azimuth = 0.0;

  std::vector<SimEvent> events;
  std::vector<std::pair<uintptr_t, int>> pending;  // contact changes in a step
  bool reached = false;

  // Obstacles prepared for distance queries (the arena, if enabled, last).
  std::vector<ObstacleShape> shapes;
  // Free flight: while the robot is provably clear of every obstacle, a
  // Box2D step is pure integration (no contacts, no forces), so we integrate
  // the body ourselves exactly as Box2D would and skip b2World::Step.
  // `free_budget_m` is the clearance left before a contact could begin.
  double free_budget_m = -1.0;
  int recheck_in = 0;        // Box2D steps until the next clearance check
  double reach_m = 0.0;      // farthest footprint corner from the axle, m
  int64_t box2d_steps = 0;   // statistics
  int64_t free_steps = 0;
  double clearance() const;
  bool try_free_flight(double vx, double vy, double w, double dt);
  b2Rot rot{0.0f};  // b2Rot(rot_angle)
  float rot_angle = 0.0f;
};

World::Impl::Impl(const Scenario& s)
    : sc([&] {
        Scenario c = s;
        fill_defaults(c);
        return c;
      }()),
      dd(DiffDrive::from(sc.robot)),
      left_model(sc.left_servo),
      right_model(sc.right_servo) {
  const SimConfig& sim = sc.sim;
  if (!box2d_can_model(sc))
    throw std::invalid_argument(
        "World: the scenario holds values Box2D cannot model (check it with "
        "validate_scenario() first)");
  dt_us = std::max<int64_t>(1, std::llround(sim.physics_dt * 1e6));
  period_us = std::max<int64_t>(1, std::llround(sim.control_period * 1e6));
  ping_us = sonar_ping_interval_us(sc.sonar);
  compass_us = compass_period_us(sc.compass);
  dt_s = static_cast<double>(dt_us) * 1e-6;
  dt_f = static_cast<float>(dt_s);
  left_alpha = left_model.lag_alpha(dt_s);
  right_alpha = right_model.lag_alpha(dt_s);
  left_target = left_model.target_speed(cmd.left_pulse_us);
  right_target = right_model.target_speed(cmd.right_pulse_us);

  world.SetContactListener(this);
  world.SetAllowSleeping(true);

  // Robot: body origin at the axle centre, box centred axle_offset behind.
  b2BodyDef bd;
  bd.type = b2_dynamicBody;
  bd.position = to_b2({sc.start.x, sc.start.y});
  bd.angle = static_cast<float>(deg2rad(sc.start.heading_deg));
  bd.fixedRotation = false;
  bd.bullet = false;
  robot = world.CreateBody(&bd);
  b2PolygonShape box;
  const float hl = static_cast<float>(0.5 * sc.robot.length * kUnitsPerMeter);
  const float hw = static_cast<float>(0.5 * sc.robot.width * kUnitsPerMeter);
  box.SetAsBox(hl, hw, b2Vec2(static_cast<float>(-sc.robot.axle_offset * kUnitsPerMeter), 0.0f),
               0.0f);
  b2FixtureDef fd;
  fd.shape = &box;
  fd.density = static_cast<float>(sc.robot.mass / (4.0 * static_cast<double>(hl) * hw));
  fd.friction = 0.2f;
  fd.restitution = 0.0f;
  fd.userData.pointer = kRobotTag;
  robot_fixture = robot->CreateFixture(&fd);
  pull_body();
  for (const Vec2& c : robot_footprint(0.0, 0.0, 0.0, sc.robot)) reach_m = std::max(reach_m, norm(c));

  build_obstacles();
  ray_dirs = sonar_ray_directions(sc.sonar);
  for (auto& d : axis_dirs) d.resize(ray_dirs.size());
  ray_p2.resize(ray_dirs.size());
  ray_ok.resize(ray_dirs.size());
  if (sc.sonar.model == SonarModel::Echo)
    echo = std::make_unique<SonarEcho>(sc.sonar, make_sonar_scene(sc.obstacles, sc.arena));
  ray_reach = sonar_ray_reach_m(sc.sonar);
  ray_min_cos = std::cos(deg2rad(sc.sonar.max_incidence_deg));

  for (size_t i = 0; i < kSonarCount; ++i)
    sonar_rng[i].reseed(derive_stream_seed(sc.sim.seed, rng_stream::kSonarBase + i));
  compass_rng.reseed(derive_stream_seed(sc.sim.seed, rng_stream::kCompass));

  // Readings at t = 0: ping 0 and the first compass sample.
  ping_group(sonar_group_of_ping(sc.sonar, 0));
  next_ping_k = 1;
  update_compass();
  next_compass_utime = compass_us;
}

void World::Impl::add_edge(b2Body* body, Vec2 a, Vec2 b, uintptr_t tag) {
  if (!finite_point(a) || !finite_point(b)) return;
  const b2Vec2 pa = to_b2(a), pb = to_b2(b);
  if ((pb - pa).Length() < b2_linearSlop) return;
  b2EdgeShape e;
  e.SetTwoSided(pa, pb);
  b2FixtureDef fd;
  fd.shape = &e;
  fd.friction = 0.2f;
  add_static_fixture(body, fd, tag);
}

void World::Impl::add_static_fixture(b2Body* body, b2FixtureDef& fd, uintptr_t tag) {
  fd.userData.pointer = statics.size() + 1;
  const b2Fixture* f = body->CreateFixture(&fd);
  statics.push_back({tag, detail::make_ray_target(f)});
}

void World::Impl::add_closed_polygon(b2Body* body, const std::vector<Vec2>& ring, uintptr_t tag) {
  auto add_piece = [&](const std::vector<Vec2>& piece) {
    std::vector<b2Vec2> v;
    for (const Vec2& p : piece) {
      if (!finite_point(p)) return false;
      v.push_back(to_b2(p));
    }
    if (!polygon_ok_for_box2d(v)) return false;
    b2PolygonShape shape;
    shape.Set(v.data(), static_cast<int32>(v.size()));
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.friction = 0.2f;
    add_static_fixture(body, fd, tag);
    return true;
  };
  std::vector<Vec2> r = ring;
  if (polygon_signed_area(r) < 0.0) std::reverse(r.begin(), r.end());
  bool ok = true;
  if (polygon_is_convex(r)) {
    if (r.size() <= static_cast<size_t>(b2_maxPolygonVertices)) {
      ok = add_piece(r);
    } else {
      // Fan of convex pieces of <= 8 vertices sharing vertex 0.
      const size_t step = static_cast<size_t>(b2_maxPolygonVertices) - 2;
      for (size_t k = 1; k + 1 < r.size(); k += step) {
        std::vector<Vec2> piece{r[0]};
        for (size_t i = k; i <= std::min(k + step, r.size() - 1); ++i) piece.push_back(r[i]);
        ok = add_piece(piece) && ok;
      }
    }
  } else {
    for (const auto& t : triangulate_polygon(r)) ok = add_piece({t[0], t[1], t[2]}) && ok;
  }
  if (!ok || body->GetFixtureList() == nullptr) {
    // Degenerate pieces (slivers): keep the outline solid for rays and
    // contacts with two-sided edges.
    for (size_t i = 0; i < r.size(); ++i) add_edge(body, r[i], r[(i + 1) % r.size()], tag);
  }
}

void World::Impl::build_obstacles() {
  b2BodyDef bd;
  bd.type = b2_staticBody;
  for (size_t i = 0; i < sc.obstacles.size(); ++i) {
    const Obstacle& o = sc.obstacles[i];
    const uintptr_t tag = i + 1;
    b2Body* body = world.CreateBody(&bd);
    switch (o.type) {
      case ObstacleType::Circle: {
        if (!finite_point(o.center) || !(o.radius > 0.0) || !std::isfinite(o.radius)) break;
        b2CircleShape c;
        c.m_p = to_b2(o.center);
        c.m_radius = static_cast<float>(o.radius * kUnitsPerMeter);
        b2FixtureDef fd;
        fd.shape = &c;
        fd.friction = 0.2f;
        add_static_fixture(body, fd, tag);
        break;
      }
      case ObstacleType::Wall:
        for (size_t k = 0; k + 1 < o.points.size(); ++k) add_edge(body, o.points[k], o.points[k + 1], tag);
        break;
      default:
        add_closed_polygon(body, obstacle_outline(o), tag);
        break;
    }
  }
  if (sc.arena.enabled) {
    const uintptr_t tag = sc.obstacles.size() + 1;
    b2Body* body = world.CreateBody(&bd);
    const Obstacle w = arena_as_wall(sc.arena);
    for (size_t k = 0; k + 1 < w.points.size(); ++k) add_edge(body, w.points[k], w.points[k + 1], tag);
  }
  contacts.assign(sc.obstacles.size() + 2, 0);
  for (const Obstacle& o : sc.obstacles) shapes.push_back(make_obstacle_shape(o));
  if (sc.arena.enabled) shapes.push_back(make_obstacle_shape(arena_as_wall(sc.arena)));
}

double World::Impl::clearance() const {
  const std::array<Vec2, 4> fp = robot_footprint(x(), y(), theta(), sc.robot);
  return footprint_distance_min(fp, shapes);
}

bool World::Impl::try_free_flight(double vx, double vy, double w, double dt) {
  // Margin well above Box2D's contact skin (2 x polygon radius = 2 mm) and
  // its speculative distance, so no contact can begin during free flight.
  constexpr double kMargin = 0.01;  // m
  if (total_contacts > 0) return false;
  const double travel = (std::sqrt(vx * vx + vy * vy) / kUnitsPerMeter + std::fabs(w) * reach_m) * dt;
  if (free_budget_m - travel < kMargin) {
    if (recheck_in > 0) {
      --recheck_in;
      return false;
    }
    free_budget_m = clearance();
    if (free_budget_m - travel < kMargin) {
      recheck_in = 10;  // close to something: let Box2D step for a while
      return false;
    }
  }
  free_budget_m -= travel;
  if (vx != 0.0 || vy != 0.0 || w != 0.0) {
    // b2Island::Solve without constraints: c += h v, a += h w, then what
    // b2Body::SetTransform stores for the new pose.
    const float h = dt_f;
    b2Vec2 c = rb.c;
    float a = rb.a;
    c += h * b2Vec2(static_cast<float>(vx), static_cast<float>(vy));
    a += h * static_cast<float>(w);
    // b2Rot(a) as Box2D computes it, again only when the angle changed.
    if (!(a == rot_angle && std::signbit(a) == std::signbit(rot_angle))) {
      rot = b2Rot(a);
      rot_angle = a;
    }
    const b2Rot q = rot;
    rb.p = c - b2Mul(q, rb.lc);
    rb.a = a;
    rb.c = b2Mul(b2Transform(rb.p, q), rb.lc);
    rb.moved = true;
  }
  ++free_steps;
  return true;
}

std::string World::Impl::body_name(uintptr_t tag) const {
  if (tag >= 1 && tag <= sc.obstacles.size())
    return "obstacle " + std::to_string(tag - 1) + " (" + type_name(sc.obstacles[tag - 1].type) + ")";
  return "arena";
}

void World::Impl::push_body() {
  if (rb.moved) robot->SetTransform(rb.p, rb.a);
  if (rb.woke) robot->SetAwake(true);
  robot->SetLinearVelocity(rb.v);
  robot->SetAngularVelocity(rb.w);
  rb.moved = rb.woke = false;
}

void World::Impl::pull_body() {
  rb.p = robot->GetPosition();
  rb.a = robot->GetAngle();
  rb.c = robot->GetWorldCenter();
  rb.lc = robot->GetLocalCenter();
  rb.v = robot->GetLinearVelocity();
  rb.w = robot->GetAngularVelocity();
  rb.awake = robot->IsAwake();
  rb.moved = rb.woke = false;
}

void World::Impl::on_contact(b2Contact* c, int delta) {
  b2Fixture* a = c->GetFixtureA();
  b2Fixture* b = c->GetFixtureB();
  uintptr_t k = 0;
  if (a == robot_fixture) k = b->GetUserData().pointer;
  else if (b == robot_fixture) k = a->GetUserData().pointer;
  const uintptr_t other = k >= 1 && k <= statics.size() ? statics[k - 1].tag : kNoTag;
  if (other == kNoTag || other == kRobotTag || other >= contacts.size()) return;
  pending.emplace_back(other, delta);
}

void World::Impl::emit(SimEventType type, std::string detail) {
  SimEvent e;
  e.type = type;
  e.tick = tick;
  e.utime = utime;
  e.x = x();
  e.y = y();
  e.detail = std::move(detail);
  events.push_back(std::move(e));
}

void World::Impl::ping_group(size_t g) {
  if (g >= sc.sonar.groups.size()) return;
  if (sc.sonar.model == SonarModel::Echo) {
    ping_group_echo(g);
    return;
  }
  const double px = x(), py = y(), th = theta();
  const Trig robot_trig = trig(th);
  for (int idx : sc.sonar.groups[g]) {
    if (idx < 0 || idx >= kSonarCount || idx >= static_cast<int>(sc.sonar.mounts.size())) continue;
    const size_t i = static_cast<size_t>(idx);
    const SonarPose sp =
        sonar_world_pose(sc.sonar.mounts[i], px, py, th, robot_trig.c, robot_trig.s);
    sonar[i] = sonar_measure(sc.sonar, nearest_ray_range(sp, i), sonar_rng[i], utime);
  }
}

// All sensors of the group fire together; each reads the first echo it
// hears, its own or (cross-talk) another's.
void World::Impl::ping_group_echo(size_t g) {
  const double px = x(), py = y(), th = theta();
  const Trig robot_trig = trig(th);
  group_poses.clear();
  group_index.clear();
  for (int idx : sc.sonar.groups[g]) {
    if (idx < 0 || idx >= kSonarCount || idx >= static_cast<int>(sc.sonar.mounts.size())) continue;
    group_index.push_back(static_cast<size_t>(idx));
    const SonarPose sp = sonar_world_pose(sc.sonar.mounts[group_index.back()], px, py, th,
                                          robot_trig.c, robot_trig.s);
    const Trig& t = trig(sp.angle);
    group_poses.push_back({sp.origin, {t.c, t.s}});
  }
  if (echo_meet.size() != sc.sonar.groups.size()) echo_meet.resize(sc.sonar.groups.size());
  if (echo_meet[g].size() != group_poses.size() * group_poses.size())
    echo_meet[g] = echo->beams_meet(group_poses);
  echo->group_ranges(group_poses, echo_scratch, echo_ranges, &echo_meet[g]);
  for (size_t k = 0; k < group_poses.size(); ++k) {
    const size_t i = group_index[k];
    sonar[i] = sonar_measure(sc.sonar, echo_ranges[k], sonar_rng[i], utime);
  }
}

// ping_now's echo-model group: as ping_group_echo, without the per-group
// cache (the set of sensors is the caller's).
void World::Impl::ping_list_echo(const std::vector<int>& sensors) {
  const double px = x(), py = y(), th = theta();
  const Trig robot_trig = trig(th);
  std::vector<SonarEcho::View> poses;
  std::vector<size_t> index;
  for (int idx : sensors) {
    if (idx < 0 || idx >= kSonarCount || idx >= static_cast<int>(sc.sonar.mounts.size())) continue;
    index.push_back(static_cast<size_t>(idx));
    const SonarPose sp =
        sonar_world_pose(sc.sonar.mounts[index.back()], px, py, th, robot_trig.c, robot_trig.s);
    const Trig& t = trig(sp.angle);
    poses.push_back({sp.origin, {t.c, t.s}});
  }
  const std::vector<char> meet = echo->beams_meet(poses);
  std::vector<double> ranges;
  echo->group_ranges(poses, echo_scratch, ranges, &meet);
  for (size_t k = 0; k < poses.size(); ++k)
    sonar[index[k]] = sonar_measure(sc.sonar, ranges[k], sonar_rng[index[k]], utime);
}

// The rays of one scan in Box2D units, with the box that holds them all.
// Box2D asserts on a zero-length (or non-finite) ray: a sensor whose range is
// below float resolution, or a pose far outside the world, casts nothing.
const Vec2* World::Impl::turned_rays(size_t sensor, double angle) {
  Vec2* dirs = axis_dirs[sensor].data();
  // The sensor's rays turn only with its axis: rotate them when it moved.
  if (!axis_dirs_ok[sensor] || !axis_angle[sensor].same(angle)) {
    const Trig& t = trig(angle);
    axis_angle[sensor] = t;
    const double c = t.c, s = t.s;
    for (size_t k = 0; k < ray_dirs.size(); ++k) {
      const Vec2 d = ray_dirs[k];
      dirs[k] = {c * d.x - s * d.y, s * d.x + c * d.y};
    }
    axis_dirs_ok[sensor] = true;
  }
  return dirs;
}

// Directions are at most sqrt(2) long: from well inside the finite range
// every end point is finite and in range too.
bool World::Impl::ends_finite(Vec2 origin) const {
  return std::fabs(origin.x) < 1e5 && std::fabs(origin.y) < 1e5 && std::fabs(ray_reach) < 1e5;
}

bool World::Impl::cone_rays(const SonarPose& sp, size_t sensor) {
  if (!finite_point(sp.origin)) return false;
  const size_t n = ray_dirs.size();
  const Vec2* dirs = turned_rays(sensor, sp.angle);
  const b2Vec2 p1 = to_b2(sp.origin);
  const double ox = sp.origin.x, oy = sp.origin.y, reach = ray_reach;
  const bool inside = ends_finite(sp.origin);
  b2Vec2 lo = p1, hi = p1;
  b2Vec2* p2s = ray_p2.data();
  char* ok = ray_ok.data();
  bool any = false;
  for (size_t k = 0; k < n; ++k) {
    const Vec2 end{ox + reach * dirs[k].x, oy + reach * dirs[k].y};
    const b2Vec2 p2 = to_b2(end);
    const bool valid = (inside || finite_point(end)) && (p2 - p1).LengthSquared() > 0.0f;
    ok[k] = valid;
    if (!valid) continue;
    p2s[k] = p2;
    lo = b2Min(lo, p2);
    hi = b2Max(hi, p2);
    any = true;
  }
  ray_p1 = p1;
  cone_box.lowerBound = lo;
  cone_box.upperBound = hi;
  return any;
}

// The static fixtures the scan's rays may meet, in the broad phase's order
// (which decides between equally near hits): those whose box meets the
// cone's box, for a ray's box lies inside the cone's. With at most one such
// fixture among a few there is no order to keep and no need to ask Box2D.
void World::Impl::find_candidates() {
  constexpr size_t kFewStatics = 16;
  n_candidates = 0;
  size_t only = 0, found = 0;
  if (statics.size() <= kFewStatics) {
    for (size_t k = 0; k < statics.size() && found < 2; ++k) {
      if (!b2TestOverlap(cone_box, statics[k].ray.box)) continue;
      only = k;
      ++found;
    }
    if (found == 0) return;
    if (found == 1) {
      if (candidates.empty()) candidates.resize(1);
      candidates[0].start(statics[only].ray, ray_p1);
      n_candidates = 1;
      return;
    }
  }
  candidate_index.clear();
  ConeCandidates query(statics, candidate_index);
  world.QueryAABB(&query, cone_box);
  if (candidates.size() < candidate_index.size()) candidates.resize(candidate_index.size());
  for (size_t k : candidate_index) {
    if (!b2TestOverlap(cone_box, statics[k].ray.box)) continue;
    candidates[n_candidates++].start(statics[k].ray, ray_p1);
  }
}

// Nearest valid ray hit (m) of one scan, or -1. Same result as one
// b2World::RayCast per ray keeping the closest fixture: a fixture's hit
// fraction does not depend on the clip fraction it is tested with, and the
// candidates come in the broad phase's order, so ties resolve as there.
double World::Impl::nearest_ray_range(const SonarPose& sp, size_t sensor) {
  if (statics.size() == 1) return one_target_range(sp, sensor);
  if (!cone_rays(sp, sensor)) return -1.0;
  find_candidates();
  if (n_candidates == 0) return -1.0;
  const Vec2* dirs = axis_dirs[sensor].data();
  const b2Vec2* p2s = ray_p2.data();
  const char* ok = ray_ok.data();
  const detail::ScanTarget* targets = candidates.data();
  const size_t n = ray_dirs.size(), nc = n_candidates;
  const b2Vec2 p1 = ray_p1;
  double best = -1.0;
  for (size_t k = 0; k < n; ++k) {
    if (!ok[k]) continue;
    const b2Vec2 p2 = p2s[k];
    b2AABB ray_box;
    ray_box.lowerBound = b2Min(p1, p2);
    ray_box.upperBound = b2Max(p1, p2);
    float fraction = 1.0f;
    b2Vec2 normal(0.0f, 0.0f);
    bool hit = false;
    for (size_t j = 0; j < nc; ++j) {
      // A ray whose box misses the fixture's box cannot hit it.
      if (!b2TestOverlap(ray_box, targets[j].box())) continue;
      if (targets[j].cast(p2, fraction, fraction, normal)) hit = true;
    }
    if (!hit) continue;
    best = nearer_echo(best, dirs[k], normal, fraction);
  }
  return best;
}

// best, or this ray's range if it is nearer and the surface it met is
// steep enough to echo back (Box2D normals are unit length; the ray meets
// the surface from outside). best < 0: nothing heard yet.
double World::Impl::nearer_echo(double best, const Vec2& dir, const b2Vec2& normal,
                                float fraction) const {
  const double cos_inc =
      std::fabs(dir.x * static_cast<double>(normal.x) + dir.y * static_cast<double>(normal.y));
  if (cos_inc < ray_min_cos) return best;
  const double dist = static_cast<double>(fraction) * ray_reach;
  return (best < 0.0 || dist < best) ? dist : best;
}

// nearest_ray_range for a world of one static fixture, in one pass over the
// rays: with a single candidate there is no order to keep, and a ray whose
// box misses the fixture's is skipped as there (each ray's box lies inside
// the cone's), so neither the cone's box nor the broad phase is needed.
double World::Impl::one_target_range(const SonarPose& sp, size_t sensor) {
  if (!finite_point(sp.origin)) return -1.0;
  const Vec2* dirs = turned_rays(sensor, sp.angle);
  const b2Vec2 p1 = to_b2(sp.origin);
  const double ox = sp.origin.x, oy = sp.origin.y, reach = ray_reach;
  const bool inside = ends_finite(sp.origin);
  // From there a ray of 1 m or more cannot round to zero length in floats
  // (a float's spacing is below 0.07 units there, each ray spans 7 or more
  // in one coordinate).
  const bool long_rays = inside && ray_reach >= 1.0;
  const detail::RayTarget& target = statics[0].ray;
  if (candidates.empty()) candidates.resize(1);
  detail::ScanTarget& scan = candidates[0];
  bool started = false;
  double best = -1.0;
  for (size_t k = 0; k < ray_dirs.size(); ++k) {
    const Vec2 end{ox + reach * dirs[k].x, oy + reach * dirs[k].y};
    const b2Vec2 p2 = to_b2(end);
    if (!long_rays &&
        (!(inside || finite_point(end)) || !((p2 - p1).LengthSquared() > 0.0f)))
      continue;
    b2AABB ray_box;
    ray_box.lowerBound = b2Min(p1, p2);
    ray_box.upperBound = b2Max(p1, p2);
    if (!b2TestOverlap(ray_box, target.box)) continue;
    if (!started) scan.start(target, p1);
    started = true;
    float fraction = 1.0f;
    b2Vec2 normal(0.0f, 0.0f);
    if (!scan.cast(p2, fraction, fraction, normal)) continue;
    best = nearer_echo(best, dirs[k], normal, fraction);
  }
  return best;
}

void World::Impl::update_compass() { azimuth = compass_measure(sc.compass, theta(), compass_rng); }

World::World(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
World::~World() = default;

const Scenario& World::scenario() const { return impl_->sc; }

void World::set_command(const ServoCommand& cmd) {
  Impl& m = *impl_;
  m.cmd.left_pulse_us = static_cast<int32_t>(std::lround(m.left_model.clamp_pulse(cmd.left_pulse_us)));
  m.cmd.right_pulse_us = static_cast<int32_t>(std::lround(m.right_model.clamp_pulse(cmd.right_pulse_us)));
  m.left_target = m.left_model.target_speed(m.cmd.left_pulse_us);
  m.right_target = m.right_model.target_speed(m.cmd.right_pulse_us);
}

// Velocities as b2Body::SetLinearVelocity / SetAngularVelocity would set
// them (a non-zero one wakes the body), then free flight or a Box2D step.
void World::Impl::move(double vx, double vy, double w) {
  if (vx != 0.0 || vy != 0.0 || w != 0.0 || rb.awake) {
    rb.v = b2Vec2(static_cast<float>(vx), static_cast<float>(vy));
    rb.w = static_cast<float>(w);
    if (b2Dot(rb.v, rb.v) > 0.0f || rb.w * rb.w > 0.0f) rb.awake = rb.woke = true;
  }
  if (!try_free_flight(vx, vy, w, dt_s)) {
    push_body();
    world.Step(dt_f, kVelocityIterations, kPositionIterations);
    pull_body();
    ++box2d_steps;
  }
}

void World::step() {
  Impl& m = *impl_;
  const double dt = m.dt_s;
  const double wl = m.left_model.step_with(m.left_state, m.left_target, m.left_alpha);
  const double wr = m.right_model.step_with(m.right_state, m.right_target, m.right_alpha);
  encoders_integrate(m.enc, wl, wr, dt);

  // No lateral slip: the axle centre moves along the heading at v and the
  // body turns at omega; Box2D's velocity is that of the centre of mass.
  const Twist tw = twist_from_wheels({wl, wr}, m.dd);
  const Impl::Trig& h = m.heading_trig(static_cast<double>(m.rb.a));
  const b2Vec2 com = m.rb.c - m.rb.p;  // units
  const double vx = tw.v * h.c * kUnitsPerMeter - tw.omega * static_cast<double>(com.y);
  const double vy = tw.v * h.s * kUnitsPerMeter + tw.omega * static_cast<double>(com.x);
  m.move(vx, vy, tw.omega);
  m.utime += m.dt_us;

  for (const auto& pc : m.pending) {
    int& n = m.contacts[pc.first];
    const int before = n;
    n = std::max(0, n + pc.second);
    m.total_contacts = std::max(0, m.total_contacts + (n - before));
    if (before == 0 && n > 0) m.emit(SimEventType::Collision, "contact with " + m.body_name(pc.first));
    if (before > 0 && n == 0) m.emit(SimEventType::CollisionEnd, "contact ended with " + m.body_name(pc.first));
  }
  m.pending.clear();

  if (!m.reached) {
    const double dx = m.x() - m.sc.target.center.x, dy = m.y() - m.sc.target.center.y;
    // Squared distances decide all but the last-ulp cases, which hypot does.
    const double d2 = dx * dx + dy * dy, r2 = m.sc.target.radius * m.sc.target.radius;
    if (d2 <= r2 * (1.0 + 1e-9) && (d2 < r2 * (1.0 - 1e-9) || std::hypot(dx, dy) <= m.sc.target.radius)) {
      m.reached = true;
      m.emit(SimEventType::TargetReached, "robot centre inside the target area");
    }
  }

  // Sonar pings that fell due (ping k at k * ping_interval).
  while (m.sonar_schedule && m.next_ping_k * m.ping_us <= m.utime) {
    m.ping_group(sonar_group_of_ping(m.sc.sonar, m.next_ping_k));
    ++m.next_ping_k;
  }
  if (m.compass_us == 0) {
    m.update_compass();
  } else if (m.next_compass_utime <= m.utime) {
    m.update_compass();
    while (m.next_compass_utime <= m.utime) m.next_compass_utime += m.compass_us;
  }
}

int World::advance_control_period() {
  Impl& m = *impl_;
  const int64_t boundary = (m.tick + 1) * m.period_us;
  int n = 0;
  while (m.utime < boundary) {
    step();
    ++n;
  }
  ++m.tick;
  return n;
}

SensorFrame World::sense() {
  const Impl& m = *impl_;
  SensorFrame f;
  f.tick = m.tick;
  f.utime = m.utime;
  f.sonar = m.sonar;
  f.azimuth_deg = m.azimuth;
  f.ticks_per_rev = m.sc.robot.encoder_ticks_per_rev;
  f.left_ticks = encoder_ticks(m.enc.left_angle_rad, f.ticks_per_rev);
  f.right_ticks = encoder_ticks(m.enc.right_angle_rad, f.ticks_per_rev);
  return f;
}

void World::set_sonar_schedule(bool on) {
  Impl& m = *impl_;
  if (on && !m.sonar_schedule) m.next_ping_k = m.utime / m.ping_us + 1;  // from now on
  m.sonar_schedule = on;
}

std::vector<SonarReading> World::ping_now(const std::vector<int>& sensors) {
  Impl& m = *impl_;
  if (m.sc.sonar.model == SonarModel::Echo) {
    m.ping_list_echo(sensors);
  } else {
    const double px = m.x(), py = m.y(), th = m.theta();
    const Impl::Trig robot_trig = m.trig(th);
    for (int idx : sensors) {
      if (idx < 0 || idx >= kSonarCount || idx >= static_cast<int>(m.sc.sonar.mounts.size()))
        continue;
      const size_t i = static_cast<size_t>(idx);
      const SonarPose sp =
          sonar_world_pose(m.sc.sonar.mounts[i], px, py, th, robot_trig.c, robot_trig.s);
      m.sonar[i] = sonar_measure(m.sc.sonar, m.nearest_ray_range(sp, i), m.sonar_rng[i], m.utime);
    }
  }
  std::vector<SonarReading> out;
  for (int idx : sensors)
    out.push_back(idx >= 0 && idx < kSonarCount ? m.sonar[static_cast<size_t>(idx)] : SonarReading{});
  return out;
}

RobotState World::state() const {
  const Impl& m = *impl_;
  RobotState s;
  s.tick = m.tick;
  s.utime = m.utime;
  s.x = m.x();
  s.y = m.y();
  s.theta = m.theta();
  const double w = static_cast<double>(m.rb.w);
  const b2Vec2 vc = m.rb.v;
  const b2Vec2 com = m.rb.c - m.rb.p;
  // Velocity of the axle point = v_com - omega x r_com.
  const double vax = (static_cast<double>(vc.x) + w * static_cast<double>(com.y)) / kUnitsPerMeter;
  const double vay = (static_cast<double>(vc.y) - w * static_cast<double>(com.x)) / kUnitsPerMeter;
  const double th = static_cast<double>(m.rb.a);
  s.v = vax * std::cos(th) + vay * std::sin(th);
  s.omega = w;
  s.left_wheel_rad_s = m.left_state.speed_rad_s;
  s.right_wheel_rad_s = m.right_state.speed_rad_s;
  s.applied = m.cmd;
  s.in_contact = m.total_contacts > 0;
  s.obstacle_distance_m = obstacle_distance();
  return s;
}

std::vector<SimEvent> World::take_events() {
  std::vector<SimEvent> out;
  out.swap(impl_->events);
  return out;
}

int64_t World::tick() const { return impl_->tick; }
int64_t World::utime() const { return impl_->utime; }
double World::time_s() const { return static_cast<double>(impl_->utime) * 1e-6; }
bool World::target_reached() const { return impl_->reached; }

double World::obstacle_distance() const { return impl_->clearance(); }

}  // namespace echorig
