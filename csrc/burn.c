/* Feed-forward burns of the optimal execution of natural motion (include/geoslew/burn.h,
 * docs/derivations.md §15). Pure maths: no state, bounded loops, total. */
#include "geoslew/burn.h"

#include "burn_internal.h"
#include "geoslew/gsmath.h"

#define GS_BURN_SIXTH GS_R(0.16666666666666667)
/* Shortest ramp of a burn with H > 0 [s]: the smallest normal number of gs_real_t. A
 * subnormal t_r = H g / (du_lim - D g^2) has a relative rounding of up to 2^-149 / t_r, and
 * the rate bound (g_max / t_r) H + g_max^2 D with it (fuzz_burn, float: du_lim = FLT_MAX,
 * t_r = 2.8e-44 s, rate 1.02 du_lim). */
#ifdef GS_REAL_DOUBLE
#define GS_BURN_T_R_MIN 2.2250738585072014e-308
#else
#define GS_BURN_T_R_MIN 1.17549435e-38f
#endif

static int fin(gs_real_t x) { return gs_isfinite(x) ? 1 : 0; }

/* A burn as gs_burn_design returns it: finite, 0 <= t_r <= t_b / 2, t_b <= GS_BURN_T_MAX,
 * g_max = 1 / (t_b - t_r) > 0 when t_b > 0. */
static gs_status_t burn_check(const gs_burn_t *b)
{
    if (!fin(b->t_b) || !fin(b->t_r) || !fin(b->g_max)) { return GS_ERR_NONFINITE; }
    if (b->t_b < GS_R(0.0) || b->t_b > GS_BURN_T_MAX || b->t_r < GS_R(0.0) ||
        b->t_r > GS_R(0.5) * b->t_b || b->g_max < GS_R(0.0)) {
        return GS_ERR_RANGE;
    }
    if (b->t_b > GS_R(0.0) && !(b->g_max > GS_R(0.0))) { return GS_ERR_RANGE; }
    return GS_OK;
}

gs_status_t gs_burn_design(gs_real_t H, gs_real_t D, gs_real_t u_lim, gs_real_t du_lim, gs_real_t t_min,
                           gs_burn_t *b)
{
    gs_real_t g = GS_R(0.0), t_r = GS_R(0.0), tb = GS_R(0.0), den, inv;
    if (b == 0) { return GS_ERR_NULL; }
    if (!fin(H) || !fin(D) || !fin(u_lim) || !fin(du_lim) || !fin(t_min)) { return GS_ERR_NONFINITE; }
    if (H < GS_R(0.0) || D < GS_R(0.0) || t_min < GS_R(0.0) || !(u_lim > GS_R(0.0)) || !(du_lim > GS_R(0.0)) ||
        t_min > GS_BURN_T_MAX) {
        return GS_ERR_RANGE;
    }
    if (H > GS_R(0.0)) {
        /* least t_b = t_r + 1/g with t_r = g H / (du_lim - D g^2) (rate bound tight): the
         * unconstrained minimum g*^2 = 2 du_lim / (H + 2 D + sqrt(H^2 + 8 H D)) (below the
         * triangle's du_lim / (H + D), so t_r g < 1), or the torque bound g = u_lim / H when
         * that is smaller (docs/derivations.md §15) */
        /* formed without squares or the quotient x = g*^2, which under- or overflow where g*
         * itself is a normal number, giving a g above the optimum whose ramp then broke the
         * rate bound (fuzz_burn, float: H = D = u_lim = du_lim = FLT_MIN, H^2 underflowed,
         * rate 1.33 du_lim; H = 2.1e-38, D = 0, du_lim = 7.5e37, x overflowed, rate 5 du_lim):
         * sqrt(H^2 + 8 H D) = sqrt(H) sqrt(H + 8 D), g* = sqrt(du_lim) (sqrt(2) / sqrt(den)),
         * whose only rounding to +inf is that of a g* above the largest real */
        const gs_real_t den_g = H + GS_R(2.0) * D + gs_sqrt(H) * gs_sqrt(H + GS_R(8.0) * D);
        g = gs_sqrt(du_lim) * (GS_R(1.4142135623730951) / gs_sqrt(den_g));
        if (u_lim / H < g) { g = u_lim / H; }
        den = du_lim - D * g * g;
        t_r = (den > GS_R(0.0)) ? H * g / den : GS_R(0.0);
        inv = GS_R(1.0) / g;
        if (t_r > inv) { t_r = inv; }   /* the triangle (D = 0), up to rounding */
        tb = t_r + inv;
        /* a momentum too small (or large) for a positive, finite duration in this precision
         * is out of range (the bounds could not be shown to hold). The other bounds of a
         * burn follow: g >= 0 (a root, or u_lim / H > 0) and g = 0 gives inv = +inf, tb =
         * +inf; t_r >= 0 is at most inv after the clamp, and a NaN or +inf t_r makes tb NaN
         * or +inf, so a finite tb has a finite t_r; and t_r + inv >= 2 t_r, so (rounding is
         * monotone) tb >= 2 t_r, t_r <= tb / 2 */
        if (!fin(g) || !fin(tb) || !(t_r >= GS_BURN_T_R_MIN) || tb > GS_BURN_T_MAX) {
            return GS_ERR_RANGE;
        }
    }
    /* stretched: the same ramps, a longer plateau (both bounds only loosen) */
    if (t_min > tb) {
        if (!(t_r > GS_R(0.0))) { t_r = GS_R(0.5) * t_min; }
        tb = t_min;
    }
    /* a duration so short (t_min, or H, near the smallest subnormal) that the plateau
     * 1 / (t_b - t_r) overflows is out of range too (fuzz_burn: H = 0, t_min = 2^-141 s
     * gave GS_OK with g_max = +inf) */
    g = (tb > GS_R(0.0)) ? GS_R(1.0) / (tb - t_r) : GS_R(0.0);
    if (!fin(g)) { return GS_ERR_RANGE; }
    b->t_b = tb;
    b->t_r = t_r;
    b->g_max = g;
    return GS_OK;
}

/* The up-burn on a checked burn, t in [0, t_b] (docs/derivations.md §15). The ramp slope
 * g_max / t_r is never formed: it overflowed for short burns (fuzz_burn: t_b = 1e-20 s,
 * t_r = 5e-21 s, g_max = 1.3e20 / s from gs_burn_design gave r = g = NaN at t = 0), so the
 * ramp is g_max (t / t_r) with t / t_r in [0, 1]. */
static void burn_up(const gs_burn_t *b, gs_real_t t, gs_real_t *r, gs_real_t *g, gs_real_t *sigma)
{
    const gs_real_t gm = b->g_max, tr = b->t_r;
    gs_real_t v, u, x;
    if (!(b->t_b > GS_R(0.0))) { *r = GS_R(1.0); *g = GS_R(0.0); *sigma = GS_R(0.0); return; }
    v = b->t_b - t;
    if (t <= tr) {
        x = (tr > GS_R(0.0)) ? t / tr : GS_R(0.0);   /* t <= tr: in [0, 1] */
        *g = gm * x; *r = GS_R(0.5) * (gm * t) * x; *sigma = (gm * t) * t * x * GS_BURN_SIXTH;
    } else if (v <= tr) {
        x = (tr > GS_R(0.0)) ? v / tr : GS_R(0.0);   /* 0 <= v <= tr: in [0, 1] (v = 0 when tr = 0) */
        *g = gm * x; *r = GS_R(1.0) - GS_R(0.5) * (gm * v) * x;
        *sigma = t - GS_R(0.5) * b->t_b + (gm * v) * v * x * GS_BURN_SIXTH;
    } else {
        u = t - tr;
        *g = gm;
        *r = gm * (GS_R(0.5) * tr + u);
        /* g_max (t_r^2 / 6 + t_r u / 2 + u^2 / 2) with g_max applied first: the products of
         * two durations underflowed for short burns (fuzz_burn: t_b = 2.3e-23 s gave
         * sigma = 0 on the plateau instead of 1e-25 s) */
        *sigma = (gm * tr) * (tr * GS_BURN_SIXTH + GS_R(0.5) * u) + GS_R(0.5) * (gm * u) * u;
    }
    /* clamp the rounding: r in [0, 1], sigma in [0, t_b / 2] */
    *r = (*r < GS_R(0.0)) ? GS_R(0.0) : ((*r > GS_R(1.0)) ? GS_R(1.0) : *r);
    if (*sigma > GS_R(0.5) * b->t_b) { *sigma = GS_R(0.5) * b->t_b; }
    if (*sigma < GS_R(0.0)) { *sigma = GS_R(0.0); }   /* GCOVR_EXCL_BR_LINE COV-40 */
}

gs_status_t gs_burn_eval(const gs_burn_t *b, gs_real_t t, gs_real_t *r, gs_real_t *g, gs_real_t *sigma)
{
    gs_status_t st;
    if (b == 0 || r == 0 || g == 0 || sigma == 0) { return GS_ERR_NULL; }
    st = burn_check(b);
    if (st != GS_OK) { return st; }
    if (!fin(t)) { return GS_ERR_NONFINITE; }
    burn_up(b, (t < GS_R(0.0)) ? GS_R(0.0) : ((t > b->t_b) ? b->t_b : t), r, g, sigma);
    return GS_OK;
}

gs_status_t gs_burn_warp(const gs_burn_t *b, gs_real_t T, gs_real_t t, gs_real_t *r, gs_real_t *g,
                         gs_real_t *sigma)
{
    gs_status_t st;
    if (b == 0 || r == 0 || g == 0 || sigma == 0) { return GS_ERR_NULL; }
    st = burn_check(b);
    if (st != GS_OK) { return st; }
    if (!fin(T) || !fin(t)) { return GS_ERR_NONFINITE; }
    if (!(T >= GS_R(2.0) * b->t_b)) { return GS_ERR_TIME; }
    gsb_warp_trusted(b, T, t, r, g, sigma);
    return GS_OK;
}

void gsb_warp_trusted(const gs_burn_t *b, gs_real_t T, gs_real_t t, gs_real_t *r, gs_real_t *g, gs_real_t *sigma)
{
    gs_real_t rr, gg, ss;
    const gs_real_t tc = (t < GS_R(0.0)) ? GS_R(0.0) : ((t > T) ? T : t);   /* clamped to [0, T] */
    if (tc < b->t_b) {
        burn_up(b, tc, &rr, &gg, &ss);
    } else if (tc > T - b->t_b) {
        burn_up(b, T - tc, &rr, &gg, &ss);
        gg = -gg;
        ss = (T - b->t_b) - ss;
    } else {
        rr = GS_R(1.0); gg = GS_R(0.0); ss = tc - GS_R(0.5) * b->t_b;
    }
    *r = rr; *g = gg; *sigma = ss;
}

gs_status_t gs_burn_plan(gs_real_t H0, gs_real_t D0, gs_real_t T, gs_real_t u_lim, gs_real_t du_lim,
                         gs_burn_t *b, gs_real_t *scale)
{
    gs_burn_t d;
    gs_real_t t = GS_R(0.0), s = GS_R(1.0), t_f;
    gs_status_t st;
    uint32_t k;
    int conv = 0;
    if (b == 0 || scale == 0) { return GS_ERR_NULL; }
    if (!fin(H0) || !fin(D0) || !fin(T) || !fin(u_lim) || !fin(du_lim)) { return GS_ERR_NONFINITE; }
    if (!(T > GS_R(0.0)) || T > GS_BURN_T_MAX) { return GS_ERR_RANGE; }
    if (H0 > GS_R(0.0) && D0 >= GS_R(0.0) && u_lim > GS_R(0.0)) {
        /* start from the closed form of the torque-bound regime (g = u_lim / H): there
         * t_r = u_lim / (du_lim - D0 u_lim^2 / H0^2) does not depend on s, and t_b = H0 s /
         * u_lim + t_r with s = T / (T - t_b) is the smaller root of
         * t_b^2 - (T + t_r) t_b + T (H0 / u_lim + t_r) = 0 (docs/derivations.md §15); the
         * loop below confirms it in one design, or iterates when the regime is the other */
        const gs_real_t q = H0 / u_lim, den = du_lim - D0 * u_lim * u_lim / (H0 * H0);
        if (fin(q) && fin(den) && den > GS_R(0.0)) {
            const gs_real_t tr = u_lim / den, B = T + tr, c = T * (q + tr), disc = B * B - GS_R(4.0) * c;
            if (fin(tr) && fin(disc) && disc > GS_R(0.0)) {
                const gs_real_t t0 = GS_R(2.0) * c / (B + gs_sqrt(disc));
                if (t0 > GS_R(0.0) && GS_R(2.0) * t0 < T) { t = t0; }   /* false for NaN, inf */
            }
        }
    }
    /* t_b(s(t)) is increasing in t and about t_b / (T - t_b) steep: the iterates approach
     * the fixed point monotonically; the last is then lengthened by a relative 1e-4 so that
     * the burn designed for its own scale (not longer: a contraction) is stretched onto it */
    for (k = 0u; k < GS_BURN_PLAN_ITER_MAX; ++k) {
        s = T / (T - t);
        st = gs_burn_design(H0 * s, D0 * s * s, u_lim, du_lim, GS_R(0.0), &d);
        if (st != GS_OK) { return st; }
        if (!(GS_R(2.0) * d.t_b < T)) { return GS_ERR_TIME; }
        if (gs_fabs(d.t_b - t) <= GS_R(1.0e-5) * d.t_b) { conv = 1; t = d.t_b; break; }
        t = d.t_b;
    }
    if (!conv) { return GS_ERR_NO_CONVERGENCE; }
    t_f = t * GS_R(1.0001);
    if (!(GS_R(2.0) * t_f < T)) { return GS_ERR_TIME; }
    s = T / (T - t_f);
    st = gs_burn_design(H0 * s, D0 * s * s, u_lim, du_lim, t_f, &d);
    if (st != GS_OK) { return st; }
    if (!(d.t_b <= t_f)) { return GS_ERR_NO_CONVERGENCE; }   /* defensive: the map is increasing */
    d.t_b = t_f;   /* exactly: sigma(T) = T - t_f is the arrival the motion was scaled to */
    d.g_max = (t_f > GS_R(0.0)) ? GS_R(1.0) / (t_f - d.t_r) : GS_R(0.0);
    *b = d;
    *scale = s;
    return GS_OK;
}
