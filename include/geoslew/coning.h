/**
 * @file coning.h
 * @brief The motion both reference families share (FORMULAS §2, §3 product forms):
 *        q(t) = q_i (x) exp(t a) (x) exp(b t e_x),
 *        w_B(t) = [a1 + b, a2 cos bt + a3 sin bt, -a2 sin bt + a3 cos bt].
 *
 * exp(t a) turns about a fixed reference direction (the angular momentum for a natural
 * motion), exp(b t e_x) about body x. `gs_natural` and `gs_spin` fill `a` and `b`.
 * Sampling is the onboard hot path: gs_coning_eval costs two sin/cos pairs, the stepper
 * none (angle-addition recurrences, re-anchored on a direct evaluation every
 * GS_CONING_ANCHOR samples, the two rotations half a period apart, so that drift stays
 * bounded and no sample pays for both).
 */
#ifndef GEOSLEW_CONING_H
#define GEOSLEW_CONING_H

#include "geoslew/gsmath.h"

/** Samples between direct re-evaluations in the stepper (bounds recurrence drift). */
#define GS_CONING_ANCHOR 250u

/** Largest t_max [s]: the cap for slow (or zero) rates, whose phase bound would give a
 *  t_max beyond the float range; every time up to it and t0 + k dt near it stay finite. */
#define GS_CONING_T_CAP GS_R(3.0e38)

typedef struct {
    gs_real_t a[3];      /**< rotation rate about the fixed direction, reference-frame axes of q_i [rad/s] */
    gs_real_t b;         /**< rotation rate about body x [rad/s] */
    gs_real_t q_i[4];    /**< start attitude (unit) */
    /* derived by gs_coning_setup */
    gs_real_t amag;      /**< |a| [rad/s] */
    gs_real_t qa[4];     /**< q_i (x) [0, a/|a|] (q_i (x) [0,1,0,0] when a = 0) */
    gs_real_t t_max;     /**< largest t [s] with phases under GS_PHASE_MAX, at most GS_CONING_T_CAP */
} gs_coning_t;

/* The stepper's layout follows GS_FIXED_KERNELS (gsmath.h, automatic per target): build
 * the library and the code that embeds gs_coning_stepper_t (gs_fsw_t) with the same
 * setting. */
#ifdef GS_FIXED_KERNELS
typedef gs_q30_t gs_coning_cs_t;   /**< stepper state: Q30 fixed point (no float work per sample) */
#else
typedef gs_real_t gs_coning_cs_t;
#endif

typedef struct {
    const gs_coning_t *mot;
    gs_real_t t0, dt;     /**< grid start and step [s] */
    uint32_t k;           /**< index of the next sample */
    uint32_t k_max;       /**< last index with t0 + k dt within mot->t_max */
    gs_coning_cs_t ca, sa;   /**< cos, sin of |a| t / 2 */
    gs_coning_cs_t cb, sb;   /**< cos, sin of b t / 2 */
    gs_coning_cs_t dca, dsa; /**< increments for one step */
    gs_coning_cs_t dcb, dsb;
#ifdef GS_FIXED_KERNELS
    gs_real_t w0;            /**< a[0] + b [rad/s] */
    gs_q30_t qi[4], qa[4];   /**< mot->q_i, mot->qa */
    gs_q30_t a1, a2;         /**< mot->a[1], a[2] scaled by 2^-a_exp */
    int32_t a_exp;
#endif
} gs_coning_stepper_t;

/** Fill the derived fields (t_max = 2 GS_PHASE_MAX / max(|a|, |b|), at most
 *  GS_CONING_T_CAP). GS_ERR_NONFINITE, GS_ERR_NOT_UNIT (q_i), GS_ERR_RANGE (a rate
 *  component beyond GS_RATE_MAX, |b| beyond 2 GS_RATE_MAX). mot may be passed with only a,
 *  b, q_i set.
 *
 *  The functions below take a mot prepared by gs_coning_setup and not changed since (the
 *  derived fields must match a, b, q_i). For any other contents they still have no
 *  undefined behaviour and every GS_OK result is finite (gs_coning_eval checks its sample;
 *  gs_coning_stepper_init and gs_coning_sample_grid check the motion's fields against the
 *  bounds that keep every sample finite: GS_ERR_NONFINITE, GS_ERR_RANGE), but the samples
 *  are then not the motion's. */
gs_status_t gs_coning_setup(gs_coning_t *mot);

/** q(t), w_B(t) at one time t [s], 0 <= t <= mot->t_max (GS_ERR_TIME otherwise).
 *  q or w may be NULL when not wanted (and are then neither computed nor checked). */
gs_status_t gs_coning_eval(const gs_coning_t *mot, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/** Start a stepper on the grid t_k = t0 + k dt (dt > 0), k = 0 .. floor((t_max - t0)/dt).
 *  GS_ERR_TIME for a negative t0 or dt <= 0. The stepper keeps a pointer to mot, which
 *  must outlive it and not change while stepping. With GS_FIXED_KERNELS (gsmath.h) the
 *  state is Q30 integers and a sample costs no float arithmetic but the final w scaling. */
gs_status_t gs_coning_stepper_init(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt,
                                   gs_coning_stepper_t *st);

/** Sample at the stepper's current grid time, then advance one step. GS_ERR_TIME once the
 *  grid passes t_max (nothing written, the stepper stays). q or w may be NULL. The samples
 *  are finite by construction (no per-sample check on this hot path) as long as neither
 *  the stepper nor its motion is changed between gs_coning_stepper_init and this call. */
gs_status_t gs_coning_stepper_next(gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3]);

/** n samples on the grid t0 + k dt into q_out[4n] and w_out[3n] (either may be NULL) via
 *  the stepper. The grid and the motion are validated before anything is written; every
 *  sample is then finite. */
gs_status_t gs_coning_sample_grid(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt, uint32_t n,
                                  gs_real_t *q_out, gs_real_t *w_out);

#endif /* GEOSLEW_CONING_H */
