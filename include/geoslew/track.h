/**
 * @file track.h
 * @brief PD attitude tracking law (thesis eq 4.80-4.81, docs/derivations.md §7) with per-axis torque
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

#include "geoslew/config.h"

#include "geoslew/types.h"

/** Tracking-law configuration: gains, actuator limits, coast switch. */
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

/** Tracking-law instance: its configuration, the rate-limit memory and the coast state. */
typedef struct {
    gs_track_cfg_t cfg;   /**< the validated configuration */
    gs_real_t u_prev[3];  /**< last limited command [N m] (rate-limit memory) */
    int32_t coasting;     /**< nonzero while the coast switch holds the torque off */
    uint32_t magic;       /**< set by a successful init */
    gs_real_t z[3];       /**< integral of the short-way error vector s q_e,vec [rad s], bounded */
    int32_t limited_prev; /**< limited mask of the last command (anti-windup) */
} gs_track_t;

/** One control cycle's outputs. */
typedef struct {
    gs_real_t u[3];        /**< limited torque command [N m, body] */
    gs_real_t u_pd[3];     /**< raw PD torque before the limits [N m, body] */
    gs_real_t w_err;       /**< |w - w_d| [rad/s] */
    gs_real_t angle_err;   /**< attitude error angle 2 atan2(|q_e,vec|, |q_e0|) [rad, 0..pi] */
    int32_t coasting;      /**< nonzero when the torque was switched off this cycle */
    int32_t limited;       /**< bit i set when axis i was saturated or rate-limited */
    gs_real_t u_int[3];    /**< integral torque -k_i J z included in u_pd [N m, body] */
} gs_track_out_t;

/**
 * @brief Validate a configuration.
 * @param[in] cfg the configuration.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_INERTIA (J_i <= 0); GS_ERR_RANGE
 *         (negative gains, u_max or du_max <= 0, coast thresholds negative or
 *         coast_on < coast_off, i_max or i_zone negative, i_max or i_zone = 0 with k_i > 0,
 *         i_max > u_max, or a largest PD torque 2 max_i J_i (2 GS_RATE_MAX k_w + k_q) beyond
 *         the float range).
 */
gs_status_t gs_track_check_cfg(const gs_track_cfg_t *cfg);

/**
 * @brief Raw PD torque with the short-way sign (pure function; docs/derivations.md §7).
 * @param[in]  cfg       a valid configuration (gains and J; as gs_track_check_cfg).
 * @param[in]  q         attitude (body -> reference), unit (re-normalised).
 * @param[in]  w         body rate [rad/s, body axes], |w_i| <= GS_RATE_MAX.
 * @param[in]  q_d       desired attitude, unit.
 * @param[in]  w_d       desired body rate [rad/s], |w_d_i| <= GS_RATE_MAX.
 * @param[out] u         PD torque [N m, body axes].
 * @param[out] w_err     |w - w_d| [rad/s], or NULL.
 * @param[out] angle_err attitude error angle [rad, 0..pi], or NULL.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT; GS_ERR_RANGE; the cfg's
 *         statuses (gs_track_check_cfg). Outputs written only on GS_OK, and then finite.
 */
gs_status_t gs_track_pd(const gs_track_cfg_t *cfg, const gs_real_t q[4], const gs_real_t w[3],
                        const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t u[3],
                        gs_real_t *w_err, gs_real_t *angle_err);

/**
 * @brief Actuator limits (pure): u = clamp(clamp(u_cmd, +-u_max), u_prev +- du_max dt).
 *        The rate limit always holds (|u_i - u_prev_i| <= du_max dt, to float rounding);
 *        |u_i| <= u_max whenever |u_prev_i| <= u_max.
 * @param[in]  cfg     a valid configuration (u_max, du_max; as gs_track_check_cfg).
 * @param[in]  u_cmd   commanded torque [N m], finite.
 * @param[in]  u_prev  previous limited torque [N m], finite.
 * @param[in]  dt      control period [s], > 0.
 * @param[out] u       limited torque [N m]; may alias u_cmd.
 * @param[out] limited bit i set when axis i was changed, or NULL.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_DT (dt not finite or <= 0); GS_ERR_NONFINITE; the
 *         cfg's statuses.
 */
gs_status_t gs_track_limit(const gs_track_cfg_t *cfg, const gs_real_t u_cmd[3], const gs_real_t u_prev[3],
                           gs_real_t dt, gs_real_t u[3], int32_t *limited);

/**
 * @brief Validate cfg, copy it and reset the state.
 * @param[out] tr  the instance; unchanged on error.
 * @param[in]  cfg the configuration.
 * @return GS_OK; GS_ERR_NULL; the statuses of gs_track_check_cfg.
 */
gs_status_t gs_track_init(gs_track_t *tr, const gs_track_cfg_t *cfg);

/**
 * @brief Clear the state: previous command, coast off, integrator zero.
 * @param[in,out] tr     an initialised instance.
 * @param[in]     u_prev previous command [N m] (finite, within +-u_max), or NULL for zero.
 * @return GS_OK; GS_ERR_NULL (tr); GS_ERR_NOT_INIT; GS_ERR_NONFINITE; GS_ERR_RANGE.
 */
gs_status_t gs_track_reset(gs_track_t *tr, const gs_real_t u_prev[3]);

/**
 * @brief One control cycle: PD law, coast switch, limits. The state and *out change only
 *        on GS_OK, and then every output is finite.
 * @param[in,out] tr            an initialised instance.
 * @param[in]     q             attitude, unit.
 * @param[in]     w             body rate [rad/s].
 * @param[in]     q_d           desired attitude, unit.
 * @param[in]     w_d           desired body rate [rad/s].
 * @param[in]     dt            control period [s], > 0.
 * @param[in]     coast_allowed nonzero to let the coast switch act; zero clears the coast
 *                              state.
 * @param[out]    out           the cycle's outputs.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NOT_INIT before a successful init; GS_ERR_DT;
 *         GS_ERR_NONFINITE (also for an instance whose cfg or u_prev was changed since init
 *         to values that overflow); GS_ERR_NOT_UNIT; GS_ERR_RANGE.
 */
gs_status_t gs_track_step(gs_track_t *tr, const gs_real_t q[4], const gs_real_t w[3],
                          const gs_real_t q_d[4], const gs_real_t w_d[3], gs_real_t dt,
                          int32_t coast_allowed, gs_track_out_t *out);

/** Clear the integrator (z = 0) and its anti-windup memory, keeping the rest of the state.
 *  @param tr initialised instance
 *  @return GS_OK, GS_ERR_NULL, GS_ERR_NOT_INIT */
gs_status_t gs_track_reset_integral(gs_track_t *tr);

#endif /* GEOSLEW_TRACK_H */
