/**
 * @file coning.h
 * @brief The motion both reference families share (docs/derivations.md §2, §3 product forms):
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

#include "geoslew/config.h"

#include "geoslew/gsmath.h"

/** Samples between direct re-evaluations in the stepper (bounds recurrence drift). */
#define GS_CONING_ANCHOR 250u

/** Largest t_max [s]: the cap for slow (or zero) rates, whose phase bound would give a
 *  t_max beyond the float range; every time up to it and t0 + k dt near it stay finite. */
#define GS_CONING_T_CAP GS_R(3.0e38)

/** A coning motion q(t) = q_i (x) exp(t a) (x) exp(b t e_x): set a, b, q_i, then
 *  gs_coning_setup fills the derived fields. */
typedef struct {
    gs_real_t a[3];      /**< rotation rate about the fixed direction, reference-frame axes of q_i [rad/s] */
    gs_real_t b;         /**< rotation rate about body x [rad/s] */
    gs_real_t q_i[4];    /**< start attitude (unit) */
    /* derived by gs_coning_setup */
    gs_real_t amag;      /**< |a| [rad/s] */
    gs_real_t qa[4];     /**< q_i (x) [0, a/|a|] (q_i (x) [0,1,0,0] when a = 0) */
    gs_real_t t_max;     /**< largest t [s] with phases under GS_PHASE_MAX, at most GS_CONING_T_CAP */
} gs_coning_t;

/* The stepper's layout follows GS_FIXED_KERNELS, recorded in geoslew/config.h when the
 * library is configured, so the code that embeds gs_coning_stepper_t (gs_fsw_t) sees the
 * library's layout (gs_sizeof(GS_SIZEOF_CONING_STEPPER, ...) reports it). */
#ifdef GS_FIXED_KERNELS
typedef gs_q30_t gs_coning_cs_t;   /**< stepper state: Q30 fixed point (no float work per sample) */
#else
typedef gs_real_t gs_coning_cs_t;  /**< stepper state: gs_real_t */
#endif

/** Sampler of a coning motion on a uniform time grid by angle-addition recurrences. */
typedef struct {
    const gs_coning_t *mot;   /**< the motion (not owned) */
    gs_real_t t0;         /**< grid start [s] */
    gs_real_t dt;         /**< grid step [s] */
    uint32_t k;           /**< index of the next sample */
    uint32_t k_max;       /**< last index with t0 + k dt within mot->t_max */
    gs_coning_cs_t ca;    /**< cos of |a| t / 2 */
    gs_coning_cs_t sa;    /**< sin of |a| t / 2 */
    gs_coning_cs_t cb;    /**< cos of b t / 2 */
    gs_coning_cs_t sb;    /**< sin of b t / 2 */
    gs_coning_cs_t dca;   /**< cos of |a| dt / 2 (one step) */
    gs_coning_cs_t dsa;   /**< sin of |a| dt / 2 */
    gs_coning_cs_t dcb;   /**< cos of b dt / 2 */
    gs_coning_cs_t dsb;   /**< sin of b dt / 2 */
#ifdef GS_FIXED_KERNELS
    gs_real_t w0;            /**< a[0] + b [rad/s] */
    gs_q30_t qi[4], qa[4];   /**< mot->q_i, mot->qa */
    gs_q30_t a1, a2;         /**< mot->a[1], a[2] scaled by 2^-a_exp */
    int32_t a_exp;
#endif
} gs_coning_stepper_t;

/**
 * @brief Validate a, b, q_i and fill the derived fields (amag, qa, t_max =
 *        2 GS_PHASE_MAX / max(|a|, |b|), at most GS_CONING_T_CAP).
 *
 * The functions below take a mot prepared by gs_coning_setup and not changed since (the
 * derived fields must match a, b, q_i). For any other contents they still have no
 * undefined behaviour and every GS_OK result is finite (gs_coning_eval checks its sample;
 * gs_coning_stepper_init and gs_coning_sample_grid check the motion's fields against the
 * bounds that keep every sample finite: GS_ERR_NONFINITE, GS_ERR_RANGE), but the samples
 * are then not the motion's.
 * @param[in,out] mot the motion, with only a, b and q_i needed on input.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_NOT_UNIT (q_i); GS_ERR_RANGE (a rate
 *         component beyond GS_RATE_MAX, |b| beyond 2 GS_RATE_MAX). On error *mot is unchanged.
 */
gs_status_t gs_coning_setup(gs_coning_t *mot);

/**
 * @brief q(t) and w_B(t) at one time by direct evaluation (two sin/cos pairs).
 * @param[in]  mot a set-up motion.
 * @param[in]  t   time [s], 0 <= t <= mot->t_max.
 * @param[out] q   attitude (body -> reference), or NULL when not wanted (then neither
 *                 computed nor checked).
 * @param[out] w   body rate [rad/s, body axes], or NULL.
 * @return GS_OK (every written sample finite); GS_ERR_NULL (mot); GS_ERR_NONFINITE;
 *         GS_ERR_TIME outside [0, t_max].
 */
gs_status_t gs_coning_eval(const gs_coning_t *mot, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);

/**
 * @brief Start a stepper on the grid t_k = t0 + k dt, k = 0 .. floor((t_max - t0)/dt).
 *
 * The stepper keeps a pointer to mot, which must outlive it and not change while stepping.
 * With GS_FIXED_KERNELS the state is Q30 integers and a sample costs no float arithmetic
 * but the final scaling of w.
 * @param[in]  mot a set-up motion.
 * @param[in]  t0  grid start [s], >= 0.
 * @param[in]  dt  grid step [s], > 0.
 * @param[out] st  the stepper.
 * @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_TIME for a negative t0, dt <= 0, or
 *         t0 or dt beyond t_max.
 */
gs_status_t gs_coning_stepper_init(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt,
                                   gs_coning_stepper_t *st);

/**
 * @brief Sample at the stepper's current grid time, then advance one step. The samples are
 *        finite by construction (no per-sample check on this hot path) as long as neither
 *        the stepper nor its motion is changed between gs_coning_stepper_init and this call.
 * @param[in,out] st the stepper (advanced on GS_OK only).
 * @param[out]    q  attitude at the grid time, or NULL.
 * @param[out]    w  body rate [rad/s], or NULL.
 * @return GS_OK; GS_ERR_NULL (st, or a stepper without a motion); GS_ERR_TIME once the
 *         grid passes t_max (nothing written, the stepper stays).
 */
gs_status_t gs_coning_stepper_next(gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3]);

/**
 * @brief n samples on the grid t0 + k dt through the stepper; the grid and the motion are
 *        validated before anything is written, and every sample is then finite.
 * @param[in]  mot   a set-up motion.
 * @param[in]  t0    grid start [s], >= 0.
 * @param[in]  dt    grid step [s], > 0.
 * @param[in]  n     number of samples, >= 1, with t0 + (n - 1) dt <= t_max.
 * @param[out] q_out 4 n attitude components (sample-major), or NULL.
 * @param[out] w_out 3 n rate components [rad/s], or NULL.
 * @return GS_OK; GS_ERR_NULL (mot); GS_ERR_NONFINITE; GS_ERR_RANGE for n = 0 or a motion
 *         outside its bounds; GS_ERR_TIME for a grid outside [0, t_max].
 */
gs_status_t gs_coning_sample_grid(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt, uint32_t n,
                                  gs_real_t *q_out, gs_real_t *w_out);

#endif /* GEOSLEW_CONING_H */
