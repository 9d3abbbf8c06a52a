// See box2d_ray.hpp.
#include "box2d_ray.hpp"

namespace echorig::detail {

RayTarget make_ray_target(const b2Fixture* fixture) {
  RayTarget t;
  t.fixture = fixture;
  if (fixture->GetType() == b2Shape::e_polygon)
    t.polygon = static_cast<const b2PolygonShape*>(fixture->GetShape());
  t.xf = fixture->GetBody()->GetTransform();
  t.box = fixture->GetAABB(0);
  for (int32 child = 1; child < fixture->GetShape()->GetChildCount(); ++child)
    t.box.Combine(fixture->GetAABB(child));
  return t;
}

void ScanTarget::start(const RayTarget& target, const b2Vec2& p1) {
  t_ = &target;
  p1_world_ = p1;
  const b2PolygonShape* poly = target.polygon;
  if (!poly) return;
  p1_ = b2MulT(target.xf.q, p1 - target.xf.p);
  for (int32 i = 0; i < poly->m_count; ++i)
    numerator_[i] = b2Dot(poly->m_normals[i], poly->m_vertices[i] - p1_);
}

bool ScanTarget::cast_other(const b2Vec2& p2, float max_fraction, float& fraction,
                            b2Vec2& normal) const {
  b2RayCastInput in;
  in.p1 = p1_world_;
  in.p2 = p2;
  in.maxFraction = max_fraction;
  bool hit = false;
  const int32 children = t_->fixture->GetShape()->GetChildCount();
  for (int32 child = 0; child < children; ++child) {
    b2RayCastOutput out;
    if (!t_->fixture->RayCast(&out, in, child)) continue;
    hit = true;
    in.maxFraction = out.fraction;
    fraction = out.fraction;
    normal = out.normal;
  }
  return hit;
}

}  // namespace echorig::detail
