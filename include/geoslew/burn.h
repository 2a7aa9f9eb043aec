/**
 * @file burn.h
 * @brief Feed-forward burns of the optimal execution of natural motion (docs/derivations.md §15):
 *        a saturated, rate-limited spin-up at the start, a torque-free coast, a spin-down
 *        ending at T, as a time warp of the natural motion.
 *
 * Pure maths, no state. A burn is a normalised torque shape g(t) = dr/dt >= 0 on [0, t_b]:
 * a trapezoid with ramps of t_r and plateau g_max = 1 / (t_b - t_r), so that the time rate
 * r(t) = integral of g rises from 0 to 1 and sigma(t) = integral of r. The shape is
 * symmetric, r(t_b - t) = 1 - r(t), hence sigma(t_b) = t_b / 2.
 *
 * The manoeuvre of length T (gs_burn_warp) runs the natural motion N (rate N_w(sigma)) at
 * the warped time sigma(t): r goes 0 -> 1 on [0, t_b], stays 1, and 1 -> 0 on [T - t_b, T];
 * sigma(T) = T - t_b. The reference q_d(t) = N_q(sigma(t)), w_d(t) = r(t) N_w(sigma(t)) is
 * kinematically exact, and for the body whose inertia J makes N torque-free its inverse
 * dynamics reduce to the feed-forward torque u_ff(t) = g(t) J N_w(sigma(t)) [N m, body].
 * Natural motion of the axisymmetric body keeps |J_i N_w,i| <= H and turns the transverse
 * rate at |b| rad/s, so |d(J_i N_w,i)/dsigma| <= D. A burn designed by gs_burn_design(H, D)
 * then keeps |u_ff,i| <= g_max H <= u_lim and
 * |du_ff,i/dt| <= (g_max / t_r) H + g_max^2 D <= du_lim on every axis.
 *
 * gs_burn_plan closes the loop between the burn and the motion: the natural motion
 * reaching q_f at T_c is the one reaching it at T scaled in rate by T / T_c (the end
 * attitude depends on T a and T b only, docs/derivations.md §15), so its momentum bound is
 * H0 T / T_c and the arrival T_c = T - t_b a fixed point.
 */
#ifndef GEOSLEW_BURN_H
#define GEOSLEW_BURN_H

#include "geoslew/config.h"

#include "geoslew/types.h"

/** Largest burn duration [s] gs_burn_design returns (larger: GS_ERR_RANGE). */
#define GS_BURN_T_MAX GS_R(1.0e6)
/** Fixed-point iterations of gs_burn_plan (the contraction factor is about t_b / (T - t_b):
 *  below 1e-2 for the nanosat manoeuvres, 0.4 for burns of a fifth of T). */
#define GS_BURN_PLAN_ITER_MAX 40u

/** A burn: the normalised torque shape of docs/derivations.md §15 (see the file comment). */
typedef struct {
    gs_real_t t_b;    /**< burn duration [s], >= 0 (0: no burn, the warp is the identity) */
    gs_real_t t_r;    /**< ramp time of the trapezoid [s], 0 <= t_r <= t_b / 2 */
    gs_real_t g_max;  /**< plateau of the shape g = dr/dt [1/s], 1 / (t_b - t_r) (0 when t_b = 0) */
} gs_burn_t;

/** Least-time burn (stretched to t_min when that is longer) for a momentum bound H.
 *  @param H       bound on |J_i N_w,i| over the burn [N m s], >= 0
 *  @param D       bound on |d(J_i N_w,i)/dsigma| [N m], >= 0 (the transverse momentum times the
 *                 rate at which natural motion turns it in the body)
 *  @param u_lim   torque bound per axis [N m], > 0
 *  @param du_lim  torque-rate bound per axis [N m/s], > 0
 *  @param t_min   shortest duration wanted [s], >= 0 (the plateau is lengthened to reach it)
 *  @param b       out: the burn (written only on GS_OK)
 *  @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE (any input); GS_ERR_RANGE (a negative H, D
 *          or t_min, u_lim or du_lim not positive, a duration above GS_BURN_T_MAX, a ramp
 *          t_r (H > 0) below the normal range of gs_real_t, or a duration so short that
 *          g_max = 1 / (t_b - t_r) is not finite). */
gs_status_t gs_burn_design(gs_real_t H, gs_real_t D, gs_real_t u_lim, gs_real_t du_lim, gs_real_t t_min,
                           gs_burn_t *b);

/** The up-burn at t: time rate r, shape g = dr/dt and warped time sigma (t clamped to [0, t_b]).
 *  @param b      a burn from gs_burn_design (checked: finite, 0 <= t_r <= t_b / 2)
 *  @param t      time since the burn started [s], finite
 *  @param r      out: time rate, in [0, 1]
 *  @param g      out: shape dr/dt [1/s], in [0, g_max]
 *  @param sigma  out: warped time [s], in [0, t_b / 2]
 *  @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE (t or a field); GS_ERR_RANGE (an invalid burn).
 *          Outputs untouched on error. */
gs_status_t gs_burn_eval(const gs_burn_t *b, gs_real_t t, gs_real_t *r, gs_real_t *g, gs_real_t *sigma);

/** The whole manoeuvre's warp at t: spin-up on [0, t_b], coast, spin-down on [T - t_b, T]
 *  (t clamped to [0, T]; docs/derivations.md §15).
 *  @param b      a burn from gs_burn_design
 *  @param T      manoeuvre length [s], >= 2 t_b
 *  @param t      time since the manoeuvre started [s], finite
 *  @param r      out: time rate in [0, 1] (1 on the coast)
 *  @param g      out: dr/dt [1/s] (>= 0 spinning up, <= 0 spinning down, 0 on the coast)
 *  @param sigma  out: warped time [s], in [0, T - t_b]
 *  @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_RANGE (an invalid burn); GS_ERR_TIME
 *          (T < 2 t_b). Outputs untouched on error. */
gs_status_t gs_burn_warp(const gs_burn_t *b, gs_real_t T, gs_real_t t, gs_real_t *r, gs_real_t *g,
                         gs_real_t *sigma);

/** The burn of a manoeuvre of length T flying the natural motion whose momentum bounds are
 *  H0, D0 at arrival T (docs/derivations.md §15): the fixed point t_b of
 *  t_b = gs_burn_design(H0 s, D0 s^2).t_b with s = T / (T - t_b), the rate scale of the
 *  motion reaching the same attitude at T - t_b.
 *  @param H0      momentum bound of the motion at arrival T [N m s], >= 0
 *  @param D0      its turning bound [N m], >= 0
 *  @param T       manoeuvre length [s], > 0
 *  @param u_lim   torque bound per axis [N m], > 0
 *  @param du_lim  torque-rate bound per axis [N m/s], > 0
 *  @param b       out: the burn, designed for H0 s, D0 s^2 (written only on GS_OK)
 *  @param scale   out: s = T / (T - t_b) >= 1 (written only on GS_OK)
 *  @return GS_OK; GS_ERR_NULL; GS_ERR_NONFINITE; GS_ERR_RANGE (inputs as gs_burn_design, T
 *          not positive); GS_ERR_TIME (the burns do not fit: 2 t_b >= T);
 *          GS_ERR_NO_CONVERGENCE (no fixed point within GS_BURN_PLAN_ITER_MAX iterations). */
gs_status_t gs_burn_plan(gs_real_t H0, gs_real_t D0, gs_real_t T, gs_real_t u_lim, gs_real_t du_lim,
                         gs_burn_t *b, gs_real_t *scale);

#endif /* GEOSLEW_BURN_H */
