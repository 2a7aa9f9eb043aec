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

typedef struct {
    gs_real_t v;        /**< spin rate about body x [rad/s] */
    gs_real_t zeta;     /**< transverse rate amplitude [rad/s] */
    gs_real_t psi;      /**< alpha - v [rad/s] */
    gs_real_t beta;     /**< transverse rate phase at t = 0 [rad] */
    gs_real_t q_i[4];   /**< start attitude (unit) */
} gs_spin_cfg_t;

typedef struct {
    gs_spin_cfg_t cfg;
    gs_coning_t motion;
    gs_real_t alpha;    /**< v + psi [rad/s] */
} gs_spin_t;

/** Validate and derive. GS_ERR_NONFINITE, GS_ERR_NOT_UNIT, GS_ERR_RANGE (a rate beyond
 *  GS_RATE_MAX or |beta| > 64 pi). On error *sp is unchanged. */
gs_status_t gs_spin_init(gs_spin_t *sp, const gs_spin_cfg_t *cfg);

/** q(t), w_B(t) at t [s], 0 <= t <= sp->motion.t_max. q or w may be NULL. */
gs_status_t gs_spin_eval(const gs_spin_t *sp, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/** n samples on t0 + k dt into q_out[4n], w_out[3n] by recurrences. */
gs_status_t gs_spin_sample_grid(const gs_spin_t *sp, gs_real_t t0, gs_real_t dt, uint32_t n,
                                gs_real_t *q_out, gs_real_t *w_out);

/** Torque N(t) = J dw/dt + w x J w [N m, body] that the reference needs (eq 5.43).
 *  GS_ERR_INERTIA for a non-positive inertia. */
gs_status_t gs_spin_torque(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t t, gs_real_t N[3]);

/** F2 = integral over [0, T] of |N|^2 dt [N^2 m^2 s], closed form (eq 5.44), smooth
 *  through alpha -> 0. GS_ERR_TIME for T < 0 or beyond t_max. */
gs_status_t gs_spin_f2(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t T, gs_real_t *F2);

/** The spin-family member equal to the axisymmetric natural motion (J1, Js, w0, q_i):
 *  v = c, zeta = sigma1, psi = -J1 c/Js, beta = atan2(w2, w3). GS_ERR_NONFINITE,
 *  GS_ERR_INERTIA (as gs_natural_init), GS_ERR_RANGE (|w0_i| > GS_RATE_MAX), GS_ERR_NOT_UNIT. */
gs_status_t gs_spin_from_natural(gs_real_t J1, gs_real_t Js, const gs_real_t w0[3],
                                 const gs_real_t q_i[4], gs_spin_cfg_t *out);

/** Pure spin at constant body rate w [rad/s] from q0 (eq 5.37): q(t) = q0 (x) exp(t w). */
gs_status_t gs_purespin_eval(const gs_real_t w[3], const gs_real_t q0[4], gs_real_t t, gs_real_t q[4]);

#endif /* GEOSLEW_SPIN_H */
