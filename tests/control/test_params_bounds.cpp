// wf_params_check reads its ranges from a table: each documented bound
// (params_bounds.hpp) is accepted and one past it refused with its code, in
// every goal mode; and the table gives what the compare chain it replaced
// gave (kept here as the oracle) on random parameter sets with several
// fields near or past their bounds at once, so the order of the checks (the
// first failing field names the error) is the old one too.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "params_bounds.hpp"

namespace {

// The check as a compare chain per field (oracle), as it was before the
// table (with align_spin_mm, checked since); WF_POINT_GOAL = 1 as in the
// host core.
int chain_curve_ok(const wf_curve_t* c) {
  if (c->n < 2 || c->n > WF_CURVE_MAX) return 0;
  for (int i = 0; i < c->n; ++i) {
    if (c->pulse_us[i] < 500u || c->pulse_us[i] > 2500u) return 0;
    if (i > 0 && c->wheel_mrad_s[i] <= c->wheel_mrad_s[i - 1]) return 0;
  }
  return 1;
}

bool speed_ok(int16_t v, int16_t lo) { return v >= lo && v <= 10000; }

int chain_extra_check(const wf_params_t* p) {
  if (p->gate_mm > 4000u || p->align_fallback_ddeg > 1800u || p->front_guard_mm > 4000u ||
      p->blind_arc_mm > 1000u || p->side_guard_mm > 4000u || p->align_spin_mm > 4000u)
    return WF_EPARAM_DISTANCE;
  if (p->blind_v2_mrad_s > 10000u) return WF_EPARAM_SPEED;
  if (p->goal > WF_GOAL_LINE) return WF_EPARAM_GOAL;
  if (!speed_ok(p->turn_v2_mrad_s, 1)) return WF_EPARAM_SPEED;
  if (p->lost_leave > 1u || p->loop_leave > 1u || p->leave_spin > 1u) return WF_EPARAM_SWITCH;
  if (p->goal == WF_GOAL_AREA) return WF_OK;
  if (p->goal == WF_GOAL_LINE) return p->half_tick_q10 < 1u ? WF_EPARAM_GEOMETRY : WF_OK;
  if (p->tolerance_mm < 1u || p->tolerance_mm > 2000u) return WF_EPARAM_GOAL;
  if (p->target_x_mm < -WF_POINT_MAX_MM || p->target_x_mm > WF_POINT_MAX_MM ||
      p->target_y_mm < -WF_POINT_MAX_MM || p->target_y_mm > WF_POINT_MAX_MM)
    return WF_EPARAM_GOAL;
  if (p->half_tick_q10 < 1u) return WF_EPARAM_GEOMETRY;
  return WF_OK;
}

int chain_check(const wf_params_t* p) {
  if (p->wall_side != WF_SIDE_RIGHT && p->wall_side != WF_SIDE_LEFT) return WF_EPARAM_SIDE;
  if (p->target_az_ddeg >= 3600u || p->leave_window_ddeg > 450u || p->scan_ddeg > 900u ||
      p->guard_turn_ddeg > 1800u)
    return WF_EPARAM_AZIMUTH;
  if (p->echo_us_per_cm < 1u || p->echo_us_per_cm > 1000u) return WF_EPARAM_DISTANCE;
  if (p->safe_D_mm < 1u || p->safe_D_mm > 4000u) return WF_EPARAM_DISTANCE;
  if (p->d_mm < 1u || p->d_mm > 2000u) return WF_EPARAM_DISTANCE;
  for (const int32_t k : {p->kp1_q16, p->kd1_q16, p->kp2_q16, p->kd2_q16})
    if (k < 0 || k > WF_GAIN_MAX_Q16) return WF_EPARAM_GAIN;
  if (!speed_ok(p->step1_v1_mrad_s, 1) || !speed_ok(p->step2_v1_mrad_s, 0) ||
      !speed_ok(p->step2_v2_mrad_s, 1) || !speed_ok(p->step3_v1_mrad_s, 1) ||
      !speed_ok(p->v2_limit_mrad_s, 1))
    return WF_EPARAM_SPEED;
  if (p->wheel_radius_um < 1000u || p->half_track_um < 1000u) return WF_EPARAM_GEOMETRY;
  if (!chain_curve_ok(&p->left) || !chain_curve_ok(&p->right)) return WF_EPARAM_CURVE;
  return chain_extra_check(p);
}

}  // namespace

TEST(CoreParamsBounds, EachBoundAcceptedAndOnePastItRefused) {
  const auto cases = echorig::testing::params_bound_cases();
  ASSERT_GT(cases.size(), 300u);
  for (const auto& c : cases) {
    EXPECT_EQ(wf_params_check(&c.params), c.expect) << c.what;
    EXPECT_EQ(chain_check(&c.params), c.expect) << c.what << " (oracle)";
  }
}

// Every case of params_bound_cases, then 2 to 5 of its fields (or a curve
// knot) moved to another case's value of that field: several failing
// fields at once, in every goal mode.
TEST(CoreParamsBounds, TableEqualsTheCompareChainWithSeveralFieldsOut) {
  const auto cases = echorig::testing::params_bound_cases();
  std::mt19937_64 g(162);
  std::uniform_int_distribution<size_t> pick(0, cases.size() - 1);
  wf_params_t def;
  wf_params_default(&def);
  int refused = 0;
  for (int i = 0; i < 200000; ++i) {
    wf_params_t p = cases[pick(g)].params;
    const int more = 1 + static_cast<int>(g() % 4);
    for (int k = 0; k < more; ++k) {
      // copy every byte in which another case differs from the defaults
      const wf_params_t& o = cases[pick(g)].params;
      const auto* ob = reinterpret_cast<const uint8_t*>(&o);
      const auto* db = reinterpret_cast<const uint8_t*>(&def);
      auto* pb = reinterpret_cast<uint8_t*>(&p);
      for (size_t b = 0; b < sizeof p; ++b)
        if (ob[b] != db[b]) pb[b] = ob[b];
    }
    if (g() % 8 == 0) p.left.pulse_us[g() % WF_CURVE_MAX] = static_cast<uint16_t>(g() % 3000);
    if (g() % 8 == 0) p.right.n = static_cast<uint8_t>(g() % (WF_CURVE_MAX + 2));
    const int want = chain_check(&p);
    refused += want != WF_OK;
    ASSERT_EQ(wf_params_check(&p), want) << "case " << i;
  }
  EXPECT_GT(refused, 100000);
}
