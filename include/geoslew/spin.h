/**
 * @file spin.h
 * @brief Spin-repointing family (docs/derivations.md §3, thesis Lemma 6), pure spin (§4), the
 *        theoretical torque N(t) and its closed-form cost F2 (§5).
 *
 * w1 = v, w2 = zeta sin(alpha t + beta), w3 = zeta cos(alpha t + beta), alpha = v + psi;
 * q(t) = q_i (x) exp(t [-psi, zeta sin beta, zeta cos beta]) (x) exp(alpha t e_x).
 * Inertias J = [J1, J2, J3] are principal [kg m^2], body x first.
 */
#ifndef GEOSLEW_SPIN_H
#define GEOSLEW_SPIN_H

#include "geoslew/config.h"

#include "geoslew/coning.h"

/** Parameters of a spin-repointing family member. */
typedef struct {
    gs_real_t v;        /**< spin rate about body x [rad/s] */
    gs_real_t zeta;     /**< transverse rate amplitude [rad/s] */
    gs_real_t psi;      /**< alpha - v [rad/s] */
    gs_real_t beta;     /**< transverse rate phase at t = 0 [rad] */
    gs_real_t q_i[4];   /**< start attitude (unit) */
} gs_spin_cfg_t;

/** A spin-repointing motion (filled by gs_spin_init). */
typedef struct {
    gs_spin_cfg_t cfg;    /**< the validated parameters (q_i re-normalised) */
    gs_coning_t motion;   /**< derived product-form parameters */
    gs_real_t alpha;    /**< v + psi [rad/s] */
} gs_spin_t;

/**
 * @brief Validate the parameters and derive the motion.
 * @param[out] sp  the motion; unchanged on error.
 * @param[in]  cfg spin rate, transverse amplitude and phase, psi, start attitude.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT (q_i); GS_ERR_RANGE (a rate
 *         beyond GS_RATE_MAX or |beta| > 64 pi).
 */
gs_status_t gs_spin_init(gs_spin_t *sp, const gs_spin_cfg_t *cfg);

/**
 * @brief q(t) and w_B(t) at one time (docs/derivations.md §3).
 * @param[in]  sp an initialised motion.
 * @param[in]  t  time [s], 0 <= t <= sp->motion.t_max.
 * @param[out] q  attitude, or NULL.
 * @param[out] w  body rate [rad/s], or NULL.
 * @return GS_OK; GS_ERR_NULL (sp); GS_ERR_NONFINITE; GS_ERR_TIME outside [0, t_max].
 */
gs_status_t gs_spin_eval(const gs_spin_t *sp, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/**
 * @brief n samples on the grid t0 + k dt by recurrences (gs_coning_sample_grid).
 * @param[in]  sp    an initialised motion.
 * @param[in]  t0    grid start [s], >= 0.
 * @param[in]  dt    grid step [s], > 0.
 * @param[in]  n     number of samples, >= 1, within t_max.
 * @param[out] q_out 4 n attitude components, or NULL.
 * @param[out] w_out 3 n rate components [rad/s], or NULL.
 * @return as gs_coning_sample_grid.
 */
gs_status_t gs_spin_sample_grid(const gs_spin_t *sp, gs_real_t t0, gs_real_t dt, uint32_t n,
                                gs_real_t *q_out, gs_real_t *w_out);

/**
 * @brief Torque N(t) = J dw/dt + w x J w that the reference needs (eq 5.43,
 *        docs/derivations.md §5).
 * @param[in]  sp an initialised motion.
 * @param[in]  J  principal inertias [kg m^2], > 0.
 * @param[in]  t  time [s], 0 <= t <= t_max.
 * @param[out] N  torque [N m, body axes].
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE (input or overflow); GS_ERR_INERTIA for a
 *         non-positive inertia; GS_ERR_TIME outside [0, t_max].
 */
gs_status_t gs_spin_torque(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t t, gs_real_t N[3]);

/**
 * @brief F2 = integral over [0, T] of |N|^2 dt, closed form (eq 5.44 corrected,
 *        docs/derivations.md §5), smooth through alpha -> 0.
 * @param[in]  sp an initialised motion.
 * @param[in]  J  principal inertias [kg m^2], > 0.
 * @param[in]  T  horizon [s], 0 <= T <= t_max.
 * @param[out] F2 the cost [N^2 m^2 s].
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE (input or overflow); GS_ERR_INERTIA;
 *         GS_ERR_TIME for T < 0 or beyond t_max.
 */
gs_status_t gs_spin_f2(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t T, gs_real_t *F2);

/**
 * @brief The spin-family member equal to an axisymmetric natural motion
 *        (docs/derivations.md §3): v = c, zeta = sigma1, psi = -J1 c/Js, beta = atan2(w2, w3).
 * @param[in]  J1  inertia about body x [kg m^2].
 * @param[in]  Js  transverse inertia [kg m^2].
 * @param[in]  w0  body rate at t = 0 [rad/s].
 * @param[in]  q_i start attitude, unit.
 * @param[out] out the member's parameters.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_INERTIA (as gs_natural_init);
 *         GS_ERR_RANGE (|w0_i| > GS_RATE_MAX); GS_ERR_NOT_UNIT.
 */
gs_status_t gs_spin_from_natural(gs_real_t J1, gs_real_t Js, const gs_real_t w0[3],
                                 const gs_real_t q_i[4], gs_spin_cfg_t *out);

/**
 * @brief Pure spin at a constant body rate (eq 5.37, docs/derivations.md §4):
 *        q(t) = q0 (x) exp(t w).
 * @param[in]  w  body rate [rad/s], components within GS_RATE_MAX.
 * @param[in]  q0 attitude at t = 0, unit.
 * @param[in]  t  time [s], >= 0, with |w| t <= 2 GS_PHASE_MAX.
 * @param[out] q  attitude at t.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT; GS_ERR_RANGE (a rate
 *         component); GS_ERR_TIME (negative t or phase too large).
 */
gs_status_t gs_purespin_eval(const gs_real_t w[3], const gs_real_t q0[4], gs_real_t t, gs_real_t q[4]);

#endif /* GEOSLEW_SPIN_H */
