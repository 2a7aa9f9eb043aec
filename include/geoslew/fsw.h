/**
 * @file fsw.h
 * @brief Flight module: manoeuvre sequencing over the tracking law (FORMULAS §7, thesis
 *        eq 4.82 and 5.48), onboard planning, safe fallback, coast, desaturation (eq 5.50).
 *
 * Controllers (gs_fsw_cmd_t.controller):
 *  - GS_FSW_CTRL_QF: quaternion feedback, q_d = q_f, w_d = 0 on the whole manoeuvre,
 *    gains (k_w_qf, k_q_qf).
 *  - GS_FSW_CTRL_NATURAL: least-energy natural motion planned onboard (gs_plan_natural,
 *    inertia J_plan axisymmetrised) to reach q_f at T - tau; tracked on [0, T - tau), then
 *    the target is held at rest (q_d = q_f, w_d = 0). Gains (k_w_track, k_q_track).
 *  - GS_FSW_CTRL_SPIN: least-effort spin-repointing plan (gs_plan_spin with
 *    GS_PLAN_COST_EFFORT from the measured rate to the end rate, spin rate spin_v) to
 *    reach q_f at T - tau; then either rest at q_f (GS_FSW_END_REST) or the pure spin
 *    q_d = q_f (x) exp((t - T + tau) v e_x), w_d = [v, 0, 0] (GS_FSW_END_SPIN).
 *  - GS_FSW_CTRL_PURESPIN: the pure-spin benchmark (Lemma 7, thesis Section 5.5.1):
 *    constant body rate a = log(q_i* (x) q_f)/(T - tau), the shorter way round, then rest
 *    or the pure spin about body x as for GS_FSW_CTRL_SPIN.
 * Reference samples come from the coning stepper (cheap recurrences), re-anchored on a
 * direct evaluation after a missed cycle or timing jitter.
 *
 * Fallback to quaternion feedback (reported in gs_fsw_out_t.fallback, the planner status
 * in plan_status): the plan fails (GS_FSW_FALLBACK_PLAN); the plan needs more than the
 * actuators give (GS_FSW_FALLBACK_LIMITS: wheel momentum |J_i w_ref,i| > h_max, a spin-up
 * time max_i J_i |w0_i|/u_max + u_max/du_max beyond spinup_frac (T - tau), or a
 * spin-family torque bound above half of u_max); or, while tracking, the attitude error
 * exceeds track_err_max (GS_FSW_FALLBACK_TRACKING).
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
 * non-unit quaternion or |w_i| > GS_RATE_MAX; GS_ERR_DT; GS_ERR_NOT_INIT; GS_ERR_NULL
 * with out non-NULL) the torque is the previous command moved towards zero by at most
 * du_max dt_cfg per axis, the dipole is zero, and q_d, w_d keep their last values. No
 * output is ever non-finite.
 *
 * The instance holds one internal pointer (the stepper's pointer to the reference motion);
 * it is re-pointed at every step, so the instance may be copied between steps.
 */
#ifndef GEOSLEW_FSW_H
#define GEOSLEW_FSW_H

#include "geoslew/coning.h"
#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/spin.h"
#include "geoslew/track.h"

typedef enum {
    GS_FSW_CTRL_QF = 0,
    GS_FSW_CTRL_NATURAL = 1,
    GS_FSW_CTRL_SPIN = 2,
    GS_FSW_CTRL_PURESPIN = 3
} gs_fsw_ctrl_t;

typedef enum {
    GS_FSW_END_REST = 0,   /**< stop at the target */
    GS_FSW_END_SPIN = 1    /**< pure spin about body x at spin_v (spin and pure-spin controllers) */
} gs_fsw_end_t;

typedef enum {
    GS_FSW_PHASE_IDLE = 0,     /**< no manoeuvre commanded: zero torque (rate-limited) */
    GS_FSW_PHASE_QF = 1,       /**< quaternion feedback to q_f */
    GS_FSW_PHASE_TRACK = 2,    /**< tracking the planned reference, t < T - tau */
    GS_FSW_PHASE_HOLD = 3,     /**< holding q_f at rest, t >= T - tau */
    GS_FSW_PHASE_SPIN = 4      /**< pure spin about body x, t >= T - tau */
} gs_fsw_phase_t;

typedef enum {
    GS_FSW_FALLBACK_NONE = 0,
    GS_FSW_FALLBACK_PLAN = 1,      /**< the onboard planner returned an error */
    GS_FSW_FALLBACK_LIMITS = 2,    /**< the plan exceeds the actuator limits */
    GS_FSW_FALLBACK_TRACKING = 3   /**< tracking error beyond track_err_max */
} gs_fsw_fallback_t;

typedef struct {
    gs_real_t J[3];          /**< principal inertias for the gains K = k J [kg m^2] */
    gs_real_t J_plan[3];     /**< inertias the planner assumes [kg m^2]; all 0: use J */
    gs_real_t dt;            /**< control period [s], 0 < dt <= 10 */
    gs_real_t k_w_qf, k_q_qf;        /**< quaternion-feedback gains [1/s, 1/s^2] */
    gs_real_t k_w_track, k_q_track;  /**< tracking and hold gains [1/s, 1/s^2] */
    gs_real_t u_max;         /**< per-axis wheel torque limit [N m] */
    gs_real_t du_max;        /**< per-axis torque-rate limit [N m/s] */
    gs_real_t h_max;         /**< per-axis wheel momentum limit [N m s] */
    gs_real_t w_max;         /**< planner bound on |w| [rad/s] */
    gs_real_t tau;           /**< stabilisation time before T [s], >= 0 */
    gs_real_t spinup_frac;   /**< largest spin-up time as a fraction of T - tau, (0, 1] */
    gs_real_t track_err_max; /**< tracking-error fallback threshold [rad]; 0 disables */
    gs_real_t coast_off, coast_on;   /**< coast thresholds on |w - w_d| [rad/s] (track phase only); 0 disables */
    gs_real_t k_desat;       /**< desaturation gain [1/s]; 0 disables */
    gs_real_t dipole_max;    /**< per-axis magnetorquer dipole limit [A m^2] */
    gs_real_t h_wd[3];       /**< desired wheel momentum [N m s, body] */
    uint32_t max_missed;     /**< most consecutive missed cycles bridged, <= 100 */
    int32_t orbital_frame;   /**< nonzero: plan and track relative to the orbit frame */
    gs_real_t k_i_qf, k_i_hold;  /**< integral gains [1/s^3] of quaternion feedback and of the hold
                                      phase (track.h; none while tracking); 0 disables */
    gs_real_t i_max;         /**< integral torque bound per axis [N m], 0 <= i_max <= u_max */
    gs_real_t i_zone;        /**< the integrator runs while the error angle < i_zone [rad]; reset on every phase change */
} gs_fsw_cfg_t;

typedef struct {
    int32_t controller;      /**< gs_fsw_ctrl_t */
    int32_t end;             /**< gs_fsw_end_t */
    gs_real_t q_f[4];        /**< target attitude (unit), body -> reference (or orbit) frame */
    gs_real_t T;             /**< manoeuvre time [s], > 0 */
    gs_real_t spin_v;        /**< spin rate about body x [rad/s] (spin controller, or any end in a spin), > 0 */
} gs_fsw_cmd_t;

typedef struct {
    uint32_t t_ms;           /**< time stamp [ms], monotonic (wraps) */
    gs_real_t q[4];          /**< attitude estimate, body -> inertial */
    gs_real_t w[3];          /**< body rate [rad/s, body] */
    gs_real_t h_w[3];        /**< wheel momentum [N m s, body] (checked when k_desat > 0) */
    gs_real_t b_B[3];        /**< magnetic field [T, body] (checked when k_desat > 0) */
    gs_real_t q_oi[4];       /**< orbit frame -> inertial (checked when orbital_frame) */
    gs_real_t w_oi_I[3];     /**< orbit-frame rate [rad/s, inertial] (checked when orbital_frame) */
} gs_fsw_in_t;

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
} gs_fsw_out_t;

typedef struct {
    gs_fsw_cfg_t cfg;
    gs_track_t track;
    gs_fsw_cmd_t cmd;
    int32_t cmd_pending;
    int32_t phase, fallback, plan_status;
    gs_coning_t ref;
    gs_coning_stepper_t st;
    int32_t st_sync;
    gs_real_t t_switch;      /**< T - tau [s] */
    uint32_t t0_ms, t_prev_ms;
    int32_t have_prev;
    uint32_t d_nom_lo, d_nom_hi;  /**< gaps [ms] the timing check takes as one nominal period */
    gs_real_t q_d[4], w_d[3];
    gs_real_t u[3];
    uint32_t missed, faults;
    int32_t i_phase;         /**< phase the integrator belongs to (reset on a change) */
    uint32_t magic;
    /** Planner scratch, kept in the instance rather than on the stack (target stack budget). */
    union {
        struct { gs_plan_natural_req_t req; gs_plan_natural_out_t out; gs_natural_cfg_t cfg; gs_natural_t nm; } nat;
        struct { gs_plan_spin_req_t req; gs_plan_spin_out_t out; gs_spin_cfg_t cfg; gs_spin_t sp; } spin;
    } scratch;
} gs_fsw_t;

/** Validate and copy cfg, then reset. GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_INERTIA,
 *  GS_ERR_DT (dt outside (0, 10]), GS_ERR_RANGE (a limit or gain out of range),
 *  GS_ERR_CONFIG (max_missed > 100). On error *fsw is unchanged. */
gs_status_t gs_fsw_init(gs_fsw_t *fsw, const gs_fsw_cfg_t *cfg);

/** Back to IDLE: no command, zero torque memory, clock and counters cleared. */
gs_status_t gs_fsw_reset(gs_fsw_t *fsw);

/** Latch a manoeuvre; the next good step plans it from the measured attitude and starts
 *  the clock. GS_ERR_NONFINITE / GS_ERR_NOT_UNIT (q_f), GS_ERR_TIME (T <= 0),
 *  GS_ERR_CONFIG (unknown controller or end, END_SPIN with QF or natural motion),
 *  GS_ERR_RANGE (spin_v <= 0 or > GS_RATE_MAX for the spin controller or an end in a spin). */
gs_status_t gs_fsw_command(gs_fsw_t *fsw, const gs_fsw_cmd_t *cmd);

/** One control cycle. Returns the step status (also in out->status); *out is always
 *  written when out is non-NULL, with the safe output on error (see the file comment). */
gs_status_t gs_fsw_step(gs_fsw_t *fsw, const gs_fsw_in_t *in, gs_fsw_out_t *out);

#endif /* GEOSLEW_FSW_H */
