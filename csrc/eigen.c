/* Eigen-axis rest-to-rest slew with a rate-limited bang-coast-bang profile
 * (include/geoslew/eigen.h, docs/derivations.md §14). */
#include "geoslew/eigen.h"

#include "quat_inline.h"

#define GS_EIGEN_MAGIC 0x3E16A815u
/* |q_vec| of the relative rotation below this: no slew (theta < 2e-12 rad). */
#define GS_EIGEN_N_MIN GS_R(1.0e-12)
/* relative step that ends the cubic's Newton iteration (a few float / double ulps) */
#ifdef GS_REAL_DOUBLE
#define GS_EIGEN_REL_TOL (1.0e-14)
#define GS_EIGEN_SHRINK (1.0 - 1.0e-12)
#else
#define GS_EIGEN_REL_TOL (4.0e-7f)
#define GS_EIGEN_SHRINK (1.0f - 1.0e-5f)
#endif
/* (GS_EIGEN_SHRINK: the design's acceleration and jerk limits are taken this much inside
 * frac u_max and frac du_max, so that the rounding of the burn shape rebuilt from the
 * coast rate never puts the checked peaks over the limits at frac = 1) */

static gs_real_t max3(gs_real_t a, gs_real_t b, gs_real_t c) { return gs_max(a, gs_max(b, c)); }

/* The burn's smallest time s = t_b / 2 with j s^2 (T - 2 s) = theta on [0, s_hi], s_hi <= T/4,
 * where the left side increases (derivative 2 j s (T - 3 s) > 0): Newton from
 * min(s_hi, s_up) with a bisection safeguard on the bracket [lo, hi]. s_up = sqrt(2 theta / (j T))
 * bounds the root from above (T - 2 s >= T / 2 on [0, T/4]), within sqrt(2) of it, so that
 * Newton starts near the root however small it is against T (docs/derivations.md §14). */
static gs_status_t solve_triangle(gs_real_t j, gs_real_t T, gs_real_t theta, gs_real_t s_hi, gs_real_t *s_out,
                                  uint32_t *iters)
{
    /* as two roots: 2 theta / T >= 4e-18 and j <= the largest real, so neither underflows */
    const gs_real_t s_up = gs_sqrt(GS_R(2.0) * theta / T) / gs_sqrt(j);
    gs_real_t lo = GS_R(0.0), hi = s_hi, s = gs_min(s_up, s_hi);   /* s_hi when s_up is not below it */
    uint32_t k;
    for (k = 0u; k < GS_EIGEN_ITER_MAX; ++k) {   /* GCOVR_EXCL_BR_LINE COV-60 */
        const gs_real_t g = j * s * s * (T - GS_R(2.0) * s) - theta;
        const gs_real_t dg = GS_R(2.0) * j * s * (T - GS_R(3.0) * s);
        gs_real_t sn;
        if (g > GS_R(0.0)) { hi = s; } else if (g < GS_R(0.0)) { lo = s; } else { *s_out = s; *iters = k; return GS_OK; }
        sn = (dg > GS_R(0.0)) ? s - g / dg : GS_R(0.5) * (lo + hi);   /* GCOVR_EXCL_BR_LINE COV-60 */
        /* converged: a Newton step within a few ulps (checked before the safeguard, which
         * would otherwise bisect the whole bracket when the step lands on its end) */
        if (gs_fabs(sn - s) <= GS_EIGEN_REL_TOL * s || (hi - lo) <= GS_EIGEN_REL_TOL * hi) {   /* GCOVR_EXCL_BR_LINE COV-60 */
            *s_out = (sn > lo && sn <= hi) ? sn : s; *iters = k + 1u; return GS_OK;   /* GCOVR_EXCL_BR_LINE COV-60 */
        }
        if (!(sn > lo && sn < hi)) { sn = GS_R(0.5) * (lo + hi); }   /* GCOVR_EXCL_BR_LINE COV-60 */
        s = sn;
    }
    return GS_ERR_NO_CONVERGENCE;   /* GCOVR_EXCL_LINE COV-60 */
}

gs_status_t gs_eigen_design(const gs_eigen_req_t *req, gs_eigen_t *p)
{
    gs_eigen_t o;
    gs_real_t qi[4], qf[4], Q[4], n, inv, m, G, a, j, inv_a, t_j, s_hi, Je[3], c[3];
    gs_status_t st;
    uint32_t i;
    if (req == 0 || p == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(req->J, 3u) || !gs_isfinite(req->u_max) || !gs_isfinite(req->du_max) ||
        !gs_isfinite(req->frac) || !gs_all_finite(req->q_i, 4u) || !gs_all_finite(req->q_f, 4u) ||
        !gs_isfinite(req->T)) {
        return GS_ERR_NONFINITE;
    }
    st = gsq_check_unit(req->q_i, qi);
    if (st == GS_OK) { st = gsq_check_unit(req->q_f, qf); }
    if (st != GS_OK) { return st; }
    if (!(req->J[0] > GS_R(0.0)) || !(req->J[1] > GS_R(0.0)) || !(req->J[2] > GS_R(0.0))) { return GS_ERR_INERTIA; }
    if (!(req->T > GS_R(0.0)) || req->T > GS_EIGEN_T_MAX) { return GS_ERR_TIME; }
    if (!(req->u_max > GS_R(0.0)) || !(req->du_max > GS_R(0.0)) || !(req->frac > GS_R(0.0)) ||
        req->frac > GS_R(1.0)) {
        return GS_ERR_RANGE;
    }
    gs_copy(req->J, o.J, 3u);
    gs_copy(qi, o.q_i, 4u);
    o.T = req->T;
    o.iters = 0u;
    /* the short-way relative rotation q_i* (x) q_f = [cos(theta/2), e sin(theta/2)] */
    gsq_conj(qi, Q);
    gsq_mul_unit(Q, qf, Q);   /* both unit (checked): the Q30 kernel on cores without an FPU */
    if (Q[0] < GS_R(0.0)) { Q[0] = -Q[0]; Q[1] = -Q[1]; Q[2] = -Q[2]; Q[3] = -Q[3]; }
    n = gsv_norm(&Q[1]);
    if (!(n > GS_EIGEN_N_MIN)) {
        o.e[0] = GS_R(1.0); o.e[1] = GS_R(0.0); o.e[2] = GS_R(0.0);
        o.theta = GS_R(0.0); o.t_r = GS_R(0.0); o.t_b = GS_R(0.0); o.a_pk = GS_R(0.0);
        o.jerk = GS_R(0.0); o.w_c = GS_R(0.0); o.th_b = GS_R(0.0);
        o.u_peak = GS_R(0.0); o.du_peak = GS_R(0.0); o.h_peak = GS_R(0.0);
        o.magic = GS_EIGEN_MAGIC;
        *p = o;
        return GS_OK;
    }
    inv = GS_R(1.0) / n;
    o.e[0] = Q[1] * inv; o.e[1] = Q[2] * inv; o.e[2] = Q[3] * inv;
    o.theta = GS_R(2.0) * gs_atan2_unit(n, Q[0]);   /* n >= 0, Q[0] >= 0 */
    for (i = 0u; i < 3u; ++i) { Je[i] = o.J[i] * o.e[i]; }
    gsv_cross(o.e, Je, c);     /* gyroscopic direction: the torque w x J w = phi'^2 (e x J e) */
    m = max3(gs_fabs(Je[0]), gs_fabs(Je[1]), gs_fabs(Je[2]));
    G = max3(gs_fabs(c[0]), gs_fabs(c[1]), gs_fabs(c[2]));
    /* limits of phi'' and phi''' from the per-axis torque and torque-rate limits */
    inv = GS_EIGEN_SHRINK * req->frac / m;
    a = inv * req->u_max;
    j = inv * req->du_max;
    t_j = req->u_max / req->du_max;   /* a / j */
    inv_a = GS_R(1.0) / a;
    s_hi = gs_min(t_j, GS_R(0.25) * o.T);
    if (!(gs_isfinite(a) && gs_isfinite(j) && gs_isfinite(t_j) && gs_isfinite(inv_a))) { return GS_ERR_RANGE; }
    if (o.theta <= j * s_hi * s_hi * (o.T - GS_R(2.0) * s_hi)) {
        /* the burn never reaches a: triangular acceleration, t_b = 2 s (a cubic in s) */
        gs_real_t s = GS_R(0.0);
        st = solve_triangle(j, o.T, o.theta, s_hi, &s, &o.iters);
        if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-60 */
        o.t_b = GS_R(2.0) * s;
        o.t_r = s;
    } else if (t_j < GS_R(0.25) * o.T) {
        /* trapezoid: theta = w (T - t_j) - w^2 / a, the smaller root in its stable form */
        const gs_real_t A = o.T - t_j;
        const gs_real_t D = A * A - GS_R(4.0) * o.theta * inv_a;
        gs_real_t w;
        if (!(D >= GS_R(0.0))) { return GS_ERR_RANGE; }
        w = GS_R(2.0) * o.theta / (A + gs_sqrt(D));
        o.t_b = w * inv_a + t_j;
        o.t_r = gs_min(t_j, GS_R(0.5) * o.t_b);
    } else {
        return GS_ERR_RANGE;   /* more than the largest turn with t_c = 0 */
    }
    if (!(GS_R(2.0) * o.t_b <= o.T) || !(o.t_r > GS_R(0.0))) { return GS_ERR_RANGE; }
    /* the coast rate that makes the profile arrive exactly at theta, and the burn shape that
     * reaches it in t_b with ramps t_r (equal to the limits up to rounding) */
    o.w_c = o.theta / (o.T - o.t_b);
    o.a_pk = o.w_c / (o.t_b - o.t_r);
    o.jerk = o.a_pk / o.t_r;
    o.th_b = GS_R(0.5) * o.w_c * o.t_b;
    if (!(o.w_c <= GS_RATE_MAX)) { return GS_ERR_RANGE; }
    /* per-axis bounds, max_i of each term (|J_i e_i| <= m, |(e x J e)_i| <= G): torque
     * m a_pk + G w_c^2, its rate m jerk + 2 G w_c a_pk, momentum m w_c */
    o.u_peak = m * o.a_pk + G * o.w_c * o.w_c;
    o.du_peak = m * o.jerk + GS_R(2.0) * G * o.w_c * o.a_pk;
    o.h_peak = m * o.w_c;
    if (!(o.u_peak <= req->u_max) || !(o.du_peak <= req->du_max)) { return GS_ERR_RANGE; }
    /* the rest is finite here: e (|Q_vec| / n with n > GS_EIGEN_N_MIN), theta in [0, pi],
     * 0 <= t_b <= T / 2 and w_c <= GS_RATE_MAX (checked above; T - t_b >= T / 2 > 0),
     * th_b = w_c t_b / 2; a_pk and jerk because m > 0 (a finite) and u_peak >= m a_pk,
     * du_peak >= m jerk passed their limits. The momentum m w_c can overflow (J near the
     * largest real, h_peak <= pi u_max) */
    if (!gs_isfinite(o.h_peak)) { return GS_ERR_NONFINITE; }
    o.magic = GS_EIGEN_MAGIC;
    *p = o;
    return GS_OK;
}

/* First half of a burn, 0 <= t <= t_b / 2: jerk ramp on [0, t_r], then a_pk. */
static void half_burn(const gs_eigen_t *p, gs_real_t t, gs_real_t *f, gs_real_t *df, gs_real_t *ddf)
{
    if (t <= p->t_r) {
        *ddf = p->jerk * t;
        *df = GS_R(0.5) * p->jerk * t * t;
        *f = p->jerk * t * t * t / GS_R(6.0);
    } else {
        const gs_real_t tau = t - p->t_r;
        const gs_real_t w_r = GS_R(0.5) * p->a_pk * p->t_r;
        *ddf = p->a_pk;
        *df = w_r + p->a_pk * tau;
        *f = p->a_pk * p->t_r * p->t_r / GS_R(6.0) + w_r * tau + GS_R(0.5) * p->a_pk * tau * tau;
    }
}

/* Spin-up, 0 <= t <= t_b: the second half mirrors the first (phi'' symmetric about t_b/2). */
static void spin_up(const gs_eigen_t *p, gs_real_t t, gs_real_t *f, gs_real_t *df, gs_real_t *ddf)
{
    if (t <= GS_R(0.5) * p->t_b) {
        half_burn(p, t, f, df, ddf);
    } else {
        gs_real_t g, dg, ddg;
        half_burn(p, p->t_b - t, &g, &dg, &ddg);
        *f = p->w_c * t - p->th_b + g;
        *df = p->w_c - dg;
        *ddf = ddg;
    }
}

static void profile(const gs_eigen_t *p, gs_real_t t, gs_real_t *f, gs_real_t *df, gs_real_t *ddf)
{
    if (!(t < p->T) || !(p->t_b > GS_R(0.0))) {
        *f = (t < p->T) ? GS_R(0.0) : p->theta; *df = GS_R(0.0); *ddf = GS_R(0.0);
    } else if (t <= p->t_b) {
        spin_up(p, t, f, df, ddf);
    } else if (t < p->T - p->t_b) {
        *f = p->th_b + p->w_c * (t - p->t_b); *df = p->w_c; *ddf = GS_R(0.0);
    } else {
        /* T - t can exceed t_b by the rounding of T - t_b (t >= the rounded T - t_b): the burn
         * is evaluated at most at t_b, never extrapolated (fuzz_eigen: T = 8183 s,
         * t_b = 3.8e-3 s, t_r = 1.2e-39 s, so jerk = 2.8e37 rad/s^3 at T - t = t_b + 1.2e-4 s
         * gave phi = 8.7e24 rad) */
        gs_real_t g, dg, ddg;
        spin_up(p, gs_min(p->T - t, p->t_b), &g, &dg, &ddg);
        *f = p->theta - g; *df = dg; *ddf = -ddg;
    }
}

static gs_status_t check_t(const gs_eigen_t *p, gs_real_t t)
{
    if (p == 0) { return GS_ERR_NULL; }
    if (p->magic != GS_EIGEN_MAGIC) { return GS_ERR_NOT_INIT; }
    if (!gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    if (t < GS_R(0.0)) { return GS_ERR_TIME; }
    return GS_OK;
}

gs_status_t gs_eigen_profile(const gs_eigen_t *p, gs_real_t t, gs_real_t *phi, gs_real_t *dphi, gs_real_t *ddphi)
{
    gs_real_t r[3];
    gs_status_t st = check_t(p, t);
    if (st != GS_OK) { return st; }
    profile(p, t, &r[0], &r[1], &r[2]);
    st = gsq_finite(r, 3u);   /* an instance changed after its design */
    if (st != GS_OK) { return st; }
    if (phi != 0) { *phi = r[0]; }
    if (dphi != 0) { *dphi = r[1]; }
    if (ddphi != 0) { *ddphi = r[2]; }
    return GS_OK;
}

/* q_i (x) [cos(phi/2), e sin(phi/2)] */
static void attitude(const gs_eigen_t *p, gs_real_t phi, gs_real_t q[4])
{
    gs_real_t s, c, r[4];
    gs_sincos(GS_R(0.5) * phi, &s, &c);
    r[0] = c; r[1] = p->e[0] * s; r[2] = p->e[1] * s; r[3] = p->e[2] * s;
    gsq_mul_unit(p->q_i, r, q);
}

gs_status_t gs_eigen_eval(const gs_eigen_t *p, gs_real_t t, gs_real_t q[4], gs_real_t w[3], gs_real_t dw[3])
{
    gs_real_t f, df, ddf, r[10];
    uint32_t i;
    gs_status_t st = check_t(p, t);
    if (st != GS_OK) { return st; }
    profile(p, t, &f, &df, &ddf);
    attitude(p, f, r);
    for (i = 0u; i < 3u; ++i) { r[4u + i] = df * p->e[i]; r[7u + i] = ddf * p->e[i]; }
    st = gsq_finite(r, 10u);   /* an instance changed after its design */
    if (st != GS_OK) { return st; }
    if (q != 0) { gs_copy(r, q, 4u); }
    if (w != 0) { gs_copy(&r[4], w, 3u); }
    if (dw != 0) { gs_copy(&r[7], dw, 3u); }
    return GS_OK;
}

gs_status_t gs_eigen_track_ref(const gs_eigen_t *p, const gs_real_t J_g[3], gs_real_t k_w, gs_real_t t,
                               gs_real_t dt, gs_real_t q_d[4], gs_real_t w_d[3])
{
    gs_real_t f, df, ddf, f1, df1, dd1, qo[4], w[3], Jw[3], g[3], r[7];
    uint32_t i;
    gs_status_t st;
    if (J_g == 0 || q_d == 0 || w_d == 0) { return GS_ERR_NULL; }
    st = check_t(p, t);
    if (st != GS_OK) { return st; }
    if (!gs_all_finite(J_g, 3u) || !gs_isfinite(k_w) || !gs_isfinite(dt) || !gs_isfinite(t + dt)) {
        return GS_ERR_NONFINITE;
    }
    if (!(J_g[0] > GS_R(0.0)) || !(J_g[1] > GS_R(0.0)) || !(J_g[2] > GS_R(0.0))) { return GS_ERR_INERTIA; }
    if (k_w < GS_R(0.0) || !(dt > GS_R(0.0))) { return GS_ERR_RANGE; }
    profile(p, t, &f, &df, &ddf);
    profile(p, t + dt, &f1, &df1, &dd1);   /* only the rate at the cycle's end is used */
    attitude(p, f, qo);
    for (i = 0u; i < 3u; ++i) { w[i] = df * p->e[i]; Jw[i] = p->J[i] * w[i]; }
    gsv_cross(w, Jw, g);
    /* mean acceleration over the cycle (the held torque transfers exactly this rate change) */
    (void)f1; (void)dd1;
    ddf = (df1 - df) / dt;
    gs_copy(qo, r, 4u);
    for (i = 0u; i < 3u; ++i) {
        const gs_real_t u_ff = p->J[i] * p->e[i] * ddf + g[i];
        /* u_ff / (k_w J_g_i) as two quotients: the product k_w J_g_i overflowed to +inf for
         * gains above the float range (fuzz_eigen: k_w J_g = 5e39, the feed-forward read as 0)
         * and lost digits below the normal range; an overflowing quotient is GS_ERR_NONFINITE */
        r[4u + i] = (k_w > GS_R(0.0)) ? w[i] + (u_ff / J_g[i]) / k_w : w[i];
    }
    st = gsq_finite(r, 7u);
    if (st != GS_OK) { return st; }
    gs_copy(r, q_d, 4u);
    gs_copy(&r[4], w_d, 3u);
    return GS_OK;
}
