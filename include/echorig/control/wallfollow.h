/* echorig control core: the paper's obstacle-avoidance algorithm (Wu et al.
 * 2017, section 4: Steps 1-4, Eqs. 6-8), written once.
 *
 * Portable C99 for the host and for avr-gcc (ATmega162): no heap, no float or
 * double, no libc beyond <stdint.h>, fixed-size structs. Integer arithmetic
 * only, so the native controller and the firmware give bit-identical output
 * for the same input.
 *
 * Units (fixed point, named in every field):
 *   _mm      millimetres            _ddeg    tenths of a degree
 *   _mrad_s  milli-rad per second   _us      microseconds
 *   _q16     value * 65536 (signed 16.16 fixed point)
 * Compass azimuth is clockwise from north, 0..3599 ddeg.
 *
 * Data flow: wf_params_t is configuration (read-only to the core; a
 * change takes effect at the next wf_init),
 * wf_state_t is the core's memory between ticks, wf_input_t / wf_output_t are
 * one tick's sensors and decision. wf_step() (or its two halves,
 * wf_step_output() then wf_step_update()) is the only thing that changes
 * state.
 */
#ifndef ECHORIG_CONTROL_WALLFOLLOW_H
#define ECHORIG_CONTROL_WALLFOLLOW_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define WF_SONAR_COUNT 6
#define WF_NO_ECHO 0xFFFFu /* echo_us[i] value for "no echo" (infinity) */
#define WF_CURVE_MAX 12    /* points of an inverse servo curve */
#define WF_STOP_PULSE_US 1500u

/* Sonar indices: U1..U6 -> 0..5. */
enum { WF_U1 = 0, WF_U2, WF_U3, WF_U4, WF_U5, WF_U6 };

enum { WF_SIDE_RIGHT = 0, WF_SIDE_LEFT = 1 }; /* side the obstacle is on */

/* Steps of the paper; WF_STEP_STOPPED is the safe state (servos at 1500). */
enum {
  WF_STEP_STOPPED = 0,
  WF_STEP_TO_TARGET = 1,  /* Step 1: drive toward the target heading, Eq. 6 */
  WF_STEP_ALIGN = 2,      /* Step 2: turn until U5 (U6) stops falling, Eq. 7 */
  WF_STEP_FOLLOW = 3,     /* Step 3: PD wall following, Eq. 8 */
  WF_STEP_LEAVE = 4       /* Step 4: turn 90 deg toward the target, go on */
};

/* Event bits of wf_output_t.events. */
#define WF_EVENT_HIT 0x01u   /* Step 1 -> 2 at this tick: the H point */
#define WF_EVENT_LEAVE 0x02u /* Step 3 -> 4 at this tick: the L point */
#define WF_EVENT_ARRIVED 0x04u /* point goal: within tolerance, stopped */
#define WF_EVENT_LIMIT 0x08u   /* max_hits exceeded: safe stop */

/* Inverse servo calibration of one wheel (speed -> pulse), as read off the
 * paper's Fig. 6: n points sorted by wheel_mrad_s ascending (forward
 * positive for that wheel). Interpolated linearly; clamped at the ends. */
typedef struct {
  int16_t wheel_mrad_s[WF_CURVE_MAX];
  uint16_t pulse_us[WF_CURVE_MAX];
  uint8_t n;
} wf_curve_t;

typedef struct {
  uint16_t target_az_ddeg;    /* target heading, compass azimuth (0 = north) */
  uint8_t wall_side;          /* WF_SIDE_RIGHT or WF_SIDE_LEFT */
  uint16_t echo_us_per_cm;    /* sonar scale, paper: 60 us per cm */
  uint16_t safe_D_mm;         /* Eq. 6 */
  uint16_t d_mm;              /* Eq. 8 safety distance, paper: 100 mm */
  /* Eq. 8 gains as the paper writes them, x65536: v2 in rad/s per cm of e_k
   * (kp) and per cm of de_k per sample (kd); 0.5 -> 32768. The cm unit is
   * chosen by the sweep in docs/paper-reproduction.md. 0..WF_GAIN_MAX_Q16. */
  int32_t kp1_q16, kd1_q16;
  int32_t kp2_q16, kd2_q16;
  int16_t step1_v1_mrad_s;    /* Table 1: 1000, v2 = 0 */
  int16_t step2_v1_mrad_s;    /* Table 1: 600 */
  int16_t step2_v2_mrad_s;    /* Table 1: 200; magnitude, sign from wall_side */
  int16_t step3_v1_mrad_s;    /* Table 1: 1500 */
  int16_t v2_limit_mrad_s;    /* |v2| saturation in Step 3 */
  uint16_t leave_window_ddeg; /* Step 4 window, paper: 20 (= +-2 deg) */
  uint16_t wheel_radius_um;   /* r, paper: 33000 */
  uint16_t half_track_um;     /* b, paper: 52850 (2b = 10.57 cm) */
  wf_curve_t left;            /* inverse servo curves */
  wf_curve_t right;
  /* Beyond the paper (docs/paper-reproduction.md, "Differences"). Each one
   * has a value that gives the paper's behaviour back (named below);
   * wf_params_default() sets this project's defaults. */
  uint16_t gate_mm;           /* Steps 2-3: a side reading farther than this
                                 is "no echo" (it belongs to something other
                                 than the obstacle just hit); 0 = off (paper) */
  uint16_t align_fallback_ddeg; /* Step 2: after this much turning without
                                 Eq. 7's end, go on to Step 3 anyway;
                                 0 = off (paper: stop after 180 deg) */
  uint16_t blind_v2_mrad_s;   /* Step 3: |v2| when neither side sonar has an
                                 echo (a convex corner); 0 = v2_limit (paper) */
  uint16_t front_guard_mm;    /* Steps 2-3: U1 or U2 closer than this ->
                                 turn on the spot away from the obstacle
                                 (an edge the side sonars cannot see);
                                 Steps 1 and 4: one of them closer than
                                 this is a hit (Eq. 6 with one sonar), and
                                 the area goal's Step 4 turn hears Eq. 6;
                                 0 = off (paper) */
  uint8_t max_hits;           /* obstacle encounters (HIT) before a safe
                                 stop; 0 = no bound (paper) */
  uint8_t goal;               /* WF_GOAL_AREA (paper) or WF_GOAL_POINT */
  /* goal = WF_GOAL_POINT only (ignored for WF_GOAL_AREA): */
  int16_t target_x_mm;        /* target point east of the start, and */
  int16_t target_y_mm;        /* north: each within +-WF_POINT_MAX_MM */
  uint16_t tolerance_mm;      /* stop within this of the target point */
  uint16_t half_tick_q10;     /* half an encoder tick of wheel travel,
                                 mm * 1024 (pi r / ticks_per_rev) */
  int16_t turn_v2_mrad_s;     /* |v2| of a turn on the spot (front guard;
                                 point goal: toward the point) */
  uint16_t scan_ddeg;         /* Steps 1 and 4's drive on: swing the heading
                                 +-scan_ddeg about the goal heading at
                                 step2_v2 (the forward beams then see faces
                                 met at 35-55 deg, which reflect away from
                                 every sonar on a straight course);
                                 0 = off (paper: straight) */
  uint16_t blind_arc_mm;      /* Step 3 with neither side sonar echoing (a
                                 convex vertex just passed): |v2| at most the
                                 yaw rate of a circle of radius last U5/U6
                                 range + blind_arc_mm (about the vertex), and
                                 no turn toward the wall once the front guard
                                 heard something in that turn (the next face,
                                 met at a steep angle); 0..1000, 0 = off
                                 (paper: v2_limit / blind_v2) */
  uint16_t guard_turn_ddeg;   /* Step 3: the front guard's turn on the spot
                                 goes on until the heading has turned this
                                 far since U1/U2 last heard something within
                                 the guard (and at least WF_GUARD_HOLD_TICKS
                                 ticks): a face ahead that U1/U2 lose past
                                 their specular limit is then within U3/U4's
                                 (the two beams leave the faces 35-55 deg
                                 off the heading unheard); 0..1800, 0 = the
                                 tick hold alone */
  uint8_t lost_leave;         /* Step 3 lost the wall (WF_LOST_*), or Step 4's
                                 turn went past WF_ALIGN_MAX_TURN_DDEG
                                 without the goal heading: nonzero = go on
                                 toward the target as after Step 4's turn
                                 (the drive on turns toward it; Eq. 6 starts
                                 over if the obstacle is still in the way);
                                 0 = safe stop (paper) */
  uint8_t loop_leave;         /* pose goals: once Step 3 has turned a whole
                                 circle without meeting the H-T line closer
                                 to T, leave where T lies square to the
                                 heading away from the obstacle; 0 = off
                                 (Bug2: follow on) */
  uint16_t side_guard_mm;     /* Steps 1 and 4's drive on: the wall-side
                                 front side sonar (U3; U4 with the obstacle
                                 on the left) closer than this is a hit (a
                                 face converging on the body's side, which
                                 U1/U2 cannot hear), and the other side's
                                 closer than this swings the scan away from
                                 it; 0..4000, 0 = off (paper) */
  uint8_t leave_spin;         /* Step 4's turn toward the target: nonzero =
                                 on the spot at turn_v2 (the paper's "the
                                 robot stops and rotates 90 degrees"),
                                 which keeps the robot from being carried
                                 past a target area beside the leave point;
                                 0 = Step 2's forward arc (step2_v1,
                                 step2_v2) */
  uint16_t align_spin_mm;     /* Step 2 after a hit whose nearer forward
                                 echo was closer than this (a vertex or an
                                 edge heard late, off the beams' axes):
                                 turn on the spot at turn_v2 instead of
                                 the forward arc, whose radius would carry
                                 the body into the face beside the vertex;
                                 0..4000, 0 = off (paper: the arc) */
  uint16_t back_mm;           /* a turn on the spot away from the obstacle
                                 (the front guard's in Steps 2-4, Step 2's
                                 after a near hit) with U1 or U2 closer than
                                 this: drive straight back at step2_v1
                                 instead (the body's front corners sweep
                                 forward in the turn; the way the robot came
                                 is clear); 0..4000, 0 = off (the turn) */
  uint16_t side_spin_mm;      /* a turn away from the obstacle (Step 2's,
                                 Step 4's toward the target) once the front
                                 side sonar on the other side (U4; U3 with
                                 the obstacle on the left) has been closer
                                 than this: on the spot at turn_v2 for the
                                 rest of that turn (the arc's forward
                                 motion carries the body into the face it
                                 turns toward: a concave corner, a second
                                 obstacle or a room wall beside);
                                 0..4000, 0 = off (the arc) */
  uint16_t scan_side_mm;      /* the scan of Steps 1 and 4 (scan_ddeg):
                                 the front side sonar on the wall side
                                 (U3; U4 with the obstacle on the left)
                                 closer than this swings the scan away
                                 from that side (a swing toward it takes
                                 the beam off the face and carries the
                                 body onto it); 0..4000, 0 = off */
} wf_params_t;

/* WF_GOAL_LINE: the area goal (target_az, no target point), but with the
 * pose estimate: Step 3 ends where the line from H toward a point
 * WF_LINE_FAR_MM along target_az from the start is met again, closer to
 * it (Bug2's M-line, the paper's Fig. 8 with T far away); then Step 4 as
 * in the area goal. */
enum { WF_GOAL_AREA = 0, WF_GOAL_POINT = 1, WF_GOAL_LINE = 2 };

typedef struct {
  uint32_t tick;                      /* control tick k */
  uint16_t echo_us[WF_SONAR_COUNT];   /* echo pulse, or WF_NO_ECHO */
  uint16_t azimuth_ddeg;              /* 0..3599 */
  int32_t left_ticks, right_ticks;    /* cumulative encoder counts */
} wf_input_t;

typedef struct {
  uint16_t left_pulse_us, right_pulse_us;
  uint8_t step;            /* WF_STEP_* after this tick */
  uint8_t events;          /* WF_EVENT_* bits */
  int16_t e_k_mm;          /* Eq. 8 error (0 outside Step 3) */
  int16_t v1_mrad_s;       /* commanded v1: left wheel speed (obstacle on the
                              right); right wheel (on the left, mirrored) */
  int16_t v2_mrad_s;       /* commanded v2 (yaw rate) */
} wf_output_t;

/* Fixed behaviour the paper leaves open (not parameters; see
 * docs/paper-reproduction.md for the reasons):
 *
 * Valid input: echo_us[i] is 1..WF_ECHO_MAX_US or WF_NO_ECHO; azimuth_ddeg
 * is 0..3599. Anything else makes that tick a safe stop (1500/1500, output
 * step WF_STEP_STOPPED) and leaves the state untouched.
 *
 * Step 1 / Step 4 heading hold: the paper drives straight (v2 = 0) and uses
 * the compass "in the above three steps to proceed to the target area".
 * Outside a +-WF_HOLD_DEADBAND_DDEG dead band around target_az the core adds
 * v2 = -WF_HOLD_GAIN_NUM/WF_HOLD_GAIN_DEN mrad/s per ddeg of heading error
 * (0.5 rad/s per rad, stable up to ts ~ 4 s), saturated to step2_v2.
 * With scan_ddeg set the hold is replaced by the scan: v2 = +-step2_v2,
 * reversed when the heading is scan_ddeg past the goal heading (the point
 * goal: no scan within WF_PF_RAMP_MM of the point).
 *
 * Step 2 end (Eq. 7 made robust): the side reading s_k (U5, or U6 for the
 * left side) is filtered for the running minimum as m = min over k of
 * max(s_k, s_{k-1}) (both echoes), so a single low (noisy) sample never sets
 * the minimum. The turn ends when WF_ALIGN_RISE_TICKS consecutive samples are
 * above m + WF_ALIGN_HYST_MM + m / WF_ALIGN_HYST_DIV (a "no echo" after the
 * minimum counts as a rise), so a single high sample never ends it. "No echo"
 * before any echo just keeps turning. More than WF_ALIGN_MAX_TURN_DDEG of
 * turning without an end -> WF_STEP_STOPPED (safe).
 *
 * Step 3: a "no echo" side reading is "far" (clamped to WF_FAR_MM), and
 * de_k = 0 when U5 (U6) is no echo now or at k-1 (no derivative kick when
 * the wall comes back). Angle guard: with both echoes, when the front is
 * WF_ANGLE_GUARD_MM or more closer to the wall than the rear (pointing into
 * the wall by about atan(12/90) = 8 deg with the default sonar spacing) a
 * turn further toward the wall becomes v2 = 0, mirrored for pointing away;
 * with the rear lost but the front seen (specular loss when pointing in, or
 * the rear beam still behind a vertex) the angle is unknown and a turn
 * toward the wall is limited to v2_limit / WF_BLIND_TURN_DIV. This keeps
 * both beams inside the sonar's specular limit. Both side sensors without
 * echo while the robot turns more than WF_LOST_TURN_DDEG, or for more than
 * WF_LOST_MAX_TICKS ticks -> WF_STEP_STOPPED (wall lost: safe stop), or
 * with lost_leave on toward the target (Step 4 after its turn).
 *
 * Step 4: leave when |azimuth - leave| <= leave_window or the azimuth crosses
 * the leave heading between two ticks (leave = target_az + 90 deg for the
 * obstacle on the right, - 90 deg on the left). Then turn with Step 2's
 * (v1, v2) toward target_az (the sign that turns away from the obstacle)
 * until within the window or crossed, then drive as in Step 1 (heading hold)
 * with step still 4; U1 and U2 < safe_D again -> HIT, Step 2 (a new
 * obstacle is followed the same way). A turn of more than
 * WF_ALIGN_MAX_TURN_DDEG without the goal heading (the point goal's bearing
 * just on the obstacle's side of the heading at the leave, the turn going
 * the long way round) -> WF_STEP_STOPPED, or with lost_leave on the drive
 * on.
 *
 * Obstacle on the left: everything is mirrored, Eq. 5 included: v1 is then
 * the right wheel and left = v1 - (2b/r) v2, so the run is the mirror image
 * of the right-side run (Eq. 5 as written would make right turns pivot
 * about the right wheel, v1 + (2b/r)(-0.2) = -0.04 rad/s).
 *
 * Transitions output one stop tick as the paper says ("MR => Stop"): the HIT
 * tick (Eq. 6), the Step 2 end tick (Eq. 7) and the LEAVE tick. */
#define WF_ECHO_MAX_US 30000u
#define WF_FAR_MM 5000
#define WF_HOLD_DEADBAND_DDEG 10
#define WF_HOLD_GAIN_NUM 7
#define WF_HOLD_GAIN_DEN 8
#define WF_ALIGN_RISE_TICKS 2
#define WF_ALIGN_HYST_MM 3
#define WF_ALIGN_HYST_DIV 64
#define WF_ALIGN_HYST_SHIFT 6 /* log2(WF_ALIGN_HYST_DIV) */
#define WF_ALIGN_MAX_TURN_DDEG 1800
#define WF_ANGLE_GUARD_MM 12
#define WF_BLIND_TURN_DIV 2
#define WF_LOST_TURN_DDEG 3600
#define WF_LOST_MAX_TICKS 300u
#define WF_GUARD_HOLD_TICKS 8u /* Step 3: the front guard's turn goes on this
                                  long after U1/U2 last heard the edge */

/* Point goal (goal = WF_GOAL_POINT), beyond the paper: see the comment of
 * wf_approach() in wallfollow.c and docs/paper-reproduction.md. */
#define WF_PF_PIVOT_DDEG 450 /* farther off the bearing: turn on the spot */
#define WF_PF_RAMP_MM 256    /* the approach slows down inside this */
#define WF_POINT_MAX_MM 16000 /* |target|, |estimate| (east, north) at most */
#define WF_LINE_FAR_MM 12000 /* WF_GOAL_LINE: the target point's distance */

/* Defaults of the parameters beyond the paper (wf_params_default and
 * ControllerConfig agree; docs/paper-reproduction.md has the sweeps). */
#define WF_DEFAULT_GATE_MM 450u             /* safe_D + 0.20 m */
#define WF_DEFAULT_ALIGN_FALLBACK_DDEG 1500u /* 150 deg */
#define WF_DEFAULT_BLIND_V2 0u              /* = v2_limit, the paper */
#define WF_DEFAULT_MAX_HITS 8u
#define WF_DEFAULT_FRONT_GUARD_MM 120u
#define WF_DEFAULT_SCAN_DDEG 200u           /* +-20 deg */
#define WF_DEFAULT_BLIND_ARC_MM 20u
#define WF_DEFAULT_GUARD_TURN_DDEG 450u     /* 45 deg */
#define WF_DEFAULT_LOST_LEAVE 1u
#define WF_DEFAULT_LOOP_LEAVE 1u
#define WF_DEFAULT_SIDE_GUARD_MM 70u
#define WF_DEFAULT_LEAVE_SPIN 0u
#define WF_DEFAULT_ALIGN_SPIN_MM 150u
#define WF_DEFAULT_BACK_MM 100u
#define WF_DEFAULT_SIDE_SPIN_MM 100u
#define WF_DEFAULT_SCAN_SIDE_MM 140u

/* The core's memory between ticks. Opaque in spirit: only wf_* touch it.
 * Fixed size (no padding, host and AVR), no pointers. The first block is
 * the paper's state; the second is derived from the params by wf_init
 * (echo thresholds and reciprocals, so that wf_step never divides by a
 * parameter); the third is the point goal's pose estimate; last the servo
 * curves' slopes (wf_init), their last lookups and the blind arc's
 * numerator (wf_init). */
typedef struct {
  uint8_t step;              /* WF_STEP_* */
  uint8_t flags;             /* internal WF_F_* bits (wallfollow.c) */
  uint16_t prev_side_mm;     /* Step 2: previous raw U5/U6; Step 3: last
                                U5/U6 range heard; 0xFFFF = no echo */
  uint16_t side_min_mm;      /* Step 2: filtered running minimum, 0xFFFF none */
  uint8_t rise_count;        /* Step 2: consecutive rises seen; Step 3:
                                 ticks the front guard's turn still holds */
  int8_t last_angle_mm;      /* Step 3: last rear - front (mm, +-127; log) */
  int16_t e_prev_mm;         /* Step 3: e_{k-1} */
  uint16_t prev_az_ddeg;     /* azimuth of the previous tick */
  uint16_t turned_ddeg;      /* Step 2/4 turn so far; Step 3 turn while lost */
  uint16_t ticks_in_step;    /* ticks since the current step began (saturates) */
  uint16_t lost_ticks;       /* Step 3: consecutive ticks without a side echo */
  /* derived by wf_init */
  uint16_t echo_safe_us;     /* echo < this <=> range < safe_D (Eq. 6) */
  uint16_t echo_gate_us;     /* echo > this <=> range > gate_mm (0xFFFF off) */
  uint16_t mm_recip;         /* floor(655360 / c): range estimate, 0 = divide */
  uint16_t k2br_q12;         /* floor(4096 * 2b / r): wheel term, 0 = divide */
  uint16_t echo_guard_us;    /* echo < this <=> range < front_guard_mm (0 off) */
  uint16_t leave_az_ddeg;    /* Step 4's leave heading, target_az +- 90 deg */
  /* point goal: pose estimate (dead reckoning, wallfollow.c) */
  int16_t enc_l;             /* low 16 bits of the last encoder counts */
  int32_t x_q10, y_q10;      /* position east / north of the start, mm*1024 */
  uint32_t hit_d2;           /* |T - H|^2, mm^2 */
  int16_t enc_r;
  int16_t hit_x_mm, hit_y_mm; /* H, the last hit point */
  uint8_t flags2;            /* internal WF_G_* bits (wallfollow.c) */
  uint8_t hits;              /* HIT events so far */
  int16_t target_x_mm, target_y_mm; /* pose goals' target point (wf_init) */
  uint16_t guard_left_ddeg;  /* Step 3: turn the front guard's hold still
                                needs (guard_turn_ddeg) */
  int16_t loop_ddeg;         /* Step 3: net turn so far, counted while
                                within +-360 deg (pose goals' loop_leave) */
  uint16_t echo_side_us;     /* echo < this <=> range < side_guard_mm (0 off) */
  uint16_t echo_spin_us;     /* echo < this <=> range < align_spin_mm (0 off);
                                it also keeps the struct free of padding
                                (the equivalence tests compare every byte) */
  /* derived by wf_init: the servo curves' segment slopes (one table for
   * both: the right curve mirrors the left's steps, as the default
   * calibration does; else all 0), floor(65536 |dpulse| / dspeed) or 0
   * where the core divides instead */
  uint16_t slope_q16[WF_CURVE_MAX - 1];
  /* each curve's last lookup (left, right): speed and pulse, 0 = none
   * (wf_init clears them) */
  int16_t memo_w[2];
  uint16_t memo_pulse[2];
  int16_t daz_ddeg;          /* pose goals: this tick's azimuth change,
                                left by wf_step_output for wf_step_update */
  uint32_t arc_num;          /* wf_init: (step3_v1 r) >> 4, Step 3's blind
                                arc's numerator (16 um units) */
  /* pose goals: the target as seen from the pose estimate, prepared by
   * wf_step_update (and wf_init, from the start) for the next tick's
   * decision: what it would otherwise compute between the sensors and the
   * command. More of it (position, flags) is derived again or kept as
   * internal flag bits. */
  uint16_t goal_bearing_ddeg; /* azimuth of T - P (0 at T) */
  uint16_t goal_near_q2;     /* |T - P|^2 / 4 inside the approach's ramp
                                (|T - P| < WF_PF_RAMP_MM), else 0xFFFF */
} wf_state_t;

/* The paper's parameters (Table 1, section 5) and this project's defaults
 * for what the paper leaves open, with the default servo calibration. */
void wf_params_default(wf_params_t *p);

/* 0 when p is usable; otherwise a nonzero WF_EPARAM_* code. */
enum {
  WF_OK = 0,
  WF_EPARAM_SIDE = 1,
  WF_EPARAM_AZIMUTH = 2,
  WF_EPARAM_DISTANCE = 3,
  WF_EPARAM_CURVE = 4,
  WF_EPARAM_SPEED = 5,
  WF_EPARAM_GEOMETRY = 6,
  WF_EPARAM_GAIN = 7, /* gains must be 0..WF_GAIN_MAX_Q16 */
  WF_EPARAM_GOAL = 8, /* goal, or a point goal's tolerance */
  WF_EPARAM_SWITCH = 9 /* lost_leave, loop_leave or leave_spin not 0 or 1 */
};
#define WF_GAIN_MAX_Q16 6553600L /* 100.0 */
int wf_params_check(const wf_params_t *p);

/* Start in Step 1. With params that fail wf_params_check the core starts
 * (and stays) in WF_STEP_STOPPED.
 *
 * Params take effect at wf_init: it derives from them what wf_step reads
 * instead of dividing (wf_state_t's derived fields: the echo thresholds,
 * the reciprocals, the leave heading, the pose goals' target) and clears
 * the servo curves' last lookups. After a change of params call wf_init
 * again (it also restarts the run in Step 1): wf_step with params changed
 * since wf_init mixes the new values with what it derived from the old
 * ones (a curve changed since then can repeat a pulse of the old curve
 * for an unchanged speed); with new params that pass wf_params_check it
 * still reads only the state and the params, and every tick ends. Every
 * caller in this project (the native controller, the sweep, the firmware
 * on PARAMS APPLY) re-initialises so. */
void wf_init(wf_state_t *s, const wf_params_t *p);

/* One control tick: sensors in, servo pulses and status out; exactly
 * wf_step_output(s, p, in, out) then wf_step_update(s, p, in). The area
 * goal does not use the encoder counts or the tick (the paper's robot has
 * no position); the pose goals (WF_GOAL_POINT, WF_GOAL_LINE) dead-reckon
 * with the encoders. Any NULL pointer: out (if given) is the safe stop and
 * the state is untouched. */
void wf_step(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
             wf_output_t *out);

/* The tick in two halves, output first and bookkeeping after, as a digital
 * controller orders its sample: the decision u(k) is computed from the
 * state as soon as the sensors arrive and sent, and the state is prepared
 * for sample k+1 after the command is out. A caller that sends a command
 * (the firmware: the COMMAND frame, or the servo PWM) calls
 * wf_step_output, sends out, then calls wf_step_update with the same in;
 * every tick both, in that order (wf_step does exactly that, so every
 * caller gets the same run).
 *
 * wf_step_output: the decision (Steps 1-4, the wheel pulses, events, the
 * paper's state). The pose goals' decision sees the pose estimate through
 * the previous tick's encoders and azimuth (the target's bearing, the
 * approach's ramp, arrival, Step 3's H-T line test, all prepared by the
 * previous wf_step_update): a lag of one tick, a few mm at the paper's
 * speeds; arrival within tolerance_mm is then detected on the tick after
 * the pose got there. The area goal's decision reads no pose: its runs are
 * those of the single-step core.
 *
 * wf_step_update: after the command is out. Pose goals only (for the area
 * goal it changes nothing): dead reckoning with this tick's encoders and
 * azimuth, the hit point H of a hit decided this tick, and the view of the
 * target from the new pose for the next decision. Does nothing unless
 * wf_step_output ran this tick's decision (invalid input, a stopped core:
 * the state stays untouched, as wf_step_output leaves it). */
void wf_step_output(wf_state_t *s, const wf_params_t *p, const wf_input_t *in,
                    wf_output_t *out);
void wf_step_update(wf_state_t *s, const wf_params_t *p, const wf_input_t *in);

/* The safe output: both servos at 1500 us, step WF_STEP_STOPPED. */
void wf_output_stop(wf_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
