// The echo model; see include/echorig/sonar_echo.hpp and docs/sonar.md.
#include "echorig/sonar_echo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "echorig/geometry.hpp"

namespace echorig {

namespace {

constexpr double kLn2 = 0.69314718055994530942;
// Joints straighter than this are no corner and no edge.
constexpr double kStraight = 1e-6;

Vec2 unit(Vec2 v) {
  const double n = norm(v);
  return n > 0.0 ? (1.0 / n) * v : Vec2{0.0, 0.0};
}
double angle_between(Vec2 a, Vec2 b) {
  return std::atan2(std::fabs(cross(a, b)), dot(a, b));
}

// ------------------------------------------------------------ scene building
void add_joint(SonarScene& sc, Vec2 p, Vec2 prev, Vec2 next, int s1, int s2, bool closed_ccw,
               bool two_sided) {
  const Vec2 u1 = unit(prev - p), u2 = unit(next - p);
  const double turn = cross(p - prev, next - p);
  const double gamma = angle_between(u1, u2);  // (0, pi): the angle between the faces
  if (std::fabs(std::sin(gamma)) < kStraight && dot(u1, u2) < 0.0) return;  // straight
  const Vec2 inner = unit(u1 + u2);  // bisector of the angle gamma
  EchoVertex corner{EchoTarget::Corner, p, inner, 0.5 * gamma, std::cos(0.5 * gamma), s1, s2};
  EchoVertex edge{EchoTarget::Edge, p, -1.0 * inner, kPi - 0.5 * gamma,
                  std::cos(kPi - 0.5 * gamma), s1, s2};
  if (two_sided) {
    sc.vertices.push_back(corner);
    sc.vertices.push_back(edge);
  } else if (closed_ccw) {
    // CCW ring: a left turn is a convex vertex (free space outside gamma).
    sc.vertices.push_back(turn > 0.0 ? edge : corner);
  }
}

void add_segment(SonarScene& sc, Vec2 a, Vec2 b, bool two_sided) {
  const Vec2 d = unit(b - a);
  sc.segments.push_back({a, b, {d.y, -d.x}, two_sided});  // right of a -> b
}

// A ring (closed) or polyline (open); closed one-sided rings must be CCW.
void add_outline(SonarScene& sc, std::vector<Vec2> pts, bool closed, bool two_sided) {
  if (closed && pts.size() > 3 && pts.front().x == pts.back().x && pts.front().y == pts.back().y)
    pts.pop_back();
  const size_t n = pts.size();
  if (n < 2) return;
  if (closed && !two_sided && polygon_signed_area(pts) < 0.0) std::reverse(pts.begin(), pts.end());
  const int base = static_cast<int>(sc.segments.size());
  EchoOutline ol;
  ol.seg_begin = sc.segments.size();
  ol.vtx_begin = sc.vertices.size();
  for (const Vec2& p : pts) ol.center = ol.center + p;
  ol.center = (1.0 / static_cast<double>(n)) * ol.center;
  for (const Vec2& p : pts) ol.radius = std::max(ol.radius, norm(p - ol.center));
  const size_t nseg = closed ? n : n - 1;
  for (size_t i = 0; i < nseg; ++i) add_segment(sc, pts[i], pts[(i + 1) % n], two_sided);
  auto seg = [&](size_t i) { return base + static_cast<int>(i % nseg); };
  for (size_t i = 0; i < n; ++i) {
    const bool end = !closed && (i == 0 || i + 1 == n);
    if (end) {
      const Vec2 out = unit(pts[i] - pts[i == 0 ? 1 : n - 2]);
      sc.vertices.push_back({EchoTarget::Edge, pts[i], out, kPi, -1.0, seg(i == 0 ? 0 : n - 2), -1});
      continue;
    }
    const size_t ip = (i + n - 1) % n, in = (i + 1) % n;
    add_joint(sc, pts[i], pts[ip], pts[in], seg(ip), seg(i), closed, two_sided);
  }
  ol.seg_end = sc.segments.size();
  ol.vtx_end = sc.vertices.size();
  sc.outlines.push_back(ol);
}

// ------------------------------------------------------------ beams
// Rays p + s d and q + t e (s, t >= 0) meet.
bool rays_meet(Vec2 p, Vec2 d, Vec2 q, Vec2 e) {
  const double den = cross(d, e);
  const Vec2 w = q - p;
  if (den == 0.0) return cross(w, d) == 0.0 && (dot(w, d) >= 0.0 || dot(w, e) <= 0.0);
  const double s = cross(w, e) / den, t = cross(w, d) / den;
  return s >= 0.0 && t >= 0.0;
}
Vec2 rotated(Vec2 u, double c, double s) { return {c * u.x - s * u.y, s * u.x + c * u.y}; }
bool in_cone(Vec2 x, const SonarEcho::View& v, double cos_half) {
  const Vec2 d = x - v.o;
  const double a = dot(d, v.axis);
  return a >= 0.0 && a * a >= cos_half * cos_half * dot(d, d);
}

}  // namespace

// Two beams of half-angle acos(cos_half) (< 90 deg) share a point: one apex
// inside the other beam, or two edge rays crossing. A specular path between
// two sensors needs a point inside both beams.
bool SonarEcho::cones_meet(const View& a, const View& b, double cos_half) {
  if (!(cos_half > 0.0)) return true;
  if (in_cone(a.o, b, cos_half) || in_cone(b.o, a, cos_half)) return true;
  const double sn = std::sqrt(std::max(0.0, 1.0 - cos_half * cos_half));
  const Vec2 a1 = rotated(a.axis, cos_half, sn), a2 = rotated(a.axis, cos_half, -sn);
  const Vec2 b1 = rotated(b.axis, cos_half, sn), b2 = rotated(b.axis, cos_half, -sn);
  return rays_meet(a.o, a1, b.o, b1) || rays_meet(a.o, a1, b.o, b2) ||
         rays_meet(a.o, a2, b.o, b1) || rays_meet(a.o, a2, b.o, b2);
}

namespace {

// ------------------------------------------------------------ visibility
bool blocked_by_circle(Vec2 p, Vec2 q, const EchoCircle& c) {
  return distance_point_segment(c.c, p, q) < c.r;
}

// True if the open path p -> q meets no surface except those skipped.
bool clear(const SonarScene& sc, Vec2 p, Vec2 q, int skip1, int skip2, int skip_circle) {
  for (size_t j = 0; j < sc.segments.size(); ++j) {
    const int jj = static_cast<int>(j);
    if (jj == skip1 || jj == skip2) continue;
    if (segments_intersect(p, q, sc.segments[j].a, sc.segments[j].b)) return false;
  }
  for (size_t j = 0; j < sc.circles.size(); ++j) {
    if (static_cast<int>(j) == skip_circle) continue;
    if (blocked_by_circle(p, q, sc.circles[j])) return false;
  }
  return true;
}

// clear(), remembered in *memo (when given) for the rest of the ping.
bool clear_memo(const SonarScene& sc, Vec2 p, Vec2 q, int skip1, int skip2, int8_t* memo) {
  if (!memo) return clear(sc, p, q, skip1, skip2, -1);
  if (*memo < 0) *memo = clear(sc, p, q, skip1, skip2, -1) ? 1 : 0;
  return *memo == 1;
}

}  // namespace

SonarScene make_sonar_scene(const std::vector<Obstacle>& obstacles, const Arena& arena) {
  SonarScene sc;
  for (const Obstacle& o : obstacles) {
    if (o.type == ObstacleType::Circle) {
      sc.circles.push_back({o.center, o.radius});
    } else if (o.type == ObstacleType::Wall) {
      const bool closed = o.points.size() > 3 && o.points.front().x == o.points.back().x &&
                          o.points.front().y == o.points.back().y;
      add_outline(sc, o.points, closed, true);
    } else {
      add_outline(sc, obstacle_outline(o), true, false);
    }
  }
  if (arena.enabled) add_outline(sc, arena_as_wall(arena).points, true, true);
  return sc;
}

double echo_beam_factor(const SonarConfig& cfg, double off_axis_rad) {
  const double half = 0.5 * deg2rad(cfg.beam_deg);
  if (!(half > 0.0)) return 0.0;
  const double x = off_axis_rad / half;
  return std::exp(-kLn2 * x * x);
}

SonarEcho::SonarEcho(const SonarConfig& cfg, SonarScene scene)
    : cfg_(cfg),
      sc_(std::move(scene)),
      cos_spec_(std::cos(deg2rad(cfg.specular_max_deg))),
      cos_vis_(std::cos(deg2rad(cfg.edge_visibility_deg))),
      corner_tol_(deg2rad(cfg.corner_tolerance_deg)),
      blank_m_(cfg.min_echo_us / cfg.us_per_cm / 100.0) {
  // Outlines must cover every feature once, in order; else one covers all.
  size_t seg = 0, vtx = 0;
  bool ok = true;
  for (const EchoOutline& o : sc_.outlines) {
    ok = ok && o.seg_begin == seg && o.vtx_begin == vtx && o.seg_end >= seg && o.vtx_end >= vtx &&
         std::isfinite(o.center.x) && std::isfinite(o.center.y) && o.radius >= 0.0;
    seg = o.seg_end;
    vtx = o.vtx_end;
  }
  if (!ok || seg != sc_.segments.size() || vtx != sc_.vertices.size()) {
    sc_.outlines.assign(1, EchoOutline{{0.0, 0.0}, std::numeric_limits<double>::infinity(), 0,
                                       sc_.segments.size(), 0, sc_.vertices.size()});
  }
}

SonarEcho::View SonarEcho::view(const SonarPose& p) {
  return {p.origin, {std::cos(p.angle), std::sin(p.angle)}};
}

double SonarEcho::beam(double cos_off) const {
  return echo_beam_factor(cfg_, std::acos(std::clamp(cos_off, -1.0, 1.0)));
}

double SonarEcho::beam(double cos_off, EchoMemo* memo) const {
  if (!memo) return beam(cos_off);
  if (!memo->has_beam) {
    memo->beam = beam(cos_off);
    memo->has_beam = true;
  }
  return memo->beam;
}

// Specular: the mirror path tx -> Q -> rx off segment j.
void SonarEcho::plane(size_t j, const View& tx, const View& rx, bool self, double min_amp,
                      double max_range, std::vector<EchoReturn>& out) const {
  const EchoSegment& s = sc_.segments[j];
  const double da = dot(tx.o - s.a, s.n), db = self ? da : dot(rx.o - s.a, s.n);
  if (da == 0.0 || db == 0.0 || (da > 0.0) != (db > 0.0)) return;  // not one side
  if (!s.two_sided && da < 0.0) return;                             // behind the face
  if (0.5 * (std::fabs(da) + std::fabs(db)) > max_range) return;    // later than the best
  const Vec2 mirror = tx.o - (2.0 * da) * s.n;
  const Vec2 q = mirror + (std::fabs(da) / (std::fabs(da) + std::fabs(db))) * (rx.o - mirror);
  // The incidence rule, on squares first (cos a >= c  <=>  d >= c |v|).
  const Vec2 qt = q - tx.o, qr = q - rx.o;
  const double dt = dot(tx.axis, qt), dr = self ? dt : dot(rx.axis, qr);
  const double c2 = cos_spec_ * cos_spec_ * (cos_spec_ > 0.0 ? 1.0 : -1.0);
  if (dt <= 0.0 || dr <= 0.0 || dt * dt < c2 * dot(qt, qt) || dr * dr < c2 * dot(qr, qr)) return;
  const Vec2 ab = s.b - s.a;
  const double t = dot(q - s.a, ab) / dot(ab, ab);
  if (!(t > 0.0 && t < 1.0)) return;  // the end points are edges
  const double half_path = 0.5 * norm(rx.o - mirror);
  if (!(half_path > 0.0) || half_path > max_range || half_path * min_amp > cfg_.plane_range_m)
    return;
  const double ct = dt / norm(qt), cr = self ? ct : dr / norm(qr);
  if (ct < cos_spec_ || cr < cos_spec_) return;
  const double bt = beam(ct), amp = std::sqrt(bt * (self ? bt : beam(cr))) *
                                    cfg_.plane_range_m / half_path;
  if (!(amp >= min_amp) || !(amp > 0.0)) return;
  const int jj = static_cast<int>(j);
  if (!clear(sc_, tx.o, q, jj, -1, -1) || (!self && !clear(sc_, q, rx.o, jj, -1, -1))) return;
  out.push_back({EchoTarget::Plane, half_path, amp, q, !self});
}

// Corners retro-reflect (own ping only); edges diffract toward any sensor.
// mt, mr: what this ping knows of the vertex and tx, rx (or nothing).
void SonarEcho::vertex(const EchoVertex& v, const View& tx, const View& rx, bool self,
                       double min_amp, double max_range, std::vector<EchoReturn>& out,
                       EchoMemo* mt, EchoMemo* mr) const {
  const bool corner = v.type == EchoTarget::Corner;
  if (corner && (!self || std::fabs(2.0 * v.half_wedge - 0.5 * kPi) > corner_tol_)) return;
  const Vec2 to_tx = tx.o - v.p, to_rx = rx.o - v.p;
  const double gain = corner ? cfg_.corner_gain * cfg_.plane_range_m : cfg_.edge_range_m * cfg_.edge_range_m;
  const double q_tx = dot(to_tx, to_tx), q_rx = self ? q_tx : dot(to_rx, to_rx);
  // Too far to be heard whatever the beam (amplitude <= gain / r or / r r).
  if ((corner ? q_tx : q_tx * q_rx) * min_amp * min_amp > gain * gain) return;
  // Inside the corner's wedge, or within the edge's visibility around its
  // outward bisector (cosines: "angle < limit" is "cos > cos limit").
  const double vis = corner ? v.cos_half : std::max(v.cos_half, cos_vis_);
  if (vis >= 0.0 && !(dot(v.bisector, to_tx) > 0.0 && dot(v.bisector, to_rx) > 0.0)) return;
  const double r_tx = std::sqrt(q_tx), r_rx = self ? r_tx : std::sqrt(q_rx);
  if (!(r_tx > 0.0) || !(r_rx > 0.0) || 0.5 * (r_tx + r_rx) > max_range) return;

  if (!(dot(v.bisector, to_tx) > vis * r_tx) || !(dot(v.bisector, to_rx) > vis * r_rx)) return;
  const double ct = -dot(tx.axis, to_tx) / r_tx, cr = self ? ct : -dot(rx.axis, to_rx) / r_rx;
  if (ct <= 0.0 || cr <= 0.0) return;  // behind a transducer
  const double bt = beam(ct, mt);
  const double amp = corner ? gain * bt / r_tx : std::sqrt(bt * (self ? bt : beam(cr, mr))) * gain / (r_tx * r_rx);
  if (!(amp >= min_amp) || !(amp > 0.0)) return;
  if (!clear_memo(sc_, tx.o, v.p, v.seg1, v.seg2, mt ? &mt->out : nullptr) ||
      (!self && !clear_memo(sc_, v.p, rx.o, v.seg1, v.seg2, mr ? &mr->in : nullptr)))
    return;
  out.push_back({v.type, 0.5 * (r_tx + r_rx), amp, v.p, !self});
}

// Specular from the nearest point (own ping only: the bistatic glint point
// of a circle is not modelled).
void SonarEcho::circle(size_t j, const View& tx, double min_amp, double max_range,
                       std::vector<EchoReturn>& out) const {
  const EchoCircle& c = sc_.circles[j];
  const Vec2 to_c = c.c - tx.o;
  const double dc = norm(to_c);
  if (!(dc > c.r)) return;
  const double r = dc - c.r;
  if (r > max_range || r * min_amp > cfg_.plane_range_m) return;
  const double ct = dot(tx.axis, to_c) / dc;
  if (ct < cos_spec_) return;
  const double amp = beam(ct) * cfg_.plane_range_m / r * std::sqrt(c.r / (c.r + r));
  if (!(amp >= min_amp) || !(amp > 0.0)) return;
  const Vec2 q = tx.o + (r / dc) * to_c;
  if (!clear(sc_, tx.o, q, -1, -1, static_cast<int>(j))) return;
  out.push_back({EchoTarget::Circle, r, amp, q, false});
}

namespace {
// Calls f(j) for every j set in both bit sets of `words` words.
template <typename F>
void for_both(const uint64_t* a, const uint64_t* b, size_t words, F&& f) {
  for (size_t w = 0; w < words; ++w) {
    for (uint64_t bits = a[w] & b[w]; bits != 0; bits &= bits - 1)
      f(w * 64 + static_cast<size_t>(__builtin_ctzll(bits)));
  }
}
size_t words_for(size_t n) { return (n + 63) / 64; }
}  // namespace

void SonarEcho::returns(const View& tx, const View& rx, bool self, double min_amp,
                        double max_range, std::vector<EchoReturn>& out, const Masks* m) const {
  const size_t ns = sc_.segments.size(), nv = sc_.vertices.size();
  if (!m) {
    if (self || cones_meet(tx, rx, cos_spec_))
      for (size_t j = 0; j < ns; ++j) plane(j, tx, rx, self, min_amp, max_range, out);
    for (size_t j = 0; j < nv; ++j) vertex(sc_.vertices[j], tx, rx, self, min_amp, max_range, out);
  } else {
    if (self || m->beams_meet)
      for_both(m->seg_tx, m->seg_rx, words_for(ns),
               [&](size_t j) { plane(j, tx, rx, self, min_amp, max_range, out); });
    if (m->vertices)
      for_both(m->vtx_tx, m->vtx_rx, words_for(nv), [&](size_t j) {
        vertex(sc_.vertices[j], tx, rx, self, min_amp, max_range, out,
               m->memo_tx ? m->memo_tx + j : nullptr, m->memo_rx ? m->memo_rx + j : nullptr);
      });
  }
  if (self)
    for (size_t j = 0; j < sc_.circles.size(); ++j) circle(j, tx, min_amp, max_range, out);
}

// Features a sensor can take part in at all, whatever the other end of the
// path: a segment with its reflecting side toward the sensor and some of it
// ahead; a vertex ahead and visible from the sensor. One bit per feature;
// `reach` gets the least |side distance| and squared edge distance over the
// marked ones.
void SonarEcho::mask(const View& v, uint64_t* seg_ok, uint64_t* vtx_ok, EchoReach& reach) const {
  reach.seg_d = reach.edge_q = std::numeric_limits<double>::infinity();
  for (const EchoOutline& o : sc_.outlines) {
    // Wholly behind the sensor (by more than rounding): nothing of it is ahead.
    if (dot(v.axis, o.center - v.o) + o.radius < -1e-9) continue;
    mask_segments(v, o.seg_begin, o.seg_end, seg_ok, reach);
    mask_vertices(v, o.vtx_begin, o.vtx_end, vtx_ok, reach);
  }
  reach.edge_r = std::sqrt(reach.edge_q);
}

void SonarEcho::mask_segments(const View& v, size_t begin, size_t end, uint64_t* seg_ok,
                              EchoReach& reach) const {
  for (size_t j = begin; j < end; ++j) {
    const EchoSegment& s = sc_.segments[j];
    const double d = dot(v.o - s.a, s.n);
    // Cheapest tests first; each is pure, so the order changes no result.
    if (!(s.two_sided ? d != 0.0 : d > 0.0) || !(std::fabs(d) <= 2.0 * cfg_.plane_range_m))
      continue;
    if (dot(v.axis, s.a - v.o) > 0.0 || dot(v.axis, s.b - v.o) > 0.0) {
      seg_ok[j / 64] |= uint64_t{1} << (j % 64);
      reach.seg_d = std::min(reach.seg_d, std::fabs(d));
    }
  }
}

void SonarEcho::mask_vertices(const View& v, size_t begin, size_t end, uint64_t* vtx_ok,
                              EchoReach& reach) const {
  for (size_t j = begin; j < end; ++j) {
    const EchoVertex& x = sc_.vertices[j];
    const Vec2 to = v.o - x.p;
    if (!(dot(v.axis, to) < 0.0)) continue;  // behind the sensor
    const double vis = x.type == EchoTarget::Corner ? x.cos_half : std::max(x.cos_half, cos_vis_);
    const double b = dot(x.bisector, to);
    const bool seen = vis < 0.0 ? b > vis * norm(to) : b > 0.0 && b * b > vis * vis * dot(to, to);
    if (!seen) continue;
    vtx_ok[j / 64] |= uint64_t{1} << (j % 64);
    if (x.type == EchoTarget::Edge) reach.edge_q = std::min(reach.edge_q, dot(to, to));
  }
}

std::vector<char> SonarEcho::beams_meet(const std::vector<View>& group) const {
  const size_t n = group.size();
  std::vector<char> out(n * n, 1);
  for (size_t a = 0; a < n; ++a)
    for (size_t b = 0; b < n; ++b)
      if (a != b) out[a * n + b] = cones_meet(group[a], group[b], cos_spec_);
  return out;
}

// The masks of k's ping heard by rx (amplitude threshold 1), or false when
// nothing of it can be heard within max_range: plane() rejects a segment
// whose two side distances average beyond max_range, vertex() an edge whose
// squared distances multiply beyond the edge gain squared or whose distances
// average beyond max_range (a cross-talk corner never answers), and the
// sensors' least values bound those of every common feature (rounding is
// monotone, so the bounds hold for the computed values too).
inline bool SonarEcho::pair_masks(size_t k, size_t rx, bool beams, double max_range,
                                  EchoScratch& s, Masks& m) const {
  const EchoReach& a = s.reach[k];
  const EchoReach& b = s.reach[rx];
  const double gain = cfg_.edge_range_m * cfg_.edge_range_m;
  const bool planes = beams && !(0.5 * (a.seg_d + b.seg_d) > max_range);
  const bool edges = !(a.edge_q * b.edge_q > gain * gain) &&
                     !(0.5 * (a.edge_r + b.edge_r) > max_range);
  if (!planes && !edges) return false;
  const size_t ws = words_for(sc_.segments.size()), wv = words_for(sc_.vertices.size());
  const size_t nv = sc_.vertices.size();
  m.seg_tx = s.seg_ok.data() + k * ws;
  m.seg_rx = s.seg_ok.data() + rx * ws;
  m.vtx_tx = s.vtx_ok.data() + k * wv;
  m.vtx_rx = s.vtx_ok.data() + rx * wv;
  m.beams_meet = planes;
  m.vertices = edges;
  m.memo_tx = s.memo.data() + k * nv;
  m.memo_rx = s.memo.data() + rx * nv;
  return true;
}

void SonarEcho::group_ranges(const std::vector<View>& group, EchoScratch& s,
                             std::vector<double>& ranges, const std::vector<char>* meet) const {
  const size_t n = group.size(), ns = sc_.segments.size(), nv = sc_.vertices.size();
  const size_t ws = words_for(ns), wv = words_for(nv);
  s.seg_ok.assign(n * ws + 1, 0);
  s.vtx_ok.assign(n * wv + 1, 0);
  s.memo.assign(n * nv + 1, EchoMemo{});
  s.reach.resize(n);
  for (size_t k = 0; k < n; ++k)
    mask(group[k], s.seg_ok.data() + k * ws, s.vtx_ok.data() + k * wv, s.reach[k]);
  ranges.assign(n, -1.0);
  const bool have_meet = meet && meet->size() == n * n;
  for (size_t rx = 0; rx < n; ++rx) {
    s.returns.clear();
    const Masks own{s.seg_ok.data() + rx * ws, s.seg_ok.data() + rx * ws,
                    s.vtx_ok.data() + rx * wv, s.vtx_ok.data() + rx * wv, true, true,
                    s.memo.data() + rx * nv, s.memo.data() + rx * nv};
    returns(group[rx], group[rx], true, 1.0, kFarDistance, s.returns, &own);
    double best = first_range(s.returns);
    for (size_t k = 0; cfg_.crosstalk && k < n; ++k) {
      if (k == rx) continue;
      // Returns beyond the best one so far cannot be first: skip them early.
      const bool beams = have_meet ? (*meet)[k * n + rx] != 0
                                   : cones_meet(group[k], group[rx], cos_spec_);
      const double max_range = best < 0.0 ? kFarDistance : best;
      Masks m;
      if (!pair_masks(k, rx, beams, max_range, s, m)) continue;
      const size_t from = s.returns.size();
      returns(group[k], group[rx], false, 1.0, max_range, s.returns, &m);
      const double b = first_range(s.returns.data() + from, s.returns.data() + s.returns.size());
      if (b >= 0.0 && (best < 0.0 || b < best)) best = b;
    }
    ranges[rx] = best;
  }
}

double SonarEcho::first_range(const std::vector<EchoReturn>& returns) const {
  return first_range(returns.data(), returns.data() + returns.size());
}

double SonarEcho::first_range(const EchoReturn* begin, const EchoReturn* end) const {
  double best = -1.0;
  for (const EchoReturn* r = begin; r != end; ++r) {
    if (!(r->amplitude >= 1.0) || r->range_m < blank_m_) continue;
    if (best < 0.0 || r->range_m < best) best = r->range_m;
  }
  return best;
}

void echo_returns(const SonarConfig& cfg, const SonarScene& scene, const SonarPose& tx,
                  const SonarPose& rx, double min_amplitude, std::vector<EchoReturn>& out) {
  const bool self = tx.origin.x == rx.origin.x && tx.origin.y == rx.origin.y && tx.angle == rx.angle;
  const SonarEcho m(cfg, scene);
  m.returns(SonarEcho::view(tx), SonarEcho::view(rx), self, min_amplitude, kFarDistance, out);
}

double echo_first_range(const SonarConfig& cfg, const std::vector<EchoReturn>& returns) {
  return SonarEcho(cfg, SonarScene{}).first_range(returns);
}

double echo_group_range(const SonarConfig& cfg, const SonarScene& scene,
                        const std::vector<SonarPose>& group, size_t rx,
                        std::vector<EchoReturn>& buf) {
  if (rx >= group.size()) return -1.0;
  const SonarEcho m(cfg, scene);
  std::vector<SonarEcho::View> views;
  for (const SonarPose& p : group) views.push_back(SonarEcho::view(p));
  EchoScratch s;
  std::vector<double> ranges;
  m.group_ranges(views, s, ranges);
  buf = s.returns;
  return ranges[rx];
}

std::vector<std::vector<int>> sonar_crosstalk_free_groups() { return {{0, 4}, {1, 5}, {2, 3}}; }

}  // namespace echorig
