/**
 * @file natural.h
 * @brief Axisymmetric natural (torque-free) motion, docs/derivations.md §2 (thesis Lemma 4).
 *
 * Body x is the symmetry axis, J = diag(J1, Js, Js) [kg m^2]. From w_B(0) = [c, w2, w3]
 * [rad/s] and a start attitude q_i the motion is q(t) = q_i (x) q_mp(t), evaluated in the
 * product form q_mp(t) = exp(t a) (x) exp(sigma2 t e_x), a = J w(0)/Js, sigma2 = c (Js-J1)/Js.
 */
#ifndef GEOSLEW_NATURAL_H
#define GEOSLEW_NATURAL_H

#include "geoslew/config.h"

#include "geoslew/coning.h"

/** Configuration of a natural motion. */
typedef struct {
    gs_real_t J1;        /**< inertia about the symmetry axis body x [kg m^2] */
    gs_real_t Js;        /**< transverse inertia [kg m^2] */
    gs_real_t w0[3];     /**< body rate at t = 0 [rad/s] */
    gs_real_t q_i[4];    /**< start attitude (unit) */
} gs_natural_cfg_t;

/** A natural motion (filled by gs_natural_init). */
typedef struct {
    gs_natural_cfg_t cfg;   /**< the validated configuration (q_i re-normalised) */
    gs_coning_t motion;  /**< derived product-form parameters */
    gs_real_t sigma1;    /**< transverse rate amplitude sqrt(w2^2 + w3^2) [rad/s] */
    gs_real_t sigma2;    /**< body-frame precession rate c (Js - J1)/Js [rad/s] */
    gs_real_t h;         /**< angular momentum |J w(0)| [N m s] */
    gs_real_t energy;    /**< kinetic energy 1/2 w.Jw [J] */
} gs_natural_t;

/**
 * @brief Validate a configuration and derive the motion.
 * @param[out] nm  the motion; unchanged on error.
 * @param[in]  cfg inertias, initial body rate and start attitude.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_INERTIA (J1 or Js <= 0, or J1 > 2 Js,
 *         which no rigid body has); GS_ERR_NOT_UNIT (q_i); GS_ERR_RANGE (|w0_i| > GS_RATE_MAX).
 */
gs_status_t gs_natural_init(gs_natural_t *nm, const gs_natural_cfg_t *cfg);

/**
 * @brief q(t) and w_B(t) at one time, product form (docs/derivations.md §2).
 * @param[in]  nm an initialised motion.
 * @param[in]  t  time [s], 0 <= t <= nm->motion.t_max.
 * @param[out] q  attitude (body -> reference), or NULL.
 * @param[out] w  body rate [rad/s, body axes], or NULL.
 * @return GS_OK; GS_ERR_NULL (nm); GS_ERR_NONFINITE; GS_ERR_TIME outside [0, t_max].
 */
gs_status_t gs_natural_eval(const gs_natural_t *nm, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/**
 * @brief n samples on the grid t0 + k dt by recurrences (gs_coning_sample_grid).
 * @param[in]  nm    an initialised motion.
 * @param[in]  t0    grid start [s], >= 0.
 * @param[in]  dt    grid step [s], > 0.
 * @param[in]  n     number of samples, >= 1, within t_max.
 * @param[out] q_out 4 n attitude components, or NULL.
 * @param[out] w_out 3 n rate components [rad/s], or NULL.
 * @return as gs_coning_sample_grid.
 */
gs_status_t gs_natural_sample_grid(const gs_natural_t *nm, gs_real_t t0, gs_real_t dt, uint32_t n,
                                   gs_real_t *q_out, gs_real_t *w_out);

#endif /* GEOSLEW_NATURAL_H */
