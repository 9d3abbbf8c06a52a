// The sonar scan's split Box2D ray test (src/core/box2d_ray.hpp) against
// Box2D's own b2Fixture::RayCast: the same hit or miss, and bit for bit the
// same fraction and normal, for many rays from many start points, against
// polygons on moved and rotated bodies, edges and circles, with clip
// fractions below 1 and rays parallel to faces.
#include <gtest/gtest.h>

#include <box2d/box2d.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "box2d_ray.hpp"

using echorig::detail::make_ray_target;
using echorig::detail::RayTarget;
using echorig::detail::ScanTarget;

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Box2D's nearest hit over all children, as World used to ask for it.
bool box2d_cast(const b2Fixture* f, b2Vec2 p1, b2Vec2 p2, float max_fraction, float& fraction,
                b2Vec2& normal) {
  b2RayCastInput in;
  in.p1 = p1;
  in.p2 = p2;
  in.maxFraction = max_fraction;
  bool hit = false;
  for (int32 child = 0; child < f->GetShape()->GetChildCount(); ++child) {
    b2RayCastOutput out;
    if (!f->RayCast(&out, in, child)) continue;
    hit = true;
    in.maxFraction = out.fraction;
    fraction = out.fraction;
    normal = out.normal;
  }
  return hit;
}

class Box2dRay : public ::testing::Test {
 protected:
  void SetUp() override {
    add_polygon(regular(6, 5.0f), {0.0f, 0.0f}, 0.0f);    // the paper's hexagon, units
    add_polygon(regular(3, 2.0f), {9.0f, 3.0f}, 0.7f);    // moved and rotated body
    add_polygon(box(1.5f, 0.5f), {-8.0f, -4.0f}, 0.0f);   // faces parallel to axis rays
    add_polygon(regular(8, 1.2f), {-3.0f, 9.0f}, -2.1f);
    b2EdgeShape e;
    e.SetTwoSided({-12.0f, -10.0f}, {12.0f, -9.0f});
    add(e, {0.0f, 0.0f}, 0.0f);
    b2CircleShape c;
    c.m_p = {1.0f, 0.5f};
    c.m_radius = 1.5f;
    add(c, {6.0f, -6.0f}, 0.3f);
    for (const b2Fixture* f : fixtures_) targets_.push_back(make_ray_target(f));
  }

  static std::vector<b2Vec2> regular(int n, float r) {
    std::vector<b2Vec2> v;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n + 0.1;
      v.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a))});
    }
    return v;
  }
  static std::vector<b2Vec2> box(float hx, float hy) {
    return {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  }
  void add_polygon(const std::vector<b2Vec2>& v, b2Vec2 at, float angle) {
    b2PolygonShape p;
    p.Set(v.data(), static_cast<int32>(v.size()));
    add(p, at, angle);
  }
  void add(const b2Shape& shape, b2Vec2 at, float angle) {
    b2BodyDef bd;
    bd.type = b2_staticBody;
    bd.position = at;
    bd.angle = angle;
    b2FixtureDef fd;
    fd.shape = &shape;
    fixtures_.push_back(world_.CreateBody(&bd)->CreateFixture(&fd));
  }

  b2World world_{b2Vec2(0.0f, 0.0f)};
  std::vector<const b2Fixture*> fixtures_;
  std::vector<RayTarget> targets_;
};

TEST_F(Box2dRay, TargetsKeepTheFixtureBoxAndKnowPolygons) {
  ASSERT_EQ(targets_.size(), 6u);
  for (size_t i = 0; i < targets_.size(); ++i) {
    EXPECT_EQ(targets_[i].polygon != nullptr, i < 4) << i;
    const b2AABB& box = fixtures_[i]->GetAABB(0);
    EXPECT_TRUE(same_bits(targets_[i].box.lowerBound.x, box.lowerBound.x)) << i;
    EXPECT_TRUE(same_bits(targets_[i].box.upperBound.y, box.upperBound.y)) << i;
  }
}

TEST_F(Box2dRay, EveryRayGivesBox2dsHitBitForBit) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<float> pos(-14.0f, 14.0f), len(0.5f, 40.0f), ang(-3.2f, 3.2f);
  std::uniform_real_distribution<float> clip(0.05f, 1.0f);
  int hits = 0, misses = 0, clipped_hits = 0;
  for (int start = 0; start < 400; ++start) {
    const b2Vec2 p1(pos(rng), pos(rng));
    for (size_t t = 0; t < targets_.size(); ++t) {
      ScanTarget scan;
      scan.start(targets_[t], p1);
      for (int ray = 0; ray < 60; ++ray) {
        const float a = ang(rng), l = len(rng);
        b2Vec2 p2(p1.x + l * std::cos(a), p1.y + l * std::sin(a));
        if (ray % 10 == 0) p2 = b2Vec2(p1.x + l, p1.y);  // parallel to the box's faces
        if (ray % 10 == 1) p2 = b2Vec2(p1.x, p1.y - l);
        const float max_fraction = ray % 3 == 0 ? clip(rng) : 1.0f;
        float f_ref = -1.0f, f = -1.0f;
        b2Vec2 n_ref(0.0f, 0.0f), n(0.0f, 0.0f);
        const bool ref = box2d_cast(fixtures_[t], p1, p2, max_fraction, f_ref, n_ref);
        const bool got = scan.cast(p2, max_fraction, f, n);
        ASSERT_EQ(got, ref) << "target " << t << " start " << start << " ray " << ray;
        if (!ref) {
          ++misses;
          continue;
        }
        ++hits;
        if (max_fraction < 1.0f) ++clipped_hits;
        ASSERT_TRUE(same_bits(f, f_ref)) << f << " vs " << f_ref;
        ASSERT_TRUE(same_bits(n.x, n_ref.x) && same_bits(n.y, n_ref.y));
      }
    }
  }
  // Both outcomes, and clipped hits, were exercised in quantity.
  EXPECT_GT(hits, 5000);
  EXPECT_GT(misses, 5000);
  EXPECT_GT(clipped_hits, 500);
}

TEST_F(Box2dRay, StartInsideAPolygonIsNoHitAsInBox2d) {
  ScanTarget scan;
  scan.start(targets_[0], b2Vec2(0.5f, -0.3f));  // inside the hexagon
  float f = -1.0f;
  b2Vec2 n(0.0f, 0.0f);
  EXPECT_FALSE(scan.cast(b2Vec2(30.0f, 2.0f), 1.0f, f, n));
  EXPECT_FALSE(box2d_cast(fixtures_[0], b2Vec2(0.5f, -0.3f), b2Vec2(30.0f, 2.0f), 1.0f, f, n));
}

}  // namespace
