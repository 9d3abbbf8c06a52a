// Every range bound of wf_params_check as documented (wallfollow.h and the
// check's own comments), written out here independently of the core's check
// table: for each field, its lowest and highest accepted value and the
// error code one past each. params_bound_cases() turns them into parameter
// sets (the defaults with one field changed, in each goal mode that checks
// the field) with the result wf_params_check must give; the host test and
// the AVR test (wfcore.elf) both run them.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "echorig/control/wallfollow.h"

namespace echorig::testing {

struct ParamsBoundCase {
  std::string what;
  wf_params_t params;
  int expect;  // WF_OK or WF_EPARAM_*
};

namespace detail {

struct FieldBound {
  const char* name;
  void (*set)(wf_params_t*, int64_t);
  int64_t type_min, type_max;  // the field's type
  int64_t lo, hi;              // accepted range
  int code;                    // the error one past either bound
  bool point_only;             // checked in the point goal only
  bool pose_only;              // checked in the point and line goals only
};

template <typename T>
constexpr int64_t tmin() {
  return static_cast<int64_t>(std::numeric_limits<T>::min());
}
template <typename T>
constexpr int64_t tmax() {
  return static_cast<int64_t>(std::numeric_limits<T>::max());
}

#define ECHORIG_BOUND(field, lo, hi, code, point, pose)                                    \
  FieldBound {                                                                              \
    #field, [](wf_params_t* q, int64_t v) { q->field = static_cast<decltype(q->field)>(v); }, \
        tmin<decltype(wf_params_t::field)>(), tmax<decltype(wf_params_t::field)>(), lo, hi, \
        code, point, pose                                                                   \
  }

inline std::vector<FieldBound> field_bounds() {
  const int64_t gain = WF_GAIN_MAX_Q16;
  return {
      ECHORIG_BOUND(wall_side, 0, 1, WF_EPARAM_SIDE, false, false),
      ECHORIG_BOUND(target_az_ddeg, 0, 3599, WF_EPARAM_AZIMUTH, false, false),
      ECHORIG_BOUND(leave_window_ddeg, 0, 450, WF_EPARAM_AZIMUTH, false, false),
      ECHORIG_BOUND(scan_ddeg, 0, 900, WF_EPARAM_AZIMUTH, false, false),
      ECHORIG_BOUND(guard_turn_ddeg, 0, 1800, WF_EPARAM_AZIMUTH, false, false),
      ECHORIG_BOUND(echo_us_per_cm, 1, 1000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(safe_D_mm, 1, 4000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(d_mm, 1, 2000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(kp1_q16, 0, gain, WF_EPARAM_GAIN, false, false),
      ECHORIG_BOUND(kd1_q16, 0, gain, WF_EPARAM_GAIN, false, false),
      ECHORIG_BOUND(kp2_q16, 0, gain, WF_EPARAM_GAIN, false, false),
      ECHORIG_BOUND(kd2_q16, 0, gain, WF_EPARAM_GAIN, false, false),
      ECHORIG_BOUND(step1_v1_mrad_s, 1, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(step2_v1_mrad_s, 0, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(step2_v2_mrad_s, 1, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(step3_v1_mrad_s, 1, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(v2_limit_mrad_s, 1, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(wheel_radius_um, 1000, 65535, WF_EPARAM_GEOMETRY, false, false),
      ECHORIG_BOUND(half_track_um, 1000, 65535, WF_EPARAM_GEOMETRY, false, false),
      ECHORIG_BOUND(gate_mm, 0, 4000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(align_fallback_ddeg, 0, 1800, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(front_guard_mm, 0, 4000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(blind_arc_mm, 0, 1000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(side_guard_mm, 0, 4000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(align_spin_mm, 0, 4000, WF_EPARAM_DISTANCE, false, false),
      ECHORIG_BOUND(blind_v2_mrad_s, 0, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(turn_v2_mrad_s, 1, 10000, WF_EPARAM_SPEED, false, false),
      ECHORIG_BOUND(lost_leave, 0, 1, WF_EPARAM_SWITCH, false, false),
      ECHORIG_BOUND(loop_leave, 0, 1, WF_EPARAM_SWITCH, false, false),
      ECHORIG_BOUND(leave_spin, 0, 1, WF_EPARAM_SWITCH, false, false),
      ECHORIG_BOUND(tolerance_mm, 1, 2000, WF_EPARAM_GOAL, true, true),
      ECHORIG_BOUND(target_x_mm, -WF_POINT_MAX_MM, WF_POINT_MAX_MM, WF_EPARAM_GOAL, true, true),
      ECHORIG_BOUND(target_y_mm, -WF_POINT_MAX_MM, WF_POINT_MAX_MM, WF_EPARAM_GOAL, true, true),
      ECHORIG_BOUND(half_tick_q10, 1, 65535, WF_EPARAM_GEOMETRY, false, true),
  };
}

#undef ECHORIG_BOUND

}  // namespace detail

// For every field and every goal mode: each bound (accepted), one past
// each bound where the field's type can hold it (refused with the field's
// code, or accepted in a goal mode that does not check the field), and the
// goal itself (0..2 accepted, 3 refused).
inline std::vector<ParamsBoundCase> params_bound_cases() {
  std::vector<ParamsBoundCase> out;
  const uint8_t goals[] = {WF_GOAL_AREA, WF_GOAL_POINT, WF_GOAL_LINE};
  for (const detail::FieldBound& b : detail::field_bounds()) {
    for (const uint8_t goal : goals) {
      const bool checked = (!b.point_only || goal == WF_GOAL_POINT) &&
                           (!b.pose_only || goal != WF_GOAL_AREA);
      const int64_t values[] = {b.lo - 1, b.lo, b.hi, b.hi + 1};
      for (const int64_t v : values) {
        if (v < b.type_min || v > b.type_max) continue;
        ParamsBoundCase c;
        wf_params_default(&c.params);
        c.params.goal = goal;
        b.set(&c.params, v);
        const bool inside = v >= b.lo && v <= b.hi;
        c.expect = inside || !checked ? WF_OK : b.code;
        c.what = std::string(b.name) + " = " + std::to_string(v) + ", goal " +
                 std::to_string(int{goal});
        out.push_back(c);
      }
    }
  }
  for (const int goal : {0, 1, 2, 3}) {
    ParamsBoundCase c;
    wf_params_default(&c.params);
    c.params.goal = static_cast<uint8_t>(goal);
    c.expect = goal <= WF_GOAL_LINE ? WF_OK : WF_EPARAM_GOAL;
    c.what = "goal = " + std::to_string(goal);
    out.push_back(c);
  }
  return out;
}

}  // namespace echorig::testing
