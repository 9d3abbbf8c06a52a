// THE scenario schema: every key of a scenario file, once.
//
// One row per key: YAML key, struct member, codec (type, unit, bounds) and
// help text; the default is the member's initializer in scenario.hpp. The
// loader, --print-scenario, scenarios_equal, validate_scenario and
// docs/scenario-keys.md are all derived from these rows. To add a key: add
// the member with its default to scenario.hpp, add one row here, then
// regenerate the docs (docs/design.md, "How to add a scenario key").
//
// Bounds are what the rest of echorig can run, not taste: the Box2D world
// (float, 10 units per metre, at most 0.2 m of travel per step), and the
// control core's fixed point (wallfollow.h: uint16 mm / um / ddeg, int16
// mrad/s, Q16.16 gains <= 100). Every file the loader accepts builds a World
// and the core's parameters (tests/scenario/test_scenario_gate.cpp).
#include <cmath>
#include <set>

#include "echorig/geometry.hpp"
#include "echorig/world.hpp"
#include "schema.hpp"

namespace echorig::schema {

namespace {

using L = ScenarioLimits;

// Largest coordinate or radius (m): far beyond it the float world loses
// millimetre resolution.
constexpr double kMaxCoord = 1000.0;
// Shortest polygon edge / wall segment and smallest radius (m).
constexpr double kMinEdge = 0.001;
// Clearance (m) the start footprint keeps from every obstacle and wall.
constexpr double kStartClearance = 0.001;
// Ten turns: generated scenes rotate freely; Box2D keeps such an angle in
// float to better than 1e-5 rad.
constexpr double kMaxAngleDeg = 3600.0;
constexpr double kMaxTimeoutS = 3600.0;
// Control core: speeds are int16 mrad/s limited to 10 rad/s; a servo curve
// may hold +-30 rad/s.
constexpr double kMaxSpeed = 10.0, kMaxCurveSpeed = 30.0;

CodecPtr<double> number(const char* unit, Range r) { return std::make_shared<Number>(unit, r); }
CodecPtr<int> integer(int lo, int hi) { return std::make_shared<Integer>(lo, hi); }
CodecPtr<double> coordinate() { return number("m", closed(-kMaxCoord, kMaxCoord)); }
CodecPtr<double> angle() { return number("deg", closed(-kMaxAngleDeg, kMaxAngleDeg)); }
CodecPtr<double> speed_row(double lo) { return number("rad/s", closed(lo, kMaxSpeed)); }
template <class S>
std::shared_ptr<Table<S>> table(Style st, std::string noun = "") {
  return std::make_shared<Table<S>>(st, std::move(noun));
}

std::string pt(Vec2 p) { return "(" + num(p.x) + ", " + num(p.y) + ")"; }

std::shared_ptr<Table<Vec2>> point_table() {
  static const auto t = [] {
    auto p = table<Vec2>(Style::Tuple, "a point [x, y]");
    p->add("x", &Vec2::x, coordinate(), "x (east)");
    p->add("y", &Vec2::y, coordinate(), "y (north)");
    return p;
  }();
  return t;
}

CodecPtr<std::vector<Vec2>> point_list() {
  List<Vec2>::Spec s;
  s.min_n = 2;
  s.max_n = L::kMaxPointsPerObstacle;
  s.noun = "points";
  s.expected = "a list of points [[x, y], ...]";
  return std::make_shared<List<Vec2>>(point_table(), s);
}

// ---------------------------------------------------------------- obstacles
constexpr unsigned kRegular = 1u << 0, kPolygon = 1u << 1, kCircle = 1u << 2, kWall = 1u << 3;

unsigned obstacle_bit(const Obstacle& o) {
  switch (o.type) {
    case ObstacleType::RegularPolygon: return kRegular;
    case ObstacleType::Polygon: return kPolygon;
    case ObstacleType::Circle: return kCircle;
    case ObstacleType::Wall: return kWall;
  }
  return 0;
}

const auto& obstacle_types() {
  static const auto c = std::make_shared<Choice<ObstacleType>>(
      std::vector<std::string>{"regular_polygon", "polygon", "circle", "wall"},
      std::vector<ObstacleType>{ObstacleType::RegularPolygon, ObstacleType::Polygon,
                                ObstacleType::Circle, ObstacleType::Wall});
  return c;
}

void check_regular(const Checker& c, const std::string& k, const Obstacle& o) {
  if (o.type != ObstacleType::RegularPolygon || o.sides < 3) return;
  if (2.0 * o.radius * std::sin(kPi / o.sides) < kMinEdge)
    c.fail(k + ".radius", "too small for " + std::to_string(o.sides) +
                              " sides: edges would be shorter than 1 mm, got " + num(o.radius));
}

void check_polygon(const Checker& c, const std::string& k, const Obstacle& o) {
  if (o.type != ObstacleType::Polygon) return;
  const std::string kp = k + ".points";
  if (o.points.size() < 3)
    c.fail(kp, "a polygon needs at least 3 points, got " + std::to_string(o.points.size()));
  for (size_t i = 0; i < o.points.size(); ++i) {
    const Vec2 a = o.points[i], b = o.points[(i + 1) % o.points.size()];
    if (norm(b - a) < kMinEdge)
      c.fail(idx(kp, i), "point " + pt(a) + " is closer than 1 mm to the next one " + pt(b) +
                             " (do not repeat the first point at the end)");
  }
  if (!polygon_is_simple(o.points))
    c.fail(kp, "polygon is not simple: its edges cross or touch, or its area is zero");
}

void check_wall(const Checker& c, const std::string& k, const Obstacle& o) {
  if (o.type != ObstacleType::Wall) return;
  for (size_t i = 0; i + 1 < o.points.size(); ++i) {
    const Vec2 a = o.points[i], b = o.points[i + 1];
    if (norm(b - a) < kMinEdge)
      c.fail(idx(k + ".points", i + 1), "point " + pt(b) +
                                            " is closer than 1 mm to the previous one " + pt(a) +
                                            " (segments must be at least 1 mm long)");
  }
}

CodecPtr<Obstacle> obstacle_table() {
  auto t = table<Obstacle>(Style::Flow, "an obstacle map {type: ...}");
  t->add("type", &Obstacle::type, CodecPtr<ObstacleType>(obstacle_types()),
         "one of regular_polygon, polygon, circle, wall");
  t->add("center", &Obstacle::center, CodecPtr<Vec2>(point_table()), "centre [x, y]",
         kRegular | kCircle);
  t->add("radius", &Obstacle::radius, number("m", closed(kMinEdge, kMaxCoord)),
         "radius; of a regular polygon: the circumradius", kRegular | kCircle);
  t->add("sides", &Obstacle::sides, integer(3, 1000), "number of sides", kRegular);
  t->add("rotation_deg", &Obstacle::rotation_deg, angle(),
         "vertex i at rotation_deg + i*360/sides from +x (0: a flat side faces south)",
         kRegular);
  t->add("points", &Obstacle::points, point_list(),
         "polygon: the outline, simple, either winding, not closed (first point not repeated); "
         "wall: an open polyline of zero thickness",
         kPolygon | kWall, true);
  t->variants([](const Obstacle& o) { return obstacle_bit(o); },
              [](const Obstacle& o) {
                return "for an obstacle of type " + obstacle_types()->flow(o.type);
              },
              {"regular_polygon", "polygon", "circle", "wall"});
  t->rule("regular_polygon: edges (2 radius sin(180 deg / sides)) are at least 1 mm long",
          check_regular);
  t->rule("polygon: at least 3 points, edges at least 1 mm long, simple (no crossing or "
          "touching edges, nonzero area)",
          check_polygon);
  t->rule("wall: segments at least 1 mm long", check_wall);
  return t;
}

CodecPtr<std::vector<Obstacle>> obstacle_list() {
  List<Obstacle>::Spec s;
  s.max_n = L::kMaxObstacles;
  s.noun = "obstacles";
  s.expected = "a list of obstacles";
  return std::make_shared<List<Obstacle>>(obstacle_table(), s);
}

size_t vertex_count(const Obstacle& o) {
  switch (o.type) {
    case ObstacleType::RegularPolygon: return o.sides > 0 ? static_cast<size_t>(o.sides) : 0;
    case ObstacleType::Circle: return 1;
    case ObstacleType::Polygon:
    case ObstacleType::Wall: return o.points.size();
  }
  return 0;
}

void check_vertex_total(const Checker& c, const std::string&, const Scenario& s) {
  size_t n = 0;
  for (const Obstacle& o : s.obstacles) n += vertex_count(o);
  if (n > L::kMaxTotalVertices)
    c.fail("obstacles", "too many vertices in all obstacles together: at most " +
                            std::to_string(L::kMaxTotalVertices) + ", got " + std::to_string(n));
}

// ---------------------------------------------------------------- arena
CodecPtr<Arena> arena_table() {
  auto t = table<Arena>(Style::Block);
  t->add("enabled", &Arena::enabled, CodecPtr<bool>(std::make_shared<Boolean>()),
         "boundary walls on (a present arena section is on unless this says false)");
  t->add("min", &Arena::min, CodecPtr<Vec2>(point_table()), "south-west corner [x, y]");
  t->add("max", &Arena::max, CodecPtr<Vec2>(point_table()), "north-east corner [x, y]");
  t->toggle([](Arena& a) -> bool& { return a.enabled; },
            "none (add an arena section to enable boundary walls)");
  t->rule("max is greater than min in x and y", [](const Checker& c, const std::string&,
                                                   const Arena& a) {
    if (!(a.max.x > a.min.x) || !(a.max.y > a.min.y))
      c.fail("arena.max", "must be greater than arena.min in x and y: min " + pt(a.min) +
                              ", max " + pt(a.max));
  });
  return t;
}

// ---------------------------------------------------------------- robot
CodecPtr<RobotConfig> robot_table() {
  auto t = table<RobotConfig>(Style::Block);
  // The core holds the wheel radius and half the track in uint16 um.
  t->add("wheel_radius", &RobotConfig::wheel_radius, number("m", closed(0.001, 0.0655)),
         "wheel radius r (paper: 3.3 cm); the control core's uint16 um");
  t->add("track", &RobotConfig::track, number("m", closed(0.002, 0.131)),
         "distance 2b between the wheels (paper: 10.57 cm); half of it in the core's uint16 um");
  t->add("length", &RobotConfig::length, number("m", closed(0.01, 10.0)),
         "body length l along the heading");
  t->add("width", &RobotConfig::width, number("m", closed(0.01, 10.0)), "body width w");
  t->add("axle_offset", &RobotConfig::axle_offset, number("m", closed(-5.0, 5.0)),
         "axle ahead of the body centre (the pose is the axle centre)");
  t->add("mass", &RobotConfig::mass, number("kg", closed(0.001, 1.0e4)),
         "mass (contact response only)");
  t->add("encoder_ticks_per_rev", &RobotConfig::encoder_ticks_per_rev, integer(1, 100000),
         "encoder ticks per wheel revolution");
  t->rule("|axle_offset| < length / 2 (the axle lies within the body)",
          [](const Checker& c, const std::string& k, const RobotConfig& r) {
            if (!(std::fabs(r.axle_offset) < r.length / 2.0))
              c.fail(k + ".axle_offset",
                     "the axle must lie within the body: |axle_offset| < length/2 = " +
                         num(r.length / 2.0) + " m, got " + num(r.axle_offset));
          });
  return t;
}

// ---------------------------------------------------------------- sensors
CodecPtr<SonarMount> mount_table() {
  auto t = table<SonarMount>(Style::Flow);
  t->add("x", &SonarMount::x, number("m", closed(-10.0, 10.0)), "forward of the axle centre");
  t->add("y", &SonarMount::y, number("m", closed(-10.0, 10.0)), "left of the axle centre");
  t->add("yaw_deg", &SonarMount::yaw_deg, angle(), "counter-clockwise from forward");
  return t;
}

CodecPtr<std::vector<std::vector<int>>> group_list() {
  List<int>::Spec g;
  g.min_n = 1;
  g.max_n = kSonarCount;
  g.noun = "sensor indices";
  g.expected = "a list of sensor indices 0..5";
  auto one = std::make_shared<List<int>>(integer(0, kSonarCount - 1), g);
  List<std::vector<int>>::Spec s;
  s.min_n = 1;
  s.max_n = kSonarCount;
  s.empty_default = true;
  s.noun = "firing groups";
  s.expected = "a list of groups of sensor indices [[0, 1], [2, 3], ...]";
  s.default_note = "default (all six together)";
  return std::make_shared<List<std::vector<int>>>(one, s);
}

void check_groups(const Checker& c, const std::string& k, const SonarConfig& so) {
  if (so.groups.empty()) return;
  std::set<int> seen;
  for (size_t g = 0; g < so.groups.size(); ++g)
    for (size_t j = 0; j < so.groups[g].size(); ++j)
      if (!seen.insert(so.groups[g][j]).second)
        c.fail(idx(idx(k + ".groups", g), j), "sensor index " +
                                                  std::to_string(so.groups[g][j]) +
                                                  " appears in two groups");
  for (int i = 0; i < kSonarCount; ++i)
    if (!seen.count(i))
      c.fail(k + ".groups", "sensor index " + std::to_string(i) + " (U" + std::to_string(i + 1) +
                                ") is in no firing group");
}

void check_echo_window(const Checker& c, const std::string& k, const SonarConfig& so) {
  if (so.rays > 1 && !(so.cone_deg > 0.0))
    c.fail(k + ".cone_deg", "must be > 0 deg when rays > 1, got " + num(so.cone_deg));
  if (!(so.max_echo_us > so.min_echo_us))
    c.fail(k + ".max_echo_us", "must be > min_echo_us (" + num(so.min_echo_us) + " us), got " +
                                   num(so.max_echo_us));
}

// The echo model's constants (docs/sonar.md); the rays model ignores them.
void add_echo_rows(Table<SonarConfig>& t) {
  t.add("model", &SonarConfig::model,
        CodecPtr<SonarModel>(std::make_shared<Choice<SonarModel>>(
            std::vector<std::string>{"rays", "echo"},
            std::vector<SonarModel>{SonarModel::Rays, SonarModel::Echo})),
        "rays: nearest of `rays` rays across cone_deg, specular loss beyond max_incidence_deg; "
        "echo: planes, corners, edges and circles by amplitude, first echo heard (docs/sonar.md)");
  t.add("beam_deg", &SonarConfig::beam_deg, number("deg", open_closed(0.0, 180.0)),
        "echo: full beam width at -6 dB (Devantech SRF04/05 transducers: 55)");
  t.add("specular_max_deg", &SonarConfig::specular_max_deg, number("deg", open_closed(0.0, 90.0)),
        "echo: planes and circles give no echo beyond this incidence (estimate: half the beam)");
  t.add("plane_range_m", &SonarConfig::plane_range_m, number("m", closed(0.001, kMaxCoord)),
        "echo: on-axis range at which a normal plane's echo falls to the threshold (SRF05: 4 m)");
  t.add("corner_gain", &SonarConfig::corner_gain, number("", closed(0.0, 100.0)),
        "echo: a 90-degree concave corner's echo against a plane's (estimate 1: ideal "
        "retro-reflector); 0: corners are silent");
  t.add("corner_tolerance_deg", &SonarConfig::corner_tolerance_deg, number("deg", closed(0.0, 90.0)),
        "echo: corners of 90 +- this degrees retro-reflect (estimate)");
  t.add("edge_range_m", &SonarConfig::edge_range_m, number("m", closed(0.0, kMaxCoord)),
        "echo: on-axis range at which a convex edge's or vertex's diffraction echo falls to the "
        "threshold (estimate); 0: edges are silent");
  t.add("edge_visibility_deg", &SonarConfig::edge_visibility_deg, number("deg", closed(0.0, 180.0)),
        "echo: an edge is heard within +- this of its outward bisector (estimate)");
  t.add("echo_delay_us", &SonarConfig::echo_delay_us, number("us", closed(0.0, 30000.0)),
        "echo: trigger -> echo line high (SRF05: 700 us); the same for every sensor of a group, "
        "so it shifts no reading");
  t.add("crosstalk", &SonarConfig::crosstalk, CodecPtr<bool>(std::make_shared<Boolean>()),
        "echo: sensors of one firing group hear each other's pings");
}

CodecPtr<SonarConfig> sonar_table() {
  auto t = table<SonarConfig>(Style::Block);
  List<SonarMount>::Spec m;
  m.min_n = m.max_n = kSonarCount;
  m.empty_default = true;
  m.noun = "sonar mounts (U1..U6)";
  m.expected = "a list of 6 sonar mounts {x, y, yaw_deg}";
  m.default_note = "default layout (derived from the robot's length, width and axle_offset)";
  t->add("mounts", &SonarConfig::mounts,
         CodecPtr<std::vector<SonarMount>>(std::make_shared<List<SonarMount>>(mount_table(), m)),
         "pose of U1..U6 in the robot frame at the axle centre (x forward, y left)");
  t->add("cone_deg", &SonarConfig::cone_deg, number("deg", closed_open(0.0, 180.0)),
         "full beam cone");
  t->add("rays", &SonarConfig::rays, integer(1, 1000), "rays cast across the cone");
  t->add("max_incidence_deg", &SonarConfig::max_incidence_deg,
         number("deg", open_closed(0.0, 90.0)), "steeper incidence = specular loss (no echo)");
  t->add("us_per_cm", &SonarConfig::us_per_cm, number("us/cm", closed(1.0, 1000.0)),
         "echo time per cm of range; the control core rounds it to whole us/cm");
  t->add("min_echo_us", &SonarConfig::min_echo_us, number("us", closed_open(0.0, 30000.0)),
         "shorter echoes are not reported");
  t->add("max_echo_us", &SonarConfig::max_echo_us,
         number("us", Range{0.0, static_cast<double>(kNoEchoPulseUs), true, true}),
         "longer echoes are \"no echo\"; below the SRF05's 30000 us no-echo timeout pulse");
  t->add("noise_frac", &SonarConfig::noise_frac, number("", closed_open(0.0, 1.0)),
         "Gaussian sigma as a fraction of the range (0.01: 3 sigma = 3 %)");
  t->add("groups", &SonarConfig::groups, group_list(),
         "sensor indices (0 = U1) fired together; the groups fire in turn");
  t->add("ping_interval_s", &SonarConfig::ping_interval_s, number("s", closed(0.001, 1.0e6)),
         "time between group firings (SRF05: at least 0.05 s per sensor)");
  add_echo_rows(*t);
  t->rule("cone_deg > 0 when rays > 1; max_echo_us > min_echo_us", check_echo_window);
  t->rule("groups: every sensor index 0..5 in exactly one group", check_groups);
  return t;
}

CodecPtr<CompassConfig> compass_table() {
  auto t = table<CompassConfig>(Style::Block);
  t->add("resolution_deg", &CompassConfig::resolution_deg, number("deg", closed(0.001, 90.0)),
         "reading quantum");
  t->add("noise_deg", &CompassConfig::noise_deg, number("deg", closed(0.0, 180.0)),
         "Gaussian sigma");
  t->add("bias_deg", &CompassConfig::bias_deg, angle(), "constant offset");
  t->add("hard_iron_deg", &CompassConfig::hard_iron_deg, number("deg", closed(0.0, 180.0)),
         "amplitude of the once-per-revolution error");
  t->add("hard_iron_phase_deg", &CompassConfig::hard_iron_phase_deg, angle(),
         "phase of the once-per-revolution error");
  t->add("rate_hz", &CompassConfig::rate_hz, number("Hz", closed(1.0e-6, 1.0e6)),
         "new readings per second; held in between");
  return t;
}

CodecPtr<Scenario> sensors_table() {
  auto t = table<Scenario>(Style::Block);
  t->add("sonar", &Scenario::sonar, sonar_table(), "six SRF05, U1..U6");
  t->add("compass", &Scenario::compass, compass_table(), "TDCM3-like compass");
  return t;
}

// ---------------------------------------------------------------- servos
CodecPtr<std::vector<ServoCurvePoint>> curve_list() {
  auto p = table<ServoCurvePoint>(Style::Tuple, "a pair [pulse_us, wheel_rad_s]");
  p->add("pulse_us", &ServoCurvePoint::pulse_us, number("us", closed(500.0, 2500.0)),
         "pulse width");
  p->add("wheel_rad_s", &ServoCurvePoint::wheel_rad_s,
         number("rad/s", closed(-kMaxCurveSpeed, kMaxCurveSpeed)),
         "wheel speed in the robot's forward sense");
  List<ServoCurvePoint>::Spec s;
  s.min_n = 2;
  s.max_n = 64;
  s.empty_default = true;
  s.noun = "points";
  s.expected = "a list of [pulse_us, wheel_rad_s] pairs";
  s.default_note = "default (Parallax-style curve; see docs/scenario-keys.md)";
  return std::make_shared<List<ServoCurvePoint>>(p, s);
}

// Sorted, monotone and not flat at the control core's resolution (1 us,
// 1 mrad/s), so that the core can invert it.
void check_curve(const Checker& c, const std::string& k, const ServoConfig& sv) {
  const std::string kc = k + ".curve";
  int direction = 0;  // +1 rising, -1 falling
  for (size_t i = 1; i < sv.curve.size(); ++i) {
    const ServoCurvePoint& a = sv.curve[i - 1];
    const ServoCurvePoint& b = sv.curve[i];
    if (!(b.pulse_us >= a.pulse_us + 1.0))
      c.fail(idx(kc, i), "pulse widths must be strictly increasing (sorted, at least 1 us "
                         "apart): " + num(b.pulse_us) + " us follows " + num(a.pulse_us) + " us");
    const int d = b.wheel_rad_s > a.wheel_rad_s ? 1 : (b.wheel_rad_s < a.wheel_rad_s ? -1 : 0);
    if (d != 0 && direction != 0 && d != direction)
      c.fail(idx(kc, i), "curve is not monotone: wheel speed " + num(b.wheel_rad_s) +
                             " rad/s at " + num(b.pulse_us) + " us reverses the trend");
    if (d != 0) direction = d;
  }
  if (sv.curve.size() < 2) return;
  double lo = sv.curve.front().wheel_rad_s, hi = lo;
  for (const ServoCurvePoint& p : sv.curve) {
    lo = std::min(lo, p.wheel_rad_s);
    hi = std::max(hi, p.wheel_rad_s);
  }
  if (std::round(lo * 1000.0) == std::round(hi * 1000.0))
    c.fail(kc, "curve is flat: every point has the same wheel speed (to 1 mrad/s)");
}

CodecPtr<ServoConfig> servo_table() {
  auto t = table<ServoConfig>(Style::Block);
  t->add("curve", &ServoConfig::curve, curve_list(),
         "[[pulse_us, wheel_rad_s], ...] sorted by pulse, monotone, linear in between, held "
         "outside; default: stop at 1500 us, dead band +-4 us, 1520 us -> 1.0 rad/s, 5.03 rad/s "
         "at +-200 us (left rising, right mirrored)");
  t->add("time_constant_s", &ServoConfig::time_constant_s, number("s", closed(0.0, 100.0)),
         "first-order lag of the wheel speed");
  t->add("min_pulse_us", &ServoConfig::min_pulse_us, number("us", closed(500.0, 1500.0)),
         "commands are clamped to [min_pulse_us, max_pulse_us]");
  t->add("max_pulse_us", &ServoConfig::max_pulse_us, number("us", closed(1500.0, 2500.0)),
         "see min_pulse_us");
  t->rule("min_pulse_us < max_pulse_us",
          [](const Checker& c, const std::string& k, const ServoConfig& sv) {
            if (!(sv.min_pulse_us < sv.max_pulse_us))
              c.fail(k + ".max_pulse_us", "must be > min_pulse_us (" + num(sv.min_pulse_us) +
                                              "), got " + num(sv.max_pulse_us));
          });
  t->rule("curve: pulses increase by >= 1 us, speeds monotone, not flat (to 1 mrad/s)",
          check_curve);
  return t;
}

CodecPtr<Scenario> servos_table() {
  auto t = table<Scenario>(Style::Block);
  t->add("left", &Scenario::left_servo, servo_table(), "left wheel servo");
  t->add("right", &Scenario::right_servo, servo_table(), "right wheel servo");
  return t;
}

// ---------------------------------------------------------------- controller
// Beyond the paper (docs/paper-reproduction.md): each has a value that gives
// the paper's behaviour back, named in its help. Bounds: the core's uint16
// mm / ddeg / mrad/s fields (wallfollow.h).
void add_gate_guard_goal_rows(Table<ControllerConfig>& t) {
  using C = ControllerConfig;
  t.add("gate_margin", &C::gate_margin, number("m", closed(-1.0, 4.0)),
        "Steps 2-3 take a side reading beyond safe_D + gate_margin as no echo (a room wall, "
        "the next obstacle); < 0: off (the paper)");
  t.add("align_fallback_deg", &C::align_fallback_deg, number("deg", closed(0.0, 180.0)),
        "Step 2 turned this far without Eq. 7's end: Step 3 anyway; 0: off (the paper: stop "
        "after 180 deg)");
  t.add("blind_v2", &C::blind_v2, number("rad/s", closed(0.0, kMaxSpeed)),
        "|v2| of Eq. 8 when neither side sonar echoes (a convex corner); 0: v2_limit (the "
        "paper)");
  t.add("front_guard", &C::front_guard, number("m", closed(0.0, 4.0)),
        "Steps 2-4: U1 or U2 closer than this turns on the spot away from the obstacle; "
        "Steps 1 and 4: one of them closer than this is a hit too, and the area goal's Step 4 "
        "turn hears Eq. 6; 0: off (the paper)");
  t.add("max_hits", &C::max_hits, integer(0, 255),
        "obstacle encounters (Eq. 6) before a safe stop; 0: no bound (the paper)");
  t.add("goal", &C::goal,
        CodecPtr<Goal>(std::make_shared<Choice<Goal>>(
            std::vector<std::string>{"area", "point", "line"},
            std::vector<Goal>{Goal::Area, Goal::Point, Goal::Line})),
        "area: the paper (leave on the heading, drive on); point: dead reckoning to "
        "target.x/y, leave on the hit-target line, stop within goal_tolerance; line: the "
        "area goal with dead reckoning, leaving where the line from the hit point along the "
        "target heading is met again farther on (the paper's Fig. 8)");
  t.add("goal_tolerance", &C::goal_tolerance, number("m", closed(0.001, 2.0)),
        "point goal: stop when the pose estimate is this close to the target point (core: "
        "uint16 mm)");
  t.add("turn_v2", &C::turn_v2, speed_row(0.001),
        "|v2| of a turn on the spot (front guard; point goal: toward the point)");
}

void add_scan_follow_leave_rows(Table<ControllerConfig>& t) {
  using C = ControllerConfig;
  t.add("scan_deg", &C::scan_deg, number("deg", closed(0.0, 90.0)),
        "Steps 1 and 4's drive on swing the heading +-scan_deg about the goal heading at "
        "step2_v2, so that the forward and side sonars see faces met obliquely; 0: off (the "
        "paper: straight on the heading)");
  t.add("blind_arc", &C::blind_arc, number("m", closed(0.0, 1.0)),
        "Step 3 with neither side sonar echoing (a convex vertex just passed): turn toward "
        "the wall no tighter than a circle of radius last U5/U6 range + blind_arc (about the "
        "vertex), and not at all once the front guard has heard something in that turn; 0: "
        "off (the paper: v2_limit, or blind_v2)");
  t.add("guard_turn_deg", &C::guard_turn_deg, number("deg", closed(0.0, 180.0)),
        "Step 3: the front guard's turn on the spot goes on until the heading has turned "
        "this far since U1/U2 last heard something within front_guard (and at least 8 "
        "ticks), so that a face ahead that U1/U2 lose past their specular limit comes "
        "within U3/U4's beam; 0: the 8-tick hold alone");
  t.add("lost_leave", &C::lost_leave, CodecPtr<bool>(std::make_shared<Boolean>()),
        "Step 3 lost the wall (both side sonars silent for a whole turn or 300 ticks), or "
        "Step 4's turn went past 180 deg without the goal heading: go on toward the target as "
        "after Step 4's turn (Eq. 6 again if the obstacle is still in the way, bounded by "
        "max_hits); false: safe stop (the paper's core)");
  t.add("loop_leave", &C::loop_leave, CodecPtr<bool>(std::make_shared<Boolean>()),
        "point and line goals: once Step 3 has turned a whole circle round the obstacle "
        "without meeting the hit-target line closer to the target, leave where the target "
        "lies square to the heading, away from the obstacle (the line misses it: it was hit "
        "at its flank); false: follow on (Bug2)");
  t.add("side_guard", &C::side_guard, number("m", closed(0.0, 4.0)),
        "Steps 1 and 4's drive on: the wall-side front side sonar (U3; U4 with wall_side "
        "left) closer than this is a hit (a face converging on the body's side, unheard by "
        "U1/U2), and the other side's closer than this swings the scan away from it; 0: off "
        "(the paper)");
  t.add("leave_spin", &C::leave_spin, CodecPtr<bool>(std::make_shared<Boolean>()),
        "Step 4's turn toward the target on the spot at turn_v2 (the paper: the robot stops "
        "and rotates 90 degrees), so that its radius does not carry the robot past a target "
        "area just beside the leave point; false: Step 2's forward arc at step2_v1 / "
        "step2_v2");
  t.add("align_spin", &C::align_spin, number("m", closed(0.0, 4.0)),
        "Step 2 after a hit whose nearer forward echo (U1/U2) was closer than this (a vertex "
        "or an edge heard late, off the beams' axes): turn on the spot at turn_v2 instead of "
        "the forward arc, whose radius would carry the body into the face beside the vertex; "
        "0: off (the paper's arc at step2_v1 / step2_v2)");
  t.add("back_off", &C::back_off, number("m", closed(0.0, 4.0)),
        "a turn on the spot away from the obstacle (the front guard's in Steps 2-4, Step 2's "
        "after a near hit) with U1 or U2 closer than this drives straight back at step2_v1 "
        "instead: the body's front corners sweep forward in the turn, and the way the robot "
        "came is clear; 0: off (the turn)");
  t.add("side_spin", &C::side_spin, number("m", closed(0.0, 4.0)),
        "a turn away from the obstacle (Step 2's, Step 4's toward the target) once the front "
        "side sonar on the other side (U4; U3 with wall_side left) has been closer than this: "
        "on the spot at turn_v2 for the rest of that turn, since the arc's forward motion "
        "carries the body into the face it turns toward (a room corner, a second obstacle); "
        "0: off (the arc at step2_v1 / step2_v2)");
  t.add("scan_side", &C::scan_side, number("m", closed(0.0, 4.0)),
        "the scan of Steps 1 and 4 (scan_deg): the front side sonar on the wall side (U3; U4 "
        "with wall_side left) closer than this, but not yet within side_guard, swings the scan "
        "away from that side, since a swing toward it turns that sonar's beam off the face and "
        "carries the body onto it; 0: off (the scan's swing by the heading alone)");
}

// The rows in the order docs/scenario-keys.md lists them.
void add_beyond_paper_rows(Table<ControllerConfig>& t) {
  add_gate_guard_goal_rows(t);
  add_scan_follow_leave_rows(t);
  t.rule("gate_margin < 0 or safe_D + gate_margin <= 4 m (the core's gate in uint16 mm)",
         [](const Checker& c, const std::string& k, const ControllerConfig& cc) {
           if (cc.gate_margin >= 0.0 && !(cc.safe_D + cc.gate_margin <= 4.0))
             c.fail(k + ".gate_margin", "safe_D + gate_margin must be <= 4 m (or gate_margin "
                                        "< 0: off), got " + num(cc.safe_D + cc.gate_margin));
         });
}

CodecPtr<ControllerConfig> controller_table() {
  auto t = table<ControllerConfig>(Style::Block);
  using C = ControllerConfig;
  const auto gain = [] { return number("", closed(0.0, 100.0)); };  // Q16.16 <= 100
  const auto speed = [](double lo) { return number("rad/s", closed(lo, kMaxSpeed)); };
  t->add("target_heading_deg", &C::target_heading_deg, angle(),
         "compass azimuth of the target (0 = north, clockwise)");
  t->add("wall_side", &C::wall_side,
         CodecPtr<WallSide>(std::make_shared<Choice<WallSide>>(
             std::vector<std::string>{"right", "left"},
             std::vector<WallSide>{WallSide::Right, WallSide::Left})),
         "the side of the robot the obstacle is kept on");
  t->add("safe_D", &C::safe_D, number("m", closed(0.001, 4.0)),
         "Step 1 stop distance, Eq. 6 (core: uint16 mm <= 4000)");
  t->add("d", &C::d, number("m", closed(0.001, 2.0)),
         "safety distance to the wall, Eq. 8 (core: uint16 mm <= 2000)");
  t->add("kp1", &C::kp1, gain(), "PD gain (paper: 0.5; core: Q16.16 <= 100)");
  t->add("kd1", &C::kd1, gain(), "PD gain (paper: 0.1)");
  t->add("kp2", &C::kp2, gain(), "PD gain (paper: 0.2)");
  t->add("kd2", &C::kd2, gain(), "PD gain (paper: 0.04)");
  t->add("step1_v1", &C::step1_v1, speed(0.001), "Step 1 wheel speed v1 (Table 1)");
  t->add("step1_v2", &C::step1_v2, number("rad/s", closed(0.0, 0.0)),
         "Step 1 yaw rate v2: 0, Step 1 drives straight (Eq. 6)");
  t->add("step2_v1", &C::step2_v1, speed(0.0), "Step 2 v1");
  t->add("step2_v2", &C::step2_v2, speed(0.001),
         "Step 2 v2, a magnitude: the sign follows wall_side");
  t->add("step3_v1", &C::step3_v1, speed(0.001), "Step 3 v1");
  t->add("v2_limit", &C::v2_limit, speed(0.001), "|v2| saturation in Step 3");
  t->add("leave_window_deg", &C::leave_window_deg, number("deg", open_closed(0.0, 45.0)),
         "Step 4 window around the leave heading (core: ddeg <= 450)");
  t->add("sensor_timeout_s", &C::sensor_timeout_s,
         number("s", open_closed(0.0, kMaxTimeoutS)), "stale sensors -> stop");
  add_beyond_paper_rows(*t);
  return t;
}

// ---------------------------------------------------------------- sim
void check_timing(const Checker& c, const std::string&, const SimConfig& sm) {
  if (sm.physics_dt > sm.control_period)
    c.fail("sim.physics_dt", "must be <= control_period (" + num(sm.control_period) +
                                 " s), got " + num(sm.physics_dt));
  const double ratio = sm.control_period / sm.physics_dt;
  const double n = std::round(ratio);
  if (n > 1.0e6)
    c.fail("sim.physics_dt", "too small: more than 1e6 physics steps per control period");
  if (std::fabs(ratio - n) > 1e-6 * n)
    c.fail("sim.control_period", "must be a whole multiple of physics_dt (" +
                                     num(sm.physics_dt) + " s), got " + num(sm.control_period) +
                                     " s (ratio " + num(ratio) + ")");
  if (sm.duration / sm.control_period > 1.0e9)
    c.fail("sim.duration", "too long: more than 1e9 control ticks");
  if (sm.command_timeout_s == 0.0)
    c.fail("sim.command_timeout_s", "must be > 0 s (or < 0 for the default), got 0");
}

CodecPtr<SimConfig> sim_table() {
  auto t = table<SimConfig>(Style::Block);
  t->add("physics_dt", &SimConfig::physics_dt, number("s", open_closed(0.0, 0.1)),
         "fixed Box2D step (Box2D moves a body at most 0.2 m per step)");
  t->add("control_period", &SimConfig::control_period,
         number("s", open_closed(0.0, kMaxTimeoutS)),
         "sensors published / command applied; a whole multiple of physics_dt");
  t->add("duration", &SimConfig::duration, number("s", open_closed(0.0, 1.0e6)),
         "simulated time, then the run ends");
  t->add("seed", &SimConfig::seed, CodecPtr<uint64_t>(std::make_shared<Unsigned64>()),
         "one seed; each sensor derives its noise stream");
  t->add("mode", &SimConfig::mode,
         CodecPtr<SimMode>(std::make_shared<Choice<SimMode>>(
             std::vector<std::string>{"lockstep", "realtime"},
             std::vector<SimMode>{SimMode::Lockstep, SimMode::Realtime})),
         "lockstep: the sim waits for each command; realtime: wall-clock paced");
  t->add("command_timeout_s", &SimConfig::command_timeout_s,
         number("s", closed(-kMaxTimeoutS, kMaxTimeoutS)),
         "wall time without WHEEL_CMD before the servos stop; < 0: default (1 s lockstep, "
         "3 control periods realtime); not 0");
  t->add("stop_at_target", &SimConfig::stop_at_target,
         CodecPtr<bool>(std::make_shared<Boolean>()), "end the run when the target is reached");
  t->rule("physics_dt <= control_period, a whole fraction of it, at most 1e6 steps per "
          "period; duration at most 1e9 control periods; command_timeout_s != 0",
          check_timing);
  return t;
}

// ---------------------------------------------------------------- top level
void check_clearance(const Checker& c, const std::string&, const Scenario& s);

// The point goal's dead reckoning (wallfollow.h): the target relative to the
// start in int16 mm within +-16 m, half an encoder tick of wheel travel in
// uint16 mm * 1024. The area goal uses neither.
constexpr double kPointMaxMm = 16000.0;
void check_point_goal(const Checker& c, const std::string&, const Scenario& s) {
  if (s.controller.goal == Goal::Area) return;
  const double dx = std::round((s.target.center.x - s.start.x) * 1000.0);
  const double dy = std::round((s.target.center.y - s.start.y) * 1000.0);
  if (s.controller.goal == Goal::Point &&
      (!(std::fabs(dx) <= kPointMaxMm) || !(std::fabs(dy) <= kPointMaxMm)))
    c.fail("target", "with controller.goal point the target centre must lie within 16 m of the "
                     "start in x and in y, got (" + num(dx / 1000.0) + ", " + num(dy / 1000.0) +
                     ") m");
  const double half_tick_m = kPi * s.robot.wheel_radius / s.robot.encoder_ticks_per_rev;
  const double half_tick_q10 = std::round(half_tick_m * (1000.0 * 1024.0));
  if (!(half_tick_q10 >= 1.0 && half_tick_q10 <= 65535.0))
    c.fail("robot.encoder_ticks_per_rev",
           "with controller.goal point or line half a tick of wheel travel (pi wheel_radius / ticks) "
           "must be in [0.0005, 64) mm, got " +
               num(half_tick_m * 1000.0) + " mm");
}

CodecPtr<Pose2> start_table() {
  auto t = table<Pose2>(Style::Block);
  t->add("x", &Pose2::x, coordinate(), "axle centre Q_r, east");
  t->add("y", &Pose2::y, coordinate(), "axle centre Q_r, north");
  t->add("heading_deg", &Pose2::heading_deg, angle(), "counter-clockwise from +x (90 = north)");
  return t;
}

CodecPtr<TargetArea> target_table() {
  auto t = table<TargetArea>(Style::Block);
  t->add_get<double>("x", [](TargetArea& a) -> double& { return a.center.x; }, coordinate(),
                     "centre, east");
  t->add_get<double>("y", [](TargetArea& a) -> double& { return a.center.y; }, coordinate(),
                     "centre, north");
  t->add("radius", &TargetArea::radius, number("m", open_closed(0.0, kMaxCoord)),
         "reached when the robot centre is inside");
  return t;
}

std::shared_ptr<Table<Scenario>> build_scenario_table() {
  auto t = table<Scenario>(Style::Block);
  t->add("name", &Scenario::name, CodecPtr<std::string>(std::make_shared<Label>()),
         "label for logs, reports and the output folder out/NAME; a file without it "
         "takes the file's stem");
  t->add("start", &Scenario::start, start_table(), "initial pose of the axle centre");
  t->add("target", &Scenario::target, target_table(), "the target area");
  t->add("obstacles", &Scenario::obstacles, obstacle_list(),
         "obstacles (default: the paper's hexagon); [] = none");
  t->add("arena", &Scenario::arena, arena_table(), "rectangular boundary walls, off unless present");
  t->add("robot", &Scenario::robot, robot_table(), "the paper's two-wheeled robot");
  t->add_get<Scenario>("sensors", [](Scenario& s) -> Scenario& { return s; }, sensors_table(),
                       "sonar and compass");
  t->add_get<Scenario>("servos", [](Scenario& s) -> Scenario& { return s; }, servos_table(),
                       "continuous-rotation wheel servos");
  t->add("controller", &Scenario::controller, controller_table(),
         "the paper's wall-following algorithm (section 4, Table 1)");
  t->add("sim", &Scenario::sim, sim_table(), "simulation timing and mode");
  t->rule_first("obstacles: at most " + std::to_string(L::kMaxTotalVertices) +
                    " vertices together (a circle counts 1)",
                check_vertex_total);
  t->rule("controller.goal point: the target centre within 16 m of the start in x and in y; "
          "half an encoder tick of wheel travel (pi wheel_radius / encoder_ticks_per_rev) in "
          "[0.0005, 64) mm",
          check_point_goal);
  t->rule("the robot footprint at the start keeps 1 mm from every obstacle and the arena; the "
          "target centre is outside every closed obstacle, off every wall and inside the arena",
          check_clearance);
  return t;
}

void check_clearance_arena(const Checker& c, const Scenario& s) {
  if (!s.arena.enabled) return;
  auto inside = [&](Vec2 p) {
    return p.x > s.arena.min.x && p.x < s.arena.max.x && p.y > s.arena.min.y &&
           p.y < s.arena.max.y;
  };
  if (!inside({s.start.x, s.start.y}))
    c.fail("start", "the start position (" + num(s.start.x) + ", " + num(s.start.y) +
                        ") is outside the arena");
  const double d = robot_distance_to_obstacle(s.start.x, s.start.y, deg2rad(s.start.heading_deg),
                                              s.robot, arena_as_wall(s.arena));
  if (!(d >= kStartClearance))
    c.fail("start", "the robot footprint at the start pose touches or crosses the arena "
                    "boundary (distance " + num(d) + " m)");
  if (!inside(s.target.center))
    c.fail("target", "the target centre " + pt(s.target.center) + " is outside the arena");
}

void check_clearance(const Checker& c, const std::string&, const Scenario& s) {
  const double th = deg2rad(s.start.heading_deg);
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string which = "obstacles[" + std::to_string(i) + "]";
    const double d = robot_distance_to_obstacle(s.start.x, s.start.y, th, s.robot, o);
    if (!(d >= kStartClearance))
      c.fail("start", "the robot footprint at the start pose (" + num(s.start.x) + ", " +
                          num(s.start.y) + ", " + num(s.start.heading_deg) +
                          " deg) is inside or touching " + which + " (distance " + num(d) +
                          " m)");
    if (obstacle_is_closed(o) && point_inside_obstacle(s.target.center, o))
      c.fail("target", "the target centre " + pt(s.target.center) + " is inside " + which);
    if (!obstacle_is_closed(o) && distance_to_obstacle(s.target.center, o) < 1e-9)
      c.fail("target",
             "the target centre " + pt(s.target.center) + " lies on the wall " + which);
  }
  check_clearance_arena(c, s);
}

}  // namespace

const Table<Scenario>& scenario_table() {
  static const std::shared_ptr<Table<Scenario>> t = build_scenario_table();
  return *t;
}

}  // namespace echorig::schema
