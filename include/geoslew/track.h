/**
 * @file track.h
 * @brief PD attitude tracking law (thesis eq 4.80-4.81, FORMULAS §7) with per-axis torque
 *        saturation, torque-rate limit and an optional coast switch-off with hysteresis.
 *
 *   q_e = q_d* (x) q           (body-frame error, short way: sign(q_e0) applied)
 *   w_e = w - w_d              [rad/s, body axes]
 *   u   = -K_w w_e - K_q q_e,vec,   K_w = k_w J, K_q = k_q J  (J diagonal, principal axes)
 *   u   = ratelimit(sat(u, u_max), u_prev, du_max dt)   [N m, body axes]
 *
 * Attitudes map body components to the reference frame (v_R = R(q) v_B). The pure
 * functions gs_track_pd and gs_track_limit carry the maths; the gs_track_t instance only
 * keeps the previous command (for the rate limit) and the coast state.
 */
#ifndef GEOSLEW_TRACK_H
#define GEOSLEW_TRACK_H

#include "geoslew/types.h"

typedef struct {
    gs_real_t J[3];       /**< principal inertias used for the gains [kg m^2], > 0 */
    gs_real_t k_w;        /**< rate gain [1/s], >= 0 */
    gs_real_t k_q;        /**< attitude gain [1/s^2], >= 0 */
    gs_real_t u_max;      /**< per-axis torque saturation [N m], > 0 */
    gs_real_t du_max;     /**< per-axis torque-rate limit [N m/s], > 0 */
    gs_real_t coast_off;  /**< coast: torque off while |w_e| < coast_off [rad/s]; 0 disables */
    gs_real_t coast_on;   /**< coast: torque back on once |w_e| > coast_on [rad/s], >= coast_off */
} gs_track_cfg_t;

typedef struct {
    gs_track_cfg_t cfg;
    gs_real_t u_prev[3];  /**< last limited command [N m] (rate-limit memory) */
    int32_t coasting;     /**< nonzero while the coast switch holds the torque off */
    uint32_t magic;       /**< set by a successful init */
} gs_track_t;

typedef struct {
    gs_real_t u[3];        /**< limited torque command [N m, body] */
    gs_real_t u_pd[3];     /**< raw PD torque before the limits [N m, body] */
    gs_real_t w_err;       /**< |w - w_d| [rad/s] */
    gs_real_t angle_err;   /**< attitude error angle 2 atan2(|q_e,vec|, |q_e0|) [rad, 0..pi] */
    int32_t coasting;      /**< nonzero when the torque was switched off this cycle */
    int32_t limited;       /**< bit i set when axis i was saturated or rate-limited */
} gs_track_out_t;

/** Validate a configuration: GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_INERTIA (J_i <= 0),
 *  GS_ERR_RANGE (negative gains, u_max or du_max <= 0, coast thresholds negative or
 *  coast_on < coast_off, or a largest PD torque 2 max_i J_i (2 GS_RATE_MAX k_w + k_q)
 *  beyond the float range). */
gs_status_t gs_track_check_cfg(const gs_track_cfg_t *cfg);

/** Raw PD torque u [N m] with the short-way sign (pure). cfg as gs_track_check_cfg; q,
 *  q_d unit (re-normalised); |w_i|, |w_d_i| <= GS_RATE_MAX. w_err [rad/s] and angle_err
 *  [rad, 0..pi] may be NULL. GS_ERR_NONFINITE / GS_ERR_NOT_UNIT / GS_ERR_RANGE / the cfg
 *  statuses; outputs written only on GS_OK, and then finite. */
gs_status_t gs_track_pd(const gs_track_cfg_t *cfg, const gs_real_t q[4], const gs_real_t w[3],
                        const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t u[3],
                        gs_real_t *w_err, gs_real_t *angle_err);

/** Actuator limits (pure): u = clamp(clamp(u_cmd, +-u_max), u_prev +- du_max dt).
 *  cfg as gs_track_check_cfg (its statuses otherwise); dt [s] > 0 (GS_ERR_DT otherwise);
 *  u_cmd and u_prev finite. The rate limit always holds (|u_i - u_prev_i| <= du_max dt, to
 *  float rounding); |u_i| <= u_max whenever |u_prev_i| <= u_max. limited (may be NULL)
 *  gets the bit mask of the axes that were changed. */
gs_status_t gs_track_limit(const gs_track_cfg_t *cfg, const gs_real_t u_cmd[3], const gs_real_t u_prev[3],
                           gs_real_t dt, gs_real_t u[3], int32_t *limited);

/** Validate cfg, copy it and reset. On error *tr is unchanged. */
gs_status_t gs_track_init(gs_track_t *tr, const gs_track_cfg_t *cfg);

/** Clear the state: previous command u_prev [N m] (NULL for zero; must be finite and
 *  within +-u_max), coast off. */
gs_status_t gs_track_reset(gs_track_t *tr, const gs_real_t u_prev[3]);

/** One control cycle of length dt [s]: PD law, coast switch (only when coast_allowed is
 *  nonzero; otherwise the coast state is cleared), limits. The state and *out change only
 *  on GS_OK, and then every output is finite (GS_ERR_NONFINITE for an instance whose cfg
 *  or u_prev was changed since init to values that overflow). GS_ERR_NOT_INIT before a
 *  successful init. */
gs_status_t gs_track_step(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                          const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                          int32_t coast_allowed, gs_track_out_t *out);

#endif /* GEOSLEW_TRACK_H */
