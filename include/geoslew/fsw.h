/**
 * @file fsw.h
 * @brief Flight module: manoeuvre sequencing over the tracking law (docs/derivations.md §7, thesis
 *        eq 4.82 and 5.48), onboard planning, safe fallback, coast, desaturation (eq 5.50).
 *
 * Controllers (gs_fsw_cmd_t.controller):
 *  - GS_FSW_CTRL_QF: quaternion feedback, q_d = q_f, w_d = 0 on the whole manoeuvre,
 *    gains (k_w_qf, k_q_qf) (GS_FSW_END_REST, the default).
 *    With GS_FSW_END_SPIN: quaternion feedback to the target's spin state (docs/derivations.md
 *    §18), a regulator with no path and no clock: every step the set-point is the member of
 *    the spin orbit {q_f (x) exp(phi/2 e_x)} nearest the measured attitude (the twist of
 *    q_f* (x) q about body x) and w_d = [spin_v, 0, 0], so the error has no part about body x
 *    and the spin phase is free (as for the sail family's axis target); only the direction of
 *    body x, R(q_f) e_x, and the rate are regulated, from t = 0 to the end, within the same
 *    limits and desaturation: gains k_*_qf (phase QF) until T - tau, then the same set-point
 *    held with the spin end's gains k_*_track, k_i_hold (phase SPIN). With orbital_frame the
 *    torque of a set-point fixed in the orbit frame is fed forward as in the spin end
 *    (gsf_frame_feedforward). Unlike
 *    GS_FSW_CTRL_SPINTARGET it has no phase clock (SPINTARGET's set-point turns at v from a
 *    phase fixed at t = T - tau whatever the body does, and uses k_*_track).
 *  - GS_FSW_CTRL_NATURAL: least-energy natural motion planned onboard to reach q_f at
 *    T - tau; tracked on [0, T - tau), then the target is held at rest (q_d = q_f, w_d = 0).
 *    Gains (k_w_track, k_q_track). A planning inertia J_plan axisymmetric about body x within
 *    GS_FSW_AXI_TOL plans the axisymmetric family (gs_plan_natural for diag(J1, mean(J2, J3)),
 *    sampled by the coning stepper); any other body plans the asymmetric family
 *    (gs_asym_planner_t, plan_asym.h, same budget per step) and its reference is the closed
 *    form of asym.h (docs/derivations.md §9), sampled directly every step; that reference's
 *    set-up and its check sample at T_a take several PLAN steps, every Carlson RJ two
 *    duplication steps a step (docs/derivations.md §16).
 *  - GS_FSW_CTRL_SPIN: least-effort spin-repointing plan (gs_plan_spin with
 *    GS_PLAN_COST_EFFORT from the measured rate to the end rate, spin rate spin_v) to
 *    reach q_f at T - tau; then either rest at q_f (GS_FSW_END_REST) or the pure spin
 *    q_d = q_f (x) exp((t - T + tau) v e_x), w_d = [v, 0, 0] (GS_FSW_END_SPIN).
 *  - GS_FSW_CTRL_PURESPIN: the pure-spin benchmark (Lemma 7, thesis Section 5.5.1):
 *    constant body rate a = log(q_i* (x) q_f)/(T - tau), the shorter way round, then rest
 *    or the pure spin about body x as for GS_FSW_CTRL_SPIN.
 *  - GS_FSW_CTRL_SPINTARGET: the thesis's pure-spin reference read as the target's pure
 *    spin from the start (docs/derivations.md §12, Lemma 7 with w1 = v, Section 5.5.1):
 *    q_d = q_f (x) exp((t - T + tau) v e_x), w_d = [v, 0, 0] on the whole manoeuvre (the
 *    SPIN phase from t = 0, gains k_*_track), no planning; needs GS_FSW_END_SPIN.
 *  - GS_FSW_CTRL_EIGEN: rest to rest about the eigen-axis of q_start* (x) q_f with the
 *    rate-limited bang-coast-bang profile of eigen.h (designed onboard, closed form, using
 *    GS_FSW_EIGEN_FRAC of u_max and du_max), arriving at T (no tau: the profile ends at
 *    rest, T_a = T - plan_reserve), then the target is held at rest. Tracked by the same
 *    PD (k_*_track) with the profile's feed-forward torque folded into the rate reference
 *    (gs_eigen_track_ref: out->w_d includes it). Ends at rest only; a command-time rate is
 *    taken up by the feedback. Limits: the momentum J_i |e_i| w_c <= h_max, else
 *    GS_FSW_FALLBACK_LIMITS; a profile the limits cannot fly in T is GS_FSW_FALLBACK_PLAN
 *    with the design status (docs/derivations.md §14).
 *  - GS_FSW_CTRL_NATURAL with execution GS_FSW_EXEC_OPTIMAL (docs/derivations.md §15): the
 *    plan for arrival T - R (no tau) is rescaled to arrive at T_c = T - R - t_b, with burns
 *    of t_b designed onboard (gs_burn_plan, 0.9 u_max and 0.9 du_max); the reference is that
 *    motion at the warped time sigma(t) (gs_burn_warp), reaching q_f at rest at T, and the
 *    feed-forward torque g J N_w(sigma) averaged over each cycle is added to the PD before
 *    the limits; TRACK lasts until T (no coasting in the burns), HOLD after it. It needs
 *    the axisymmetric family: for a planning inertia not axisymmetric about body x within
 *    GS_FSW_AXI_TOL gs_fsw_command refuses it with GS_ERR_CONFIG (fly GS_FSW_EXEC_TAU).
 *  - GS_FSW_CTRL_SPIN with GS_FSW_EXEC_OPTIMAL, the axis target and GS_FSW_END_SPIN (the sail
 *    family, docs/derivations.md §24): the plan for T - tau - R is rescaled in its transverse
 *    rotation only (a' = s a, the spin about body x kept at v) to arrive at T_c = T - tau - R - t_b,
 *    with burns of t_b designed onboard (a fixed point of gs_burn_design within 0.9 u_max and
 *    0.9 du_max less bounds of the reference's own torque, the orbit frame's and the burn
 *    torque's own turning, |w_off| latched at the command step); TRACK flies it at the warped time, starting from and ending in the pure spin (no rate
 *    step at t_ref or T - tau), with the whole reference torque fed forward (burns, coning and
 *    frame terms, turned with the free phase); the spin end from T - tau as for the tau
 *    execution. Burns that do not fit (under 5 % of u_max or du_max left, no burn design, no
 *    settled rate scale in GS_FSW_SPIN_BURN_ITER designs, the rescaled momentum over h_max, a rate
 *    over GS_RATE_MAX or dt under 0.5 ms) leave the tau execution, bit for bit on the host; no
 *    fallback. (In flight the refused designs still take their planning sub-steps, up to
 *    GS_FSW_SPIN_BURN_ITER + 2 steps of the reserve.)
 *  Every planned controller tracks in its TRACK phase with (k_w_ref, k_q_ref) when
 *  k_w_ref > 0 (else k_*_track); PLAN, HOLD and SPIN keep k_*_track (a spin repointing with
 *  nothing to repoint tracks with a soft loop, docs/derivations.md §19).
 *  An axis target (GS_FSW_TARGET_AXIS) commands no phase about body x, so its TRACK, HOLD and
 *  SPIN set-points leave that phase free, as quaternion feedback to a spin does
 *  (docs/derivations.md §21): every step the reference (q_r, w_r) (TRACK: the plan; HOLD: q_goal
 *  at rest; SPIN: the pure spin of the plan's arrival q_goal) is turned about its own body x to
 *  the member of its spin orbit {q_r (x) exp(phi/2 e_x)} nearest the measured attitude, with its
 *  body rate expressed in the turned axes (R_x(phi)^T w_r); the direction of body x, and so the
 *  planned path of body x, is unchanged, and the error has no part about body x. An attitude
 *  target keeps the clock (TRACK the plan, SPIN q_goal (x) exp(v (t - T + tau) e_x)).
 *
 * Compile-time features (geoslew/config.h, CMake options GS_FSW_ASYM, GS_FSW_EIGEN,
 * GS_FSW_OPTIMAL and GS_FSW_QF_RATE_LIMIT, default ON; the minimal flight image builds with
 * all OFF, README "Flight image"):
 *  - without GS_FSW_OPTIMAL, gs_fsw_command refuses GS_FSW_EXEC_OPTIMAL with GS_ERR_CONFIG
 *    (instance unchanged) and gs_fsw_t has no burns;
 *  - without GS_FSW_EIGEN, gs_fsw_command refuses GS_FSW_CTRL_EIGEN with GS_ERR_CONFIG
 *    (instance unchanged) and gs_fsw_t has no eigen-axis profile;
 *  - without GS_FSW_QF_RATE_LIMIT, gs_fsw_init refuses w_lim_qf > 0 with GS_ERR_CONFIG
 *    (instance unchanged): quaternion feedback to a spin state flies the linear law only
 *    (w_lim_qf = 0, docs/derivations.md §18); the saturation-aware law (§22) is the solar
 *    sails' benchmark, not the nanosat QF / natural-motion image's; no struct changes;
 *  - without GS_FSW_ASYM, gs_fsw_command refuses a GS_FSW_CTRL_NATURAL command with
 *    GS_ERR_CONFIG when the planning inertia (J_plan, or J) is not axisymmetric about
 *    body x within GS_FSW_AXI_TOL, and gs_fsw_t has no asymmetric planner or reference.
 *    Refusing is the safer choice than flying the axisymmetrised plan: the flight module's
 *    miss check re-evaluates the reference on the planning model, so it cannot see the
 *    miss of an axisymmetrised plan on the true body (about 5 rad times the relative
 *    inertia difference, GS_FSW_AXI_TOL), and the ground learns at command time, not from
 *    a fallback in flight. The other controllers (QF, spin, pure spin, spin target) plan
 *    the full J_plan and fly any body either way.
 * Reference samples come from the coning stepper (cheap recurrences), re-anchored on a
 * direct evaluation after a missed cycle or timing jitter.
 *
 * Planning out of the control step (docs/derivations.md §6): the natural and spin
 * controllers plan with the resumable planner embedded in the instance (gs_planner_t);
 * every step spends at most cfg.plan_budget work units on it (gs_planner_resume) and
 * meanwhile flies the PLAN phase. Timeline of a planned manoeuvre commanded at t = 0
 * (the first good step after gs_fsw_command), with R = cmd.plan_reserve (a per-command
 * figure: the ground sizes it from the mode's planning work and cfg.plan_budget, see the
 * README's flight-step-while-planning table):
 *   [0, R)        PLAN: hold the motion measured at command time, q_d(t) = q_c (x) exp(t w_c),
 *                 w_d = w_c (q_c, w_c: attitude and body rate relative to the plan frame at
 *                 t = 0). From rest this is quaternion feedback on the attitude at command
 *                 time, at rest; a body that was commanded in a pure spin about a principal
 *                 axis (the solar sails of Chapter 5) keeps spinning instead of being despun
 *                 and spun up again. Either way the state at R is known when planning starts,
 *                 so the plan starts from q_c (x) exp(R w_c) (rate w_c) and is valid whenever
 *                 it finishes before R. Gains (k_w_track, k_q_track).
 *   [R, T - tau)  TRACK: the planned reference, arrival T_a = T - tau - R after its start, so
 *                 the manoeuvre still ends at the commanded T (the planned arrival is
 *                 shortened by the configured reserve, not by the time planning happened
 *                 to take, which keeps the reference and the IN figures deterministic).
 *   [T - tau, ..) HOLD at the target (or SPIN about body x).
 * R = 0 is the ground accepting the planning inside the command step (software in the
 * loop on a host, or a computer fast enough): all planning sub-steps run in that step, the
 * planner resumed once with cfg.plan_budget, and the reference starts at once; flight
 * configurations use R > 0 so that no step does more than one sub-step.
 * The last planning sub-step of a reference flown by the coning stepper sets up the
 * tracking stepper for the step predicted to start TRACK (the nominal clock), which that
 * step takes over if its motion time is exactly the one predicted (else it sets the stepper
 * up itself, as it always did before): the first TRACK step then costs no more than the
 * others; plan_status is GS_PENDING until that sub-step has run.
 * A plan that finishes early waits in PLAN until R. A plan not finished by R is abandoned
 * (GS_FSW_FALLBACK_PLAN_TIME, quaternion feedback to the target); a planner error is
 * GS_FSW_FALLBACK_PLAN (the planner status, e.g. GS_ERR_WORK_CAP, in plan_status). The
 * flight module re-evaluates the reference it will fly at T_a and checks its miss
 * against GS_FSW_PLAN_MISS_TOL (the attitude error; for an axis target the body-x
 * pointing error), as well as the planner's own angle_error: beyond it
 * GS_FSW_FALLBACK_PLAN_MISS. The pure-spin benchmark is closed form (no planner work) and
 * follows the same timeline: its reference, from the hold's state at R, is built in the
 * PLAN phase (three sub-steps: R of at least three control periods).
 * Progress (work used, cap, stage) is reported in gs_fsw_out_t on every step.
 * Gains are selected when the phase changes (PLAN, TRACK, HOLD, SPIN: k_*_track; QF:
 * k_*_qf; IDLE: zero), never rewritten in between.
 *
 * Fallback to quaternion feedback (reported in gs_fsw_out_t.fallback, the planner status
 * in plan_status): the plan fails (GS_FSW_FALLBACK_PLAN); the plan needs more than the
 * actuators give (GS_FSW_FALLBACK_LIMITS: wheel momentum |J_i w_ref,i| > h_max, a spin-up
 * time max_i J_i |w0_i|/u_max + u_max/du_max beyond spinup_frac (T - tau - R), or a
 * spin-family torque bound above half of u_max); the plan misses its target
 * (GS_FSW_FALLBACK_PLAN_MISS) or is not ready by R (GS_FSW_FALLBACK_PLAN_TIME); or, while
 * tracking, the attitude error exceeds track_err_max (GS_FSW_FALLBACK_TRACKING), or the
 * reference cannot be sampled (GS_FSW_FALLBACK_PLAN with the stepper's status). The
 * fallback target is q_f, or for an axis target the command-time attitude turned the
 * shortest way to point body x along the axis.
 *
 * Orbital-frame option (orbital_frame != 0, Chapter 5): attitudes are planned and tracked
 * relative to the orbit frame O, q_BO = q_oi* (x) q, and w_oi is added to the rate
 * reference: w_d = w_ref + R(q)^T w_oi_I.
 *
 * Timing: each step carries a millisecond time stamp. The first step after init/reset is
 * accepted as is; afterwards dt = (t_ms - t_prev_ms)/1000 s must satisfy
 * 0.5 dt_cfg <= dt <= (max_missed + 1.5) dt_cfg, otherwise GS_ERR_DT (a too-long gap
 * re-synchronises the clock, so the next step runs normally; a repeated, early or
 * backwards stamp does not). Gaps of n > 1 periods count n - 1 missed cycles.
 *
 * Safe output: on any non-OK step status (GS_ERR_SENSOR for a non-finite value, a
 * non-unit quaternion, |w_i| or |w_oi_I,i| > GS_RATE_MAX; GS_ERR_RANGE when the rate
 * reference w_d (reference plus orbit rate) leaves +-GS_RATE_MAX; GS_ERR_NONFINITE when any
 * output would not be finite; GS_ERR_DT; GS_ERR_NOT_INIT; GS_ERR_NULL with out non-NULL) the torque is the previous command moved towards zero by at most
 * du_max dt_cfg per axis, the dipole is zero, and q_d, w_d keep their last values. No
 * output is ever non-finite.
 *
 * The instance holds internal pointers (the steppers' pointers to their motions); they are
 * re-pointed at every step, so the instance may be copied between steps. GS_OK means
 * every field of gs_fsw_out_t is finite (checked at the end of the step).
 */
#ifndef GEOSLEW_FSW_H
#define GEOSLEW_FSW_H

#include "geoslew/config.h"

#include "geoslew/asym.h"
#include "geoslew/burn.h"
#include "geoslew/coning.h"
#include "geoslew/eigen.h"
#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/plan_asym.h"
#include "geoslew/spin.h"
#include "geoslew/track.h"

/** Controller of a manoeuvre (gs_fsw_cmd_t.controller; see the file comment and
 *  docs/derivations.md §7). */
typedef enum {
    GS_FSW_CTRL_QF = 0,        /**< quaternion feedback to q_f, no planning (gains k_*_qf) */
    GS_FSW_CTRL_NATURAL = 1,   /**< least-energy natural motion planned onboard (gs_plan_natural), tracked */
    GS_FSW_CTRL_SPIN = 2,      /**< least-effort spin-repointing plan (gs_plan_spin, GS_PLAN_COST_EFFORT), tracked */
    GS_FSW_CTRL_PURESPIN = 3,  /**< pure-spin benchmark (Lemma 7): constant body rate, closed form, no planner work */
    GS_FSW_CTRL_SPINTARGET = 4, /**< the target's pure spin about body x from t = 0 (Table 5.7 benchmark), no planner work */
    GS_FSW_CTRL_EIGEN = 5      /**< eigen-axis rest to rest, rate-limited bang-coast-bang (eigen.h), arriving at T, no planner work */
} gs_fsw_ctrl_t;

/** What follows the arrival at t = T - tau (gs_fsw_cmd_t.end). */
typedef enum {
    GS_FSW_END_REST = 0,   /**< stop at the target */
    GS_FSW_END_SPIN = 1    /**< pure spin about body x at spin_v (spin, pure-spin, spin-target controllers; with QF: quaternion feedback to the spin state, docs/derivations.md §18) */
} gs_fsw_end_t;

/** Phase of the flight module (gs_fsw_out_t.phase); the gains follow the phase. */
typedef enum {
    GS_FSW_PHASE_IDLE = 0,     /**< no manoeuvre commanded: zero torque (rate-limited) */
    GS_FSW_PHASE_QF = 1,       /**< quaternion feedback to q_f (at rest, or to its spin state with GS_FSW_END_SPIN) */
    GS_FSW_PHASE_TRACK = 2,    /**< tracking the planned reference, t < T - tau */
    GS_FSW_PHASE_HOLD = 3,     /**< holding q_f at rest, t >= T - tau */
    GS_FSW_PHASE_SPIN = 4,     /**< pure spin about body x, t >= T - tau */
    GS_FSW_PHASE_PLAN = 5      /**< planning: holding the command-time motion, t < plan_reserve */
} gs_fsw_phase_t;

/** Why the module fell back to quaternion feedback (gs_fsw_out_t.fallback; the planner
 *  or stepper status is in gs_fsw_out_t.plan_status). */
typedef enum {
    GS_FSW_FALLBACK_NONE = 0,      /**< no fallback */
    GS_FSW_FALLBACK_PLAN = 1,      /**< the onboard planner returned an error */
    GS_FSW_FALLBACK_LIMITS = 2,    /**< the plan exceeds the actuator limits */
    GS_FSW_FALLBACK_TRACKING = 3,  /**< tracking error beyond track_err_max */
    GS_FSW_FALLBACK_PLAN_MISS = 4, /**< the plan misses its target by more than GS_FSW_PLAN_MISS_TOL */
    GS_FSW_FALLBACK_PLAN_TIME = 5  /**< the plan was not ready by plan_reserve (plan_status GS_ERR_TIME) */
} gs_fsw_fallback_t;

/** How the natural-motion controller, or spin repointing of the sail family, flies its plan
 *  (gs_fsw_cmd_t.execution; docs/derivations.md §7, §15 and §24). */
typedef enum {
    GS_FSW_EXEC_TAU = 0,       /**< the thesis's: track the plan arriving at T - tau, then hold (default) */
    GS_FSW_EXEC_OPTIMAL = 1    /**< least accumulated torque: feed-forward spin-up and spin-down burns
                                    (include/geoslew/burn.h) around the natural motion for the full
                                    T (no tau hold), the PD on the residual; then hold after T.
                                    With GS_FSW_CTRL_SPIN, the axis target and END_SPIN (the sail
                                    family, §24): burns of the transverse rotation in place of the
                                    reference's rate steps at t_ref and T - tau, the spin about
                                    body x kept; the tau execution when they do not fit */
} gs_fsw_exec_t;

/** What a spin command points (gs_fsw_cmd_t.target). */
typedef enum {
    GS_FSW_TARGET_ATTITUDE = 0,    /**< reach q_f */
    GS_FSW_TARGET_AXIS = 1         /**< point body x along axis (spin controller: the sail family, spin phase free) */
} gs_fsw_target_t;

/** Largest miss [rad] of a plan the flight module flies: the reference it samples,
 *  re-evaluated directly at its arrival (axis target: the body-x pointing error), and the
 *  planner's reported angle_error. 1e-4 rad in float: tighter than the planner's own
 *  GS_OK bound (GS_PLAN_ANGLE_TOL, 1e-3 rad), above the float error of a direct
 *  evaluation up to GS_PHASE_MAX (~6e-5 rad), and about the closed loop's final attitude
 *  constraint (1e-4 per quaternion component), so that the HOLD phase starts on target.
 *  1e-7 rad in double. */
#ifdef GS_REAL_DOUBLE
#define GS_FSW_PLAN_MISS_TOL (1.0e-7)
#else
#define GS_FSW_PLAN_MISS_TOL (1.0e-4f)
#endif
/** Fraction of u_max and du_max the eigen-axis profile uses (GS_FSW_CTRL_EIGEN); the
 *  rest is the feedback's margin. At 0.8 a 120 s nanosat slew's burns last about 1 s, and
 *  the coast rate is within 0.3 % of the limit profile's (docs/derivations.md §14). */
#define GS_FSW_EIGEN_FRAC GS_R(0.8)
/** Relative tolerance below which the planning inertia counts as axisymmetric about body x,
 *  |J_plan[1] - J_plan[2]| <= GS_FSW_AXI_TOL max(J_plan[1], J_plan[2]): the natural controller
 *  then plans the axisymmetric family for diag(J1, mean(J2, J3)) (gs_plan_natural); any other
 *  body (three distinct inertias, or symmetric about body y or z) plans the asymmetric family
 *  (plan_asym.h, docs/derivations.md §9) and flies its closed form (asym.h). Flying the
 *  axisymmetrised plan on the true body misses by about 5 rad times the relative difference
 *  (NM-F..J on spacecraft B, 4e-3: 1.5e-3 to 2.1e-2 rad), so 1e-5 keeps that miss near
 *  5e-5 rad, inside GS_FSW_PLAN_MISS_TOL (1e-8 in double, against 1e-7 rad). */
#ifdef GS_REAL_DOUBLE
#define GS_FSW_AXI_TOL (1.0e-8)
#else
#define GS_FSW_AXI_TOL (1.0e-5f)
#endif
/** Per-cycle planning budget [work units] used when cfg.plan_budget is 0, chosen from the
 *  processor-in-the-loop measurements (README "Planning out of the control step"): with 2
 *  units the natural-motion planning steps stay within 15,000 instructions on Cortex-M3
 *  (NM cases: worst 13.3k) and 3,000 on Cortex-M4F (2.2k); more units put the M3 steps
 *  over (4 units: 20.6k), and fewer do not lower the worst steps, which one planner action
 *  sets. */
#define GS_FSW_PLAN_BUDGET_DEFAULT 2u
/** Largest accepted cfg.plan_budget [work units]. */
#define GS_FSW_PLAN_BUDGET_MAX 4096u

/** Flight-module configuration (gs_fsw_init validates and copies it). Rates in body axes;
 *  the gains enter the tracking law of docs/derivations.md §7. */
typedef struct {
    gs_real_t J[3];          /**< principal inertias for the gains K = k J [kg m^2] */
    gs_real_t J_plan[3];     /**< inertias the planner assumes [kg m^2]; all 0: use J */
    gs_real_t dt;            /**< control period [s], 0 < dt <= 10 */
    gs_real_t k_w_qf;        /**< quaternion-feedback rate gain [1/s] (u = -k_w J (w - w_d) - k_q J q_e,vec) */
    gs_real_t k_q_qf;        /**< quaternion-feedback attitude gain [1/s^2] */
    gs_real_t k_w_track;     /**< tracking and hold rate gain [1/s] (PLAN, TRACK unless k_w_ref > 0, HOLD, SPIN phases) */
    gs_real_t k_q_track;     /**< tracking and hold attitude gain [1/s^2] */
    gs_real_t u_max;         /**< per-axis wheel torque limit [N m] */
    gs_real_t du_max;        /**< per-axis torque-rate limit [N m/s] */
    gs_real_t h_max;         /**< per-axis wheel momentum limit [N m s] */
    gs_real_t w_max;         /**< planner bound on |w| [rad/s] */
    gs_real_t tau;           /**< stabilisation time before T [s], >= 0 */
    gs_real_t spinup_frac;   /**< largest spin-up time as a fraction of T - tau, (0, 1] */
    gs_real_t track_err_max; /**< tracking-error fallback threshold [rad]; 0 disables */
    gs_real_t coast_off;     /**< coast threshold on |w - w_d| [rad/s]: the torque goes off below it (TRACK phase only); 0 disables coasting */
    gs_real_t coast_on;      /**< coast threshold on |w - w_d| [rad/s]: the torque comes back on above it (track.h: >= coast_off) */
    gs_real_t k_desat;       /**< desaturation gain [1/s]; 0 disables */
    gs_real_t dipole_max;    /**< per-axis magnetorquer dipole limit [A m^2] */
    gs_real_t h_wd[3];       /**< desired wheel momentum [N m s, body] */
    uint32_t max_missed;     /**< most consecutive missed cycles bridged, <= 100 */
    int32_t orbital_frame;   /**< nonzero: plan and track relative to the orbit frame */
    uint32_t plan_budget;    /**< planning work units per step, <= GS_FSW_PLAN_BUDGET_MAX; 0: GS_FSW_PLAN_BUDGET_DEFAULT */
    gs_real_t k_i_qf;        /**< integral gain [1/s^3] of quaternion feedback (track.h, docs/derivations.md §7); 0 disables */
    gs_real_t k_i_hold;      /**< integral gain [1/s^3] of the hold and spin-end phases (none while tracking); 0 disables */
    gs_real_t i_max;         /**< integral torque bound per axis [N m], 0 <= i_max <= u_max */
    gs_real_t i_zone;        /**< the integrator runs while the error angle < i_zone [rad]; reset on every phase change */
    gs_real_t k_w_ref;       /**< rate gain [1/s] of the TRACK phase only (the planned reference) when > 0, else
                                  k_w_track; the hold and spin end keep k_*_track (docs/derivations.md §19) */
    gs_real_t k_q_ref;       /**< attitude gain [1/s^2] of the TRACK phase when k_w_ref > 0 */
    gs_real_t w_lim_qf;      /**< rate bound [rad/s, body] of saturation-aware quaternion feedback to a spin
                                  state (GS_FSW_CTRL_QF with GS_FSW_END_SPIN, QF phase only; docs/derivations.md
                                  §22): the commanded transverse rate about the pure spin, w_off - (k_q / k_w)
                                  q_e,vec (orbit-frame rate included), is capped at w_lim_qf in its own direction
                                  (the attitude term saturated at L = k_w w_lim_qf / k_q) and the gyroscopic
                                  torque of that rate is fed forward; >= 0, 0: off (the linear law, bit for bit);
                                  > 0 needs GS_FSW_QF_RATE_LIMIT (else gs_fsw_init: GS_ERR_CONFIG). While it
                                  acts the tracking law runs with k_q = 0, so an integral term (k_i_qf > 0) has
                                  no rate shaping there (track.h); the designed sail QF has k_i_qf = 0 */
    int32_t ff_ref;          /**< nonzero: TRACK of GS_FSW_CTRL_SPIN feeds the planned reference's own torque forward,
                                  u_ff = J dw_d/dt + w x J w - J (w_d x w_off) (w = w_d + w_off, w_off = 0 without
                                  orbital_frame; docs/derivations.md §23); 0: no feed-forward there (the law without
                                  it, bit for bit). Like the PD torque it is off while the coast switch holds
                                  (coast_off > 0, TRACK) */
} gs_fsw_cfg_t;

/** A manoeuvre command (gs_fsw_command validates and copies it; the axis is normalised). */
typedef struct {
    int32_t controller;      /**< gs_fsw_ctrl_t */
    int32_t end;             /**< gs_fsw_end_t */
    gs_real_t q_f[4];        /**< target attitude (unit), body -> reference (or orbit) frame */
    gs_real_t T;             /**< manoeuvre time [s], > 0 */
    gs_real_t spin_v;        /**< spin rate about body x [rad/s] (spin controller, or any end in a spin), > 0 */
    int32_t target;          /**< gs_fsw_target_t (0: attitude q_f; GS_FSW_TARGET_AXIS: spin controller only) */
    gs_real_t axis[3];       /**< target direction of body x, reference (or orbit) axes, non-zero (axis target) */
    gs_real_t plan_reserve;  /**< time from the command to the start of the planned reference [s],
                                  0 <= plan_reserve < T (every controller but QF; the plan
                                  must be ready by then, its arrival is T - tau - plan_reserve) */
    int32_t execution;       /**< gs_fsw_exec_t (0: tau); GS_FSW_EXEC_OPTIMAL with the natural controller, or with the spin controller, the axis target and END_SPIN */
} gs_fsw_cmd_t;

/** Sensor inputs of one control step (read only; see gs_fsw_step for the checks). */
typedef struct {
    uint32_t t_ms;           /**< time stamp [ms], monotonic (wraps) */
    gs_real_t q[4];          /**< attitude estimate, body -> inertial */
    gs_real_t w[3];          /**< body rate [rad/s, body] */
    gs_real_t h_w[3];        /**< wheel momentum [N m s, body] (checked when k_desat > 0) */
    gs_real_t b_B[3];        /**< magnetic field [T, body] (checked when k_desat > 0) */
    gs_real_t q_oi[4];       /**< orbit frame -> inertial (checked when orbital_frame) */
    gs_real_t w_oi_I[3];     /**< orbit-frame rate [rad/s, inertial] (checked when orbital_frame) */
} gs_fsw_in_t;

/** Outputs of one control step: commands, references and telemetry (all finite on GS_OK). */
typedef struct {
    gs_real_t torque[3];     /**< wheel torque command on the body [N m, body], limited */
    gs_real_t dipole[3];     /**< magnetorquer dipole [A m^2, body] */
    gs_real_t q_d[4];        /**< attitude reference used this cycle */
    gs_real_t w_d[3];        /**< rate reference used this cycle [rad/s, body] */
    gs_real_t angle_err;     /**< tracking error angle [rad] */
    gs_real_t w_err;         /**< |w - w_d| [rad/s] */
    gs_real_t t_man;         /**< time since the manoeuvre started [s] */
    int32_t status;          /**< gs_status_t of this step */
    int32_t phase;           /**< gs_fsw_phase_t */
    int32_t fallback;        /**< gs_fsw_fallback_t */
    int32_t plan_status;     /**< gs_status_t of the last onboard plan */
    int32_t coasting;        /**< nonzero while the coast switch holds the torque off */
    uint32_t missed;         /**< missed cycles counted since reset */
    uint32_t faults;         /**< non-OK steps since reset */
    uint32_t plan_work;      /**< planner work units spent on the current manoeuvre */
    uint32_t plan_cap;       /**< the planner's hard cap for it (0 before any plan) */
    int32_t plan_stage;      /**< gs_plan_stage_t of the planner (GS_PLAN_STAGE_IDLE when none) */
    uint32_t plan_cycles;    /**< steps that spent planning work on the current manoeuvre */
} gs_fsw_out_t;

/** Flight-module instance: caller-owned, all state inside (fields private). */
typedef struct {
    gs_fsw_cfg_t cfg;        /**< validated configuration (plan_budget 0 replaced by GS_FSW_PLAN_BUDGET_DEFAULT) */
    gs_track_t track;        /**< the tracking law (docs/derivations.md §7), gains set by the phase */
    gs_fsw_cmd_t cmd;        /**< the latched command (axis normalised) */
    int32_t cmd_pending;     /**< nonzero: a command waits for the next good step to start it */
    int32_t phase;           /**< gs_fsw_phase_t */
    int32_t fallback;        /**< gs_fsw_fallback_t of the current manoeuvre */
    int32_t plan_status;     /**< gs_status_t of the onboard plan (GS_PENDING while planning) */
    gs_real_t q_goal[4];     /**< target of HOLD/SPIN/QF: q_f, or the plan's q_T for an axis target */
    gs_coning_t ref;         /**< the reference flown in TRACK */
    gs_coning_t hold;        /**< the command-time motion flown in PLAN */
    gs_real_t q_start[4];    /**< start of the planned reference: the hold at t_ref */
    gs_coning_stepper_t st;  /**< stepper on ref (TRACK) or hold (PLAN) */
    int32_t st_sync;         /**< nonzero while st is synchronised with the clock; 0 re-anchors it on a direct evaluation */
    gs_coning_stepper_t st_ahead; /**< stepper on ref set up by the last planning sub-step for the motion time the PLAN -> TRACK step is predicted to have (fsw_plan.c track_stepper_ahead) */
    int32_t st_ahead_ok;     /**< nonzero once st_ahead is set up for the current manoeuvre (cleared by its start) */
    gs_real_t t_ref;         /**< start of the planned reference: the command's plan_reserve [s] */
    gs_real_t t_switch;      /**< T - tau [s] */
    gs_real_t T_a;           /**< arrival of the reference after its start [s] */
    uint32_t plan_cycles;    /**< steps that resumed the planner on the current manoeuvre */
    int32_t planning;        /**< planning sub-step due next (fsw.c GS_FSW_PLANNING_*), 0 when none */
    int32_t plan_ok;         /**< actuator-limit verdict of the reference built from the plan */
    gs_real_t plan_miss;     /**< the planner's reported miss of that plan [rad] */
    int32_t plan_begun;      /**< nonzero when the current manoeuvre began the planner */
    uint32_t t0_ms;          /**< time stamp of the step that started the manoeuvre [ms] */
    uint32_t t_prev_ms;      /**< time stamp of the last accepted step, or of a too-long gap that re-synchronised the clock [ms] */
    int32_t have_prev;       /**< nonzero once a step has been accepted since init/reset */
    uint32_t d_nom_lo;       /**< shortest gap [ms] the timing check takes as one nominal period */
    uint32_t d_nom_hi;       /**< longest gap [ms] the timing check takes as one nominal period */
    gs_real_t q_d[4];        /**< last good attitude reference (held by the safe output) */
    gs_real_t w_d[3];        /**< last good rate reference [rad/s, body] (held by the safe output) */
    gs_real_t u[3];          /**< last torque command [N m, body] (the safe output ramps it to zero) */
    uint32_t missed;         /**< missed cycles counted since reset */
    uint32_t faults;         /**< non-OK steps since reset */
    int32_t i_phase;         /**< phase the integrator belongs to (set_phase resets it on a change; -1: none) */
    uint32_t magic;          /**< set by a successful gs_fsw_init */
    gs_planner_t planner;    /**< the resumable planner (all its state; no scratch elsewhere) */
#if GS_FSW_EIGEN
    gs_eigen_t eigen;        /**< the eigen-axis profile flown in TRACK (GS_FSW_CTRL_EIGEN) */
#endif
    int32_t plan_asym;       /**< nonzero: this natural manoeuvre plans and flies the asymmetric family (J_plan not axisymmetric about body x within GS_FSW_AXI_TOL); always 0 without GS_FSW_ASYM */
#if GS_FSW_ASYM
    gs_asym_t aref;          /**< the asymmetric natural reference flown in TRACK when plan_asym (direct samples, asym.h) */
    gs_asym_planner_t aplanner; /**< the resumable asymmetric-body planner (plan_asym.h) used when plan_asym */
#endif
#if GS_FSW_OPTIMAL
    gs_burn_t burn;          /**< optimal execution: the burns of the manoeuvre (T_a is then the coast's arrival T - t_ref - t_b; the sail family's: T - tau - t_ref - t_b, t_b = 0 when it flies the tau execution) */
    gs_real_t w_off_n;       /**< |w_off| at the command step [rad/s]: the plan frame's rate the sail family's burns leave torque for (docs/derivations.md §24) */
    gs_real_t burn_it;       /**< the sail family's burn iteration: the current t_b iterate [s] (0 at the manoeuvre's start) */
    gs_real_t inv_dt;        /**< 1 / cfg.dt [1/s] for the sail family's burn torque (set with its burns) */
    uint32_t dt_ms;          /**< cfg.dt [ms], rounded (set with the sail family's burns) */
    uint32_t wc_ms;          /**< the sail family's warp kept for the step stamped wc_ms [ms] (wc_ok) */
    int32_t wc_ok;           /**< nonzero: wc_r, wc_s hold the warp at that step */
    gs_real_t wc_r;          /**< its time rate r */
    gs_real_t wc_s;          /**< its warped time sigma [s] */
    gs_real_t burn_c[3];     /**< the sail family's burn-step constants, set with its rescaled motion (gsf_opt_rescale): |a'| / 2 [rad/s], v dt / 2 [rad], a'_x dt / 8 [rad] */
    int32_t burn_k;          /**< its designs so far (0 .. GS_FSW_SPIN_BURN_ITER); -1: converged, the final design due */
#endif
} gs_fsw_t;

/** Validate and copy cfg, then reset (docs/derivations.md §7).
 *  @param fsw  instance (caller-owned; written on GS_OK)
 *  @param cfg  configuration (units in gs_fsw_cfg_t); copied, may be reused or freed after the call
 *  @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE (any non-finite field); GS_ERR_INERTIA (J not
 *          positive, a negative J_plan component, or J_plan neither all zero nor all positive);
 *          GS_ERR_DT (dt outside (0, 10]); GS_ERR_RANGE (a gain or limit out of range, h_max or
 *          w_max <= 0, w_max > GS_RATE_MAX, tau, track_err_max, k_desat, dipole_max or w_lim_qf
 *          negative: a w_lim_qf above every rate the set-point reaches caps nothing, and the
 *          set-point's rate is checked against GS_RATE_MAX each step), k_desat > 0 with
 *          dipole_max 0, spinup_frac outside (0, 1], plan_budget above GS_FSW_PLAN_BUDGET_MAX); GS_ERR_CONFIG (max_missed > 100; w_lim_qf > 0 in a build without
 *          GS_FSW_QF_RATE_LIMIT). On error *fsw is unchanged. */
gs_status_t gs_fsw_init(gs_fsw_t *fsw, const gs_fsw_cfg_t *cfg);

/** Back to IDLE: no command, zero torque memory, clock and counters cleared (the
 *  configuration is kept).
 *  @param fsw  an initialised instance
 *  @return GS_OK; GS_ERR_NULL; GS_ERR_NOT_INIT for an instance gs_fsw_init never accepted
 *          (then *fsw is unchanged). */
gs_status_t gs_fsw_reset(gs_fsw_t *fsw);

/** Latch a manoeuvre; the next good step starts planning it from the measured state and
 *  starts the clock (timeline in the file comment; docs/derivations.md §6 and §7).
 *  @param fsw  an initialised instance
 *  @param cmd  the command (units and frames in gs_fsw_cmd_t); copied, q_f and axis
 *              normalised; a later command replaces a pending one
 *  @return GS_OK (latched); GS_ERR_NULL; GS_ERR_NOT_INIT; on error the instance is unchanged:
 *  GS_ERR_NONFINITE / GS_ERR_NOT_UNIT (q_f; for an axis target q_f is
 *  not used but must still be finite), GS_ERR_TIME (T <= 0 or above GS_PHASE_MAX * 1000 s),
 *  GS_ERR_CONFIG (unknown controller, end, target or execution; GS_FSW_EXEC_OPTIMAL
 *  with another controller than natural motion, or with spin repointing without the axis
 *  target or END_SPIN; END_SPIN with natural motion or eigen-axis;
 *  SPINTARGET without END_SPIN; an axis target with another controller than spin; EIGEN in a
 *  build without GS_FSW_EIGEN; NATURAL for a planning inertia not axisymmetric about body x
 *  within GS_FSW_AXI_TOL in a build without GS_FSW_ASYM), GS_ERR_ZERO_NORM (zero or
 *  non-finite-length axis), GS_ERR_RANGE (spin_v <= 0 or > GS_RATE_MAX for the spin
 *  controller or an end in a spin; plan_reserve negative or not below T). A reserve that
 *  leaves no time for the reference (plan_reserve >= T - tau) is reported when the step
 *  starts the manoeuvre: GS_FSW_FALLBACK_PLAN with plan_status GS_ERR_TIME. */
gs_status_t gs_fsw_command(gs_fsw_t *fsw, const gs_fsw_cmd_t *cmd);

/** One control cycle: timing check, sensor checks, at most one planning sub-step, phase
 *  changes, reference, tracking law (docs/derivations.md §7), desaturation dipole (eq 5.50).
 *  @param fsw  an initialised instance
 *  @param in   sensor inputs (units and frames in gs_fsw_in_t); read only
 *  @param out  outputs; always written when non-NULL (the safe output on error, zeros and
 *              phase IDLE for GS_ERR_NULL with fsw NULL and for GS_ERR_NOT_INIT); must not
 *              overlap *in or *fsw
 *  @return the step status, also in out->status: GS_OK (every output finite); GS_ERR_NULL
 *          (out or fsw NULL: nothing written when out is NULL; in NULL: safe output);
 *          GS_ERR_NOT_INIT; GS_ERR_DT (time stamp repeated, early, backwards or gap above
 *          (max_missed + 1.5) dt); GS_ERR_SENSOR (non-finite or non-unit q, |w_i| >
 *          GS_RATE_MAX, non-finite h_w or b_B with k_desat > 0, bad q_oi or w_oi_I with
 *          orbital_frame); GS_ERR_RANGE (the rate reference w_d leaves +-GS_RATE_MAX);
 *          GS_ERR_NONFINITE (a reference, torque or output would not be finite). Planner
 *          errors are not step errors: they are reported in out->fallback and out->plan_status. */
gs_status_t gs_fsw_step(gs_fsw_t *fsw, const gs_fsw_in_t *in, gs_fsw_out_t *out);

#endif /* GEOSLEW_FSW_H */
