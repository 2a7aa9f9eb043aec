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

typedef struct {
    gs_real_t J1;        /**< inertia about the symmetry axis body x [kg m^2] */
    gs_real_t Js;        /**< transverse inertia [kg m^2] */
    gs_real_t w0[3];     /**< body rate at t = 0 [rad/s] */
    gs_real_t q_i[4];    /**< start attitude (unit) */
} gs_natural_cfg_t;

typedef struct {
    gs_natural_cfg_t cfg;
    gs_coning_t motion;  /**< derived product-form parameters */
    gs_real_t sigma1;    /**< transverse rate amplitude sqrt(w2^2 + w3^2) [rad/s] */
    gs_real_t sigma2;    /**< body-frame precession rate c (Js - J1)/Js [rad/s] */
    gs_real_t h;         /**< angular momentum |J w(0)| [N m s] */
    gs_real_t energy;    /**< kinetic energy 1/2 w.Jw [J] */
} gs_natural_t;

/** Validate cfg and derive. GS_ERR_INERTIA (J1 or Js <= 0, or J1 > 2 Js, which no rigid
 *  body has), GS_ERR_NONFINITE, GS_ERR_NOT_UNIT (q_i), GS_ERR_RANGE (|w0_i| > GS_RATE_MAX).
 *  On error *nm is unchanged. */
gs_status_t gs_natural_init(gs_natural_t *nm, const gs_natural_cfg_t *cfg);

/** q(t) and w_B(t) [rad/s] at t [s] (0 <= t <= nm->motion.t_max, else GS_ERR_TIME).
 *  q or w may be NULL. */
gs_status_t gs_natural_eval(const gs_natural_t *nm, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/** n samples on t0 + k dt into q_out[4n], w_out[3n] by recurrences (gs_coning_sample_grid). */
gs_status_t gs_natural_sample_grid(const gs_natural_t *nm, gs_real_t t0, gs_real_t dt, uint32_t n,
                                   gs_real_t *q_out, gs_real_t *w_out);

#endif /* GEOSLEW_NATURAL_H */
