// Box2D's ray test against one static fixture, split the way a sonar scan
// uses it: every ray of a scan starts at the same point, so what depends on
// the start alone (the start in the shape's frame, each polygon face's
// distance from it) is computed once per scan and only the rest per ray.
// The float operations are b2Fixture::RayCast's (b2PolygonShape's face
// clipping), in the same order, so fraction and normal are Box2D's bit for
// bit (tests/core/test_box2d_ray.cpp checks this against Box2D itself);
// shapes other than polygons are handed to b2Fixture::RayCast unchanged.
// Internal to echorig::core (world.cpp); not installed.
#pragma once

#include <box2d/box2d.h>

namespace echorig::detail {

// A fixture of a static body, as a ray target. Static bodies never move,
// so the transform and the box (all children's AABBs combined) are taken
// once, when the world is built.
struct RayTarget {
  const b2Fixture* fixture = nullptr;
  const b2PolygonShape* polygon = nullptr;  // null: not a polygon, Box2D casts
  b2Transform xf;
  b2AABB box;
};

RayTarget make_ray_target(const b2Fixture* fixture);

// One target for the rays from one start point p1 (world frame).
class ScanTarget {
 public:
  void start(const RayTarget& target, const b2Vec2& p1);
  const b2AABB& box() const { return t_->box; }
  // The hit of p1 -> p2 nearest to p1 (over all children) that is no
  // farther than max_fraction, as Box2D reports it; false if none.
  bool cast(const b2Vec2& p2, float max_fraction, float& fraction, b2Vec2& normal) const {
    return t_->polygon ? cast_polygon(p2, max_fraction, fraction, normal)
                       : cast_other(p2, max_fraction, fraction, normal);
  }

 private:
  bool cast_polygon(const b2Vec2& p2, float max_fraction, float& fraction, b2Vec2& normal) const;
  bool cast_other(const b2Vec2& p2, float max_fraction, float& fraction, b2Vec2& normal) const;

  const RayTarget* t_ = nullptr;
  b2Vec2 p1_world_{0.0f, 0.0f};
  b2Vec2 p1_{0.0f, 0.0f};                // p1 in the shape's frame
  float numerator_[b2_maxPolygonVertices]{};  // face i's normal . (vertex i - p1)
};

// The segment p1 + f (p2 - p1), f in [0, max_fraction], clipped against
// each face's half-plane: it enters the polygon at the largest entering
// fraction if that stays below the smallest leaving one. A face parallel to
// the ray with p1 outside it means a miss; a start inside the polygon
// (no entering face) is no hit.
inline bool ScanTarget::cast_polygon(const b2Vec2& p2, float max_fraction, float& fraction,
                                     b2Vec2& normal) const {
  const b2PolygonShape& poly = *t_->polygon;
  const b2Vec2 d = b2MulT(t_->xf.q, p2 - t_->xf.p) - p1_;
  float lower = 0.0f, upper = max_fraction;
  int32 entered = -1;
  for (int32 i = 0; i < poly.m_count; ++i) {
    const float num = numerator_[i];
    const float den = b2Dot(poly.m_normals[i], d);
    // Box2D tests den == 0 first; the three cases exclude each other (and
    // a NaN takes none), so testing the common ones first is the same.
    if (den < 0.0f) {
      if (num < lower * den) {
        lower = num / den;
        entered = i;
      }
    } else if (den > 0.0f) {
      if (num < upper * den) upper = num / den;
    } else if (den == 0.0f && num < 0.0f) {
      return false;
    }
    if (upper < lower) return false;
  }
  if (entered < 0) return false;
  fraction = lower;
  normal = b2Mul(t_->xf.q, poly.m_normals[entered]);
  return true;
}

}  // namespace echorig::detail
