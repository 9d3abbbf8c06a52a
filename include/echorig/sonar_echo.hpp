// echorig echo model: what an SRF05 hears of a ping, target by target.
//
// The scene is reduced once to the features sonar distinguishes (Leonard &
// Durrant-Whyte 1992; Bozma & Kuc 1991): planes (segments), concave corners,
// convex edges/vertices, and circles. A ping of sensor tx heard by sensor rx
// (tx == rx for its own echo) yields candidate returns:
//   plane   specular: the mirror path tx -> Q -> rx, Q on the segment; heard
//           only while the path leaves tx and reaches rx within
//           specular_max_deg of their axes (the incidence rule);
//           amplitude sqrt(D(a_tx) D(a_rx)) * plane_range_m / (L / 2).
//   corner  a concave corner of 90 +- corner_tolerance_deg retro-reflects:
//           heard from anywhere inside its wedge, own ping only, range to the
//           corner point; amplitude corner_gain * D(a) * plane_range_m / r.
//   edge    a convex vertex (or a wall's end) diffracts in every direction
//           within +- edge_visibility_deg of its outward bisector;
//           amplitude sqrt(D(a_tx) D(a_rx)) * edge_range_m^2 / (r_tx r_rx).
//   circle  specular from the point nearest the sensor, own ping only;
//           amplitude D(a) * plane_range_m / r * sqrt(R / (R + r)).
// D(a) = exp(-ln 2 (a / (beam_deg / 2))^2) is the pulse-echo beam pattern
// (0.5 = -6 dB at half the beam width); L the path length; range = L / 2.
// Amplitudes are normalised so that 1 is the detection threshold. A return
// counts only if both legs of its path are clear of every other surface.
// The reading is the FIRST return (shortest range) at or above threshold and
// past the blanking range (min_echo_us): a weak near echo beats a strong far
// one. Pure functions on plain values; no Box2D.
#pragma once

#include <cstdint>
#include <vector>

#include "echorig/scenario.hpp"
#include "echorig/sonar.hpp"

namespace echorig {

enum class EchoTarget { Plane, Corner, Edge, Circle };

// A reflecting segment. `n` is the unit normal of its reflecting side; a
// two-sided segment (a wall) reflects on both.
struct EchoSegment {
  Vec2 a, b;
  Vec2 n;
  bool two_sided = false;
};
// A corner or an edge at `p`: `bisector` (unit) points into free space,
// `half_wedge` (rad) is half the free-space angle around it; seg1/seg2 are
// the segments meeting there (-1 for none).
struct EchoVertex {
  EchoTarget type = EchoTarget::Edge;
  Vec2 p;
  Vec2 bisector;
  double half_wedge = 0.0;
  double cos_half = 1.0;  // cos(half_wedge)
  int seg1 = -1, seg2 = -1;
};
struct EchoCircle {
  Vec2 c;
  double r = 0.0;
};
// The features of one outline: segments [seg_begin, seg_end) and vertices
// [vtx_begin, vtx_end), all within `radius` of `center`.
struct EchoOutline {
  Vec2 center;
  double radius = 0.0;
  size_t seg_begin = 0, seg_end = 0, vtx_begin = 0, vtx_end = 0;
};
struct SonarScene {
  std::vector<EchoSegment> segments;
  std::vector<EchoVertex> vertices;
  std::vector<EchoCircle> circles;
  std::vector<EchoOutline> outlines;  // empty: the model treats all as one
};
// Closed obstacles reflect outward; walls and the arena (if enabled) on
// both sides, so the inside of the arena's corners are concave corners.
SonarScene make_sonar_scene(const std::vector<Obstacle>& obstacles, const Arena& arena);

struct EchoReturn {
  EchoTarget type = EchoTarget::Plane;
  double range_m = 0.0;    // half the path length tx -> target -> rx
  double amplitude = 0.0;  // relative to the detection threshold
  Vec2 point;              // where the ping turned back
  bool crosstalk = false;  // another sensor's ping
};

// Pulse-echo beam factor D at `off_axis_rad` from the axis.
double echo_beam_factor(const SonarConfig& cfg, double off_axis_rad);

// Appends to `out` the returns `rx` hears of `tx`'s ping (pass the same pose
// for a sensor's own echo) whose amplitude is at least `min_amplitude`.
void echo_returns(const SonarConfig& cfg, const SonarScene& scene, const SonarPose& tx,
                  const SonarPose& rx, double min_amplitude, std::vector<EchoReturn>& out);

// Range (m) of the first heard return (amplitude >= 1, range at or beyond
// min_echo_us), or -1 if there is none.
double echo_first_range(const SonarConfig& cfg, const std::vector<EchoReturn>& returns);

// The reading of `rx` when the sensors `group` (poses, rx among them) fire
// together: its own returns plus, with cfg.crosstalk, the others' pings.
// `buf` receives the returns considered for the last sensor of the group.
double echo_group_range(const SonarConfig& cfg, const SonarScene& scene,
                        const std::vector<SonarPose>& group, size_t rx,
                        std::vector<EchoReturn>& buf);

// What one ping has already worked out about a vertex and one sensor
// (whichever sensor sends or hears): its beam factor toward the vertex and
// whether the legs sensor -> vertex and vertex -> sensor are clear.
struct EchoMemo {
  double beam = 0.0;
  bool has_beam = false;
  int8_t out = -1, in = -1;  // -1 not known yet, 0 blocked, 1 clear
};
// Per sensor, over the features of its mask: the least |side distance| of
// a segment and the least squared distance to a convex edge (bounds that
// let a pair of sensors skip features that cannot give a return).
struct EchoReach {
  double seg_d = 0.0, edge_q = 0.0, edge_r = 0.0;  // edge_r = sqrt(edge_q)
};

// Scratch space for SonarEcho::group_ranges (reused between pings).
struct EchoScratch {
  std::vector<EchoReturn> returns;
  std::vector<uint64_t> seg_ok, vtx_ok;  // bit sets, per sensor
  std::vector<EchoMemo> memo;            // per sensor, per vertex
  std::vector<EchoReach> reach;          // per sensor
};

// The model prepared once for a configuration and a scene (the free
// functions above build one per call). Immutable; thread-safe.
class SonarEcho {
 public:
  SonarEcho(const SonarConfig& cfg, SonarScene scene);
  struct View {
    Vec2 o;     // sensor position, m
    Vec2 axis;  // unit axis
  };
  static View view(const SonarPose& p);
  // Beams of half-angle acos(cos_half) from a and b overlap somewhere.
  static bool cones_meet(const View& a, const View& b, double cos_half);
  // Returns of tx's ping heard by rx (`self`: the same sensor) with
  // amplitude >= min_amp and range <= max_range, appended to `out`.
  // `Masks` (optional) says which features each end can take part in.
  struct Masks {
    const uint64_t *seg_tx, *seg_rx, *vtx_tx, *vtx_rx;  // bit sets
    bool beams_meet;  // the specular beams of tx and rx overlap
    bool vertices = true;  // false: no vertex can give a return
    EchoMemo *memo_tx = nullptr, *memo_rx = nullptr;  // per vertex, or none
  };
  void returns(const View& tx, const View& rx, bool self, double min_amp, double max_range,
               std::vector<EchoReturn>& out, const Masks* masks = nullptr) const;
  double first_range(const std::vector<EchoReturn>& returns) const;
  // The reading (range or -1) of every sensor of a group fired together, as
  // echo_group_range gives it for one.
  // `meet` (optional, from beams_meet) is for sensors rigidly mounted on one
  // body: whether two beams overlap does not change as the body moves.
  void group_ranges(const std::vector<View>& group, EchoScratch& scratch,
                    std::vector<double>& ranges, const std::vector<char>* meet = nullptr) const;
  // [tx * n + rx]: the specular beams of the two sensors overlap.
  std::vector<char> beams_meet(const std::vector<View>& group) const;
  const SonarScene& scene() const { return sc_; }

 private:
  double beam(double cos_off) const;
  double beam(double cos_off, EchoMemo* memo) const;
  double first_range(const EchoReturn* begin, const EchoReturn* end) const;
  void mask(const View& v, uint64_t* seg_ok, uint64_t* vtx_ok, EchoReach& reach) const;
  void mask_segments(const View& v, size_t begin, size_t end, uint64_t* seg_ok,
                     EchoReach& reach) const;
  void mask_vertices(const View& v, size_t begin, size_t end, uint64_t* vtx_ok,
                     EchoReach& reach) const;
  bool pair_masks(size_t k, size_t rx, bool beams, double max_range, EchoScratch& s,
                  Masks& m) const;
  void plane(size_t j, const View& tx, const View& rx, bool self, double min_amp, double max_range,
             std::vector<EchoReturn>& out) const;
  void vertex(const EchoVertex& v, const View& tx, const View& rx, bool self, double min_amp,
              double max_range, std::vector<EchoReturn>& out, EchoMemo* mt = nullptr,
              EchoMemo* mr = nullptr) const;
  void circle(size_t j, const View& tx, double min_amp, double max_range,
              std::vector<EchoReturn>& out) const;

  SonarConfig cfg_;
  SonarScene sc_;
  double cos_spec_, cos_vis_, corner_tol_, blank_m_;
};

// A firing schedule with no beam overlap between sensors of one group on
// the default mounts: each forward sensor with a rear side sensor of the
// other side, and the two front side sensors together.
std::vector<std::vector<int>> sonar_crosstalk_free_groups();

}  // namespace echorig
