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
 * functions gs_track_pd and gs_track_limit carry the maths; the gs_track_t instance
 * keeps the previous command (for the rate limit), the coast state and the integrator.
 *
 * Disturbance rejection (optional, k_i > 0; docs/derivations.md §7): integral action on the
 * attitude error with anti-windup, for the hold phases and quaternion feedback,
 *
 *   r    = (k_w - sqrt(max(k_w^2 - 2 k_q, 0))) / 2    slowest root of the PD loop [1/s]
 *   z_i <- clamp(z_i + (s q_e,i + w_e,i / (2 r)) dt, +-z_max_i),  z_max_i = i_max / (k_i J_i)  [rad s]
 *   u_i  = u_pd,i - k_i J_i z_i                                                            [N m]
 *
 * (1 / (2 r) is taken as 0 when r = 0). The integrand vanishes along the slow mode of the
 * PD approach (theta' = -r theta with q_e = theta / 2), so an approach does not wind the
 * integrator up, while a constant offset from a disturbance is integrated; the integral
 * torque is bounded by i_max per axis. The integrator runs only while the
 * error angle is inside i_zone [rad] (a large slew does not wind it up), not while the coast
 * switch holds the torque off, and not on an axis whose previous command was limited
 * (saturated or rate-limited) when the update would grow |z_i| (conditional integration).
 * It starts at zero on init and reset and is cleared by gs_track_reset_integral (the flight
 * module calls it on every phase change). A constant disturbance torque d then leaves no
 * attitude offset (instead of the PD offset 2 d / (k_q J)) as long as |d_i| < i_max.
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
    gs_real_t k_i;        /**< integral gain [1/s^3], >= 0; 0 disables the integrator */
    gs_real_t i_max;      /**< bound of the integral torque per axis [N m], >= 0 (> 0 when k_i > 0) */
    gs_real_t i_zone;     /**< the integrator runs while the error angle < i_zone [rad], >= 0 (> 0 when k_i > 0) */
} gs_track_cfg_t;

typedef struct {
    gs_track_cfg_t cfg;
    gs_real_t u_prev[3];  /**< last limited command [N m] (rate-limit memory) */
    int32_t coasting;     /**< nonzero while the coast switch holds the torque off */
    uint32_t magic;       /**< set by a successful init */
    gs_real_t z[3];       /**< integral of the short-way error vector s q_e,vec [rad s], bounded */
    int32_t limited_prev; /**< limited mask of the last command (anti-windup) */
} gs_track_t;

typedef struct {
    gs_real_t u[3];        /**< limited torque command [N m, body] */
    gs_real_t u_pd[3];     /**< raw PD torque before the limits [N m, body] */
    gs_real_t w_err;       /**< |w - w_d| [rad/s] */
    gs_real_t angle_err;   /**< attitude error angle 2 atan2(|q_e,vec|, |q_e0|) [rad, 0..pi] */
    int32_t coasting;      /**< nonzero when the torque was switched off this cycle */
    int32_t limited;       /**< bit i set when axis i was saturated or rate-limited */
    gs_real_t u_int[3];    /**< integral torque -k_i J z included in u_pd [N m, body] */
} gs_track_out_t;

/** Validate a configuration: GS_ERR_NULL, GS_ERR_NONFINITE, GS_ERR_INERTIA (J_i <= 0),
 *  GS_ERR_RANGE (negative gains, u_max or du_max <= 0, coast thresholds negative or
 *  coast_on < coast_off, i_max or i_zone negative, i_max or i_zone = 0 with k_i > 0, i_max > u_max). */
gs_status_t gs_track_check_cfg(const gs_track_cfg_t *cfg);

/** Raw PD torque u [N m] with the short-way sign (pure). q, q_d unit (re-normalised);
 *  |w_i|, |w_d_i| <= GS_RATE_MAX. w_err [rad/s] and angle_err [rad] may be NULL.
 *  GS_ERR_NONFINITE / GS_ERR_NOT_UNIT / GS_ERR_RANGE; outputs written only on GS_OK. */
gs_status_t gs_track_pd(const gs_track_cfg_t *cfg, const gs_real_t q[4], const gs_real_t w[3],
                        const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t u[3],
                        gs_real_t *w_err, gs_real_t *angle_err);

/** Actuator limits (pure): u = clamp(clamp(u_cmd, +-u_max), u_prev +- du_max dt).
 *  dt [s] > 0 (GS_ERR_DT otherwise); u_prev must be finite. limited (may be NULL) gets
 *  the bit mask of the axes that were changed. */
gs_status_t gs_track_limit(const gs_track_cfg_t *cfg, const gs_real_t u_cmd[3], const gs_real_t u_prev[3],
                           gs_real_t dt, gs_real_t u[3], int32_t *limited);

/** Validate cfg, copy it and reset. On error *tr is unchanged. */
gs_status_t gs_track_init(gs_track_t *tr, const gs_track_cfg_t *cfg);

/** Clear the state: previous command u_prev [N m] (NULL for zero; must be finite and
 *  within +-u_max), coast off, integrator zero. */
gs_status_t gs_track_reset(gs_track_t *tr, const gs_real_t u_prev[3]);

/** One control cycle of length dt [s]: PD law, coast switch (only when coast_allowed is
 *  nonzero; otherwise the coast state is cleared), limits. The state and *out change only
 *  on GS_OK. GS_ERR_NOT_INIT before a successful init. */
gs_status_t gs_track_step(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                          const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                          int32_t coast_allowed, gs_track_out_t *out);

/** Clear the integrator (z = 0) and its anti-windup memory, keeping the rest of the state.
 *  @param tr initialised instance
 *  @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT */
gs_status_t gs_track_reset_integral(gs_track_t *tr);

#endif /* GEOSLEW_TRACK_H */
