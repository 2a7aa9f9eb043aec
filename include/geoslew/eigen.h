/**
 * @file eigen.h
 * @brief Eigen-axis rest-to-rest slew with a rate-limited bang-coast-bang rate profile
 *        (docs/derivations.md §14): the structure of the least accumulated motor torque
 *        with zero-momentum wheels (docs/derivations.md §11).
 *
 * The body turns about the fixed unit axis e (body axes, the same in the reference frame
 * during the slew) of the short-way rotation q_i* (x) q_f = [cos(theta/2), e sin(theta/2)],
 * 0 <= theta <= pi:
 *
 *   q(t) = q_i (x) [cos(phi(t)/2), e sin(phi(t)/2)],   w(t) = phi'(t) e,   w'(t) = phi''(t) e.
 *
 * phi is a bang-coast-bang profile with limited jerk: the acceleration ramps at +-jerk
 * for t_r, holds a_pk for t_b - 2 t_r, ramps back to zero (spin-up, duration t_b), the rate
 * coasts at w_c, and the spin-down mirrors the spin-up, ending at rest at T with
 * phi(T) = theta. The body torque of the reference, J e phi'' + phi'^2 (e x J e): its part
 * J e phi'' is sized within frac u_max per axis and its rate within frac du_max, and the
 * whole, the gyroscopic term included, is checked within u_max and du_max per axis (on the
 * bounds max_i |J_i e_i| a_pk + max_i |(e x J e)_i| w_c^2 and its rate, reported as u_peak
 * and du_peak; fuzz_eigen found u_peak above frac u_max by the gyroscopic term). Design (gs_eigen_design, docs/derivations.md §14): the least coast
 * rate that arrives at T under these limits, i.e. the shortest burns; closed form (the root
 * of a quadratic) when the burn reaches the acceleration limit, otherwise the root of a
 * cubic by a safeguarded Newton iteration of at most GS_EIGEN_ITER_MAX steps.
 * The motor torque of the reference with zero-momentum wheels is J e phi'' (two pulses of
 * area |J e| w_c), so its accumulated motor torque is 2 |J e| w_c >= 2 |J e| theta / T.
 *
 * Frames: attitudes map body components to the reference frame (v_R = R(q) v_B); rates in
 * body axes; times from the start of the profile. No heap, no recursion, bounded loops.
 */
#ifndef GEOSLEW_EIGEN_H
#define GEOSLEW_EIGEN_H

#include "geoslew/config.h"

#include "geoslew/types.h"

/** Most Newton steps of the design's cubic (small slews whose burns never reach the
 *  acceleration limit); the bisection safeguard halves the bracket on every rejected step,
 *  so the bound also covers a float bracket of 2^-40 of its start. */
#define GS_EIGEN_ITER_MAX 40u

/** Largest profile time T accepted by gs_eigen_design [s]. */
#define GS_EIGEN_T_MAX GS_R(1.0e6)

/** A profile request (gs_eigen_design validates it). */
typedef struct {
    gs_real_t J[3];      /**< principal inertias [kg m^2], > 0 (the torque limits are per principal axis) */
    gs_real_t u_max;     /**< per-axis body torque limit [N m], > 0 */
    gs_real_t du_max;    /**< per-axis torque-rate limit [N m/s], > 0 */
    gs_real_t frac;      /**< fraction of u_max and du_max the reference may use, in (0, 1]; the rest is left to the feedback */
    gs_real_t q_i[4];    /**< start attitude (unit), body -> reference, at rest */
    gs_real_t q_f[4];    /**< target attitude (unit), reached at rest at T */
    gs_real_t T;         /**< arrival time [s], 0 < T <= GS_EIGEN_T_MAX */
} gs_eigen_req_t;

/** A designed eigen-axis profile (filled by gs_eigen_design; read only afterwards). */
typedef struct {
    gs_real_t J[3];      /**< inertias of the request [kg m^2] */
    gs_real_t q_i[4];    /**< start attitude (unit) */
    gs_real_t e[3];      /**< unit eigen-axis [body axes] ([1, 0, 0] when theta = 0) */
    gs_real_t theta;     /**< slew angle [rad], 0..pi */
    gs_real_t T;         /**< arrival [s] */
    gs_real_t t_r;       /**< jerk ramp duration [s], 0 < t_r <= t_b / 2 (0 when theta = 0) */
    gs_real_t t_b;       /**< burn (spin-up, and spin-down) duration [s], 2 t_b <= T */
    gs_real_t a_pk;      /**< peak angular acceleration phi'' [rad/s^2] */
    gs_real_t jerk;      /**< jerk a_pk / t_r [rad/s^3] */
    gs_real_t w_c;       /**< coast rate phi' [rad/s] */
    gs_real_t th_b;      /**< angle turned by one burn, w_c t_b / 2 [rad] */
    gs_real_t u_peak;    /**< largest per-axis body torque of the reference [N m] (bound, <= u_max; its sized part max_i |J_i e_i| a_pk <= frac u_max up to rounding) */
    gs_real_t du_peak;   /**< largest per-axis torque rate of the reference [N m/s] (bound, <= du_max) */
    gs_real_t h_peak;    /**< largest per-axis momentum J_i |e_i| w_c of the reference [N m s] */
    uint32_t iters;      /**< Newton steps the design took (0: closed form) */
    uint32_t magic;      /**< set by a successful gs_eigen_design */
} gs_eigen_t;

/**
 * @brief Design the least-coast-rate eigen-axis profile arriving at T (docs/derivations.md §14).
 * @param[in]  req the request (units in gs_eigen_req_t).
 * @param[out] p   the profile; written only on GS_OK; must not overlap *req.
 * @return GS_OK (every field finite, the reference torque and torque rate within u_max and
 *         du_max per axis, 2 t_b <= T); GS_ERR_NULL; GS_ERR_NONFINITE (a non-finite
 *         input, or the momentum bound h_peak overflowing); GS_ERR_NOT_UNIT (q_i or q_f); GS_ERR_INERTIA (J_i <= 0); GS_ERR_TIME
 *         (T <= 0 or > GS_EIGEN_T_MAX); GS_ERR_RANGE (u_max, du_max <= 0, frac outside (0, 1],
 *         the slew not reachable in T under the limits, the coast rate above GS_RATE_MAX,
 *         or the gyroscopic torque putting the reference over u_max or du_max);
 *         GS_ERR_NO_CONVERGENCE (the cubic's iteration cap; not reached: the iteration
 *         starts within sqrt(2) of the root and takes at most 6 steps over the extreme
 *         limits of tests/test_eigen_edges.py, tools/coverage_exceptions.md COV-60).
 */
gs_status_t gs_eigen_design(const gs_eigen_req_t *req, gs_eigen_t *p);

/**
 * @brief The scalar profile phi(t), phi'(t), phi''(t) (docs/derivations.md §14).
 * @param[in]  p   a designed profile.
 * @param[in]  t   time from the start [s], finite, >= 0 (t >= T gives theta, 0, 0).
 * @param[out] phi   angle [rad], or NULL.
 * @param[out] dphi  rate [rad/s], or NULL.
 * @param[out] ddphi acceleration [rad/s^2], or NULL.
 * @return GS_OK; GS_ERR_NULL (p); GS_ERR_NOT_INIT (p not designed); GS_ERR_NONFINITE (t, or a non-finite result from an instance changed after its design);
 *         GS_ERR_TIME (t < 0). Outputs untouched on error.
 */
gs_status_t gs_eigen_profile(const gs_eigen_t *p, gs_real_t t, gs_real_t *phi, gs_real_t *dphi, gs_real_t *ddphi);

/**
 * @brief Attitude, body rate and body angular acceleration of the slew at t.
 * @param[in]  p  a designed profile.
 * @param[in]  t  time from the start [s], finite, >= 0.
 * @param[out] q  attitude (unit, body -> reference), or NULL.
 * @param[out] w  body rate phi' e [rad/s, body], or NULL.
 * @param[out] dw body angular acceleration phi'' e [rad/s^2, body], or NULL.
 * @return as gs_eigen_profile. Outputs may not alias each other.
 */
gs_status_t gs_eigen_eval(const gs_eigen_t *p, gs_real_t t, gs_real_t q[4], gs_real_t w[3], gs_real_t dw[3]);

/**
 * @brief The PD reference of the slew on one control cycle [t, t + dt] with the feed-forward
 *        torque folded into the rate reference (docs/derivations.md §14): q_d = q(t) and
 *        w_d = w(t) + u_ff / (k_w J_g), u_ff = J e (phi'(t + dt) - phi'(t)) / dt + w(t) x J w(t),
 *        so that the PD law u = -k_w J_g (w - w_d) - k_q J_g q_e,vec of track.h (gains K = k J_g)
 *        applies u_ff plus the feedback on the tracking error, u_ff held over the cycle.
 * @param[in]  p    a designed profile (its J gives the feed-forward torque).
 * @param[in]  J_g  the inertias of the PD gains [kg m^2], > 0.
 * @param[in]  k_w  the PD rate gain [1/s], >= 0; 0 gives no feed-forward (w_d = w(t)).
 * @param[in]  t    time from the start [s], finite, >= 0.
 * @param[in]  dt   control period [s], finite, > 0.
 * @param[out] q_d  attitude reference (unit).
 * @param[out] w_d  rate reference [rad/s, body].
 * @return GS_OK (outputs finite); GS_ERR_NULL; GS_ERR_NOT_INIT; GS_ERR_NONFINITE (an input,
 *         or a non-finite result); GS_ERR_TIME (t < 0); GS_ERR_INERTIA (J_g_i <= 0);
 *         GS_ERR_RANGE (k_w < 0, dt <= 0). Outputs untouched on error.
 */
gs_status_t gs_eigen_track_ref(const gs_eigen_t *p, const gs_real_t J_g[3], gs_real_t k_w, gs_real_t t,
                               gs_real_t dt, gs_real_t q_d[4], gs_real_t w_d[3]);

#endif /* GEOSLEW_EIGEN_H */
