#include "geoslew/plan.h"
#include "geoslew/coning.h"
#include "geoslew/quat.h"
#include "geoslew/spin.h"
#include "inertia.h"
#include "quat_inline.h"
#include "spin_internal.h"

#ifdef GS_REAL_DOUBLE
#define PLAN_EPS 2.220446049250313e-16
#define PLAN_GN_TOL 1.0e-14
#else
#define PLAN_EPS 1.1920929e-7f
#define PLAN_GN_TOL 1.2e-7f
#endif
#define PLAN_GOLDEN GS_R(0.38196601125010515)
#define PLAN_AXIAL_DMIN GS_R(0.05)
#define PLAN_VFREE_M_MAX 64

#define PLAN_NATURAL 1
#define PLAN_SPIN 2
#define PLANNER_MAGIC 0x504C414Eu

typedef gs_plan_problem_t plan_ctx_t;

/* ---- forward model ------------------------------------------------------------ */

static gs_status_t plan_motion(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, gs_coning_t *mot)
{
    mot->a[0] = a[0]; mot->a[1] = a[1]; mot->a[2] = a[2];
    mot->b = b0 + c->b1 * a[0];
    gs_copy(c->qi, mot->q_i, 4u);
    return gs_coning_setup(mot);
}

/* Residual r = vec(q_f* (x) q(T)) with the scalar made >= 0 (half the rotation-vector error). */
static gs_status_t plan_residual(plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, gs_real_t r[3])
{
    gs_coning_t mot;
    gs_real_t q[4], e[4], fc[4];
    gs_status_t st = plan_motion(c, a, b0, &mot);
    c->evals += 1u;
    if (st == GS_OK) { st = gs_coning_eval(&mot, c->T, q, 0); }
    if (st != GS_OK) { return st; }
    gsq_conj(c->qf, fc);
    gsq_mul(fc, q, e);
    if (e[0] < GS_R(0.0)) { e[1] = -e[1]; e[2] = -e[2]; e[3] = -e[3]; }
    r[0] = e[1]; r[1] = e[2]; r[2] = e[3];
    return GS_OK;
}

/* Gauss-Newton on the full quaternion residual, forward-difference Jacobian, Cramer solve. */
GS_NOINLINE static void plan_polish(plan_ctx_t *c, gs_real_t a[3])
{
    gs_real_t r[3], rp[3], Jm[3][3], best, h, det, d[3], trial[3], rt[3], nt;
    uint32_t it, j;
    if (plan_residual(c, a, c->b0, r) != GS_OK) { return; }
    best = gsv_norm(r);
    for (it = 0u; it < GS_PLAN_GN_MAX && best > PLAN_GN_TOL; ++it) {
        c->iters += 1u;
        h = GS_R(1.0e-3) * gsv_norm(a) + GS_R(1.0e-9);
        for (j = 0u; j < 3u; ++j) {
            gs_copy(a, trial, 3u);
            trial[j] += h;
            if (plan_residual(c, trial, c->b0, rp) != GS_OK) { return; }
            Jm[0][j] = (rp[0] - r[0]) / h; Jm[1][j] = (rp[1] - r[1]) / h; Jm[2][j] = (rp[2] - r[2]) / h;
        }
        det = Jm[0][0] * (Jm[1][1] * Jm[2][2] - Jm[1][2] * Jm[2][1])
            - Jm[0][1] * (Jm[1][0] * Jm[2][2] - Jm[1][2] * Jm[2][0])
            + Jm[0][2] * (Jm[1][0] * Jm[2][1] - Jm[1][1] * Jm[2][0]);
        if (!(gs_fabs(det) > GS_R(1.0e-30))) { return; }
        /* Cramer: d = -J^-1 r */
        d[0] = -(r[0] * (Jm[1][1] * Jm[2][2] - Jm[1][2] * Jm[2][1])
               - Jm[0][1] * (r[1] * Jm[2][2] - Jm[1][2] * r[2])
               + Jm[0][2] * (r[1] * Jm[2][1] - Jm[1][1] * r[2])) / det;
        d[1] = -(Jm[0][0] * (r[1] * Jm[2][2] - Jm[1][2] * r[2])
               - r[0] * (Jm[1][0] * Jm[2][2] - Jm[1][2] * Jm[2][0])
               + Jm[0][2] * (Jm[1][0] * r[2] - r[1] * Jm[2][0])) / det;
        d[2] = -(Jm[0][0] * (Jm[1][1] * r[2] - r[1] * Jm[2][1])
               - Jm[0][1] * (Jm[1][0] * r[2] - r[1] * Jm[2][0])
               + r[0] * (Jm[1][0] * Jm[2][1] - Jm[1][1] * Jm[2][0])) / det;
        trial[0] = a[0] + d[0]; trial[1] = a[1] + d[1]; trial[2] = a[2] + d[2];
        if (!gs_all_finite(trial, 3u) || plan_residual(c, trial, c->b0, rt) != GS_OK) { return; }
        nt = gsv_norm(rt);
        if (!(nt < best)) { return; }
        gs_copy(trial, a, 3u);
        gs_copy(rt, r, 3u);
        best = nt;
    }
}

/* ---- costs and bounds --------------------------------------------------------- */

/* F2 of the spin-family member with rate vector a and spin rate b0: psi = -a_x,
 * alpha = b0 + psi, zeta = |(a_y, a_z)|, beta = atan2(a_y, a_z). */
static gs_real_t plan_f2(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0)
{
    return gsp_f2(c->J, b0, gs_sqrt(a[1] * a[1] + a[2] * a[2]), b0 - a[0], gs_atan2(a[1], a[2]), c->T);
}

/* sqrt(T F2) + |J (w(0) - w_start)| + |J (w(T) - w_end)| for the spin-family member with
 * rate vector a: w(0) = [v, a_y, a_z], w(T) = [v, a_y cos aT + a_z sin aT, a_z cos aT - a_y sin aT]. */
static gs_real_t plan_effort(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, gs_real_t F2)
{
    gs_real_t s, co, d[3], e0, e1;
    gs_sincos((b0 - a[0]) * c->T, &s, &co);
    d[0] = c->J[0] * (b0 - c->w_start[0]); d[1] = c->J[1] * (a[1] - c->w_start[1]); d[2] = c->J[2] * (a[2] - c->w_start[2]);
    e0 = gsv_norm(d);
    d[0] = c->J[0] * (b0 - c->w_end[0]);
    d[1] = c->J[1] * (a[1] * co + a[2] * s - c->w_end[1]);
    d[2] = c->J[2] * (a[2] * co - a[1] * s - c->w_end[2]);
    e1 = gsv_norm(d);
    return gs_sqrt(c->T * gs_max(F2, GS_R(0.0))) + e0 + e1;
}

/* Rate bound and cost of the motion with rate vector a (and spin rate b0 for spin plans).
 * Returns 0 when outside the bound. */
static int32_t plan_cost(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, gs_real_t *cost)
{
    if (c->kind == PLAN_NATURAL) {
        const gs_real_t w1 = c->J[1] * a[0] / c->J[0];
        const gs_real_t wt2 = a[1] * a[1] + a[2] * a[2];
        if (w1 * w1 + wt2 > c->w_max * c->w_max) { return 0; }
        *cost = GS_R(0.5) * (c->J[0] * w1 * w1 + c->J[1] * wt2);
        return 1;
    } else {
        const gs_real_t z2 = a[1] * a[1] + a[2] * a[2];
        if (b0 * b0 + z2 > c->w_max * c->w_max || gs_fabs(a[0]) > c->psi_max) { return 0; }
        *cost = plan_f2(c, a, b0);
        if (c->effort) { *cost = plan_effort(c, a, b0, *cost); }
        return gs_isfinite(*cost);
    }
}

/* ---- attitude constraint ------------------------------------------------------ */

static gs_real_t cone_cos(const plan_ctx_t *c, const gs_coning_t *mot, gs_real_t t)
{
    gs_real_t q[4], d[3];
    (void)gs_coning_eval(mot, t, q, 0);
    gsq_rotate(q, c->cone.boresight_B, d);
    return gsv_dot(d, c->cone.axis_R);
}

/* Worst margin [rad] to the cone over [0, T]: grid, then golden-section refinement around
 * the worst grid sample. Positive = constraint kept. */
GS_NOINLINE static gs_real_t plan_cone_margin(plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0)
{
    gs_coning_t mot;
    gs_coning_stepper_t st;
    gs_real_t q[4], d[3], g, worst, sgn, dt, lo, hi, x1, x2, g1, g2;
    uint32_t k, kw, it;
    if (c->cone.kind == GS_CONE_NONE) { return GS_R(0.0); }
    if (plan_motion(c, a, b0, &mot) != GS_OK) { return -GS_PI; }
    /* sgn*g is what must stay small: keep-out wants cos(angle) below cos_cone */
    sgn = (c->cone.kind == GS_CONE_KEEP_OUT) ? GS_R(1.0) : GS_R(-1.0);
    dt = c->T / (gs_real_t)(GS_PLAN_CHECK_POINTS - 1u);
    if (gs_coning_stepper_init(&mot, GS_R(0.0), dt, &st) != GS_OK) { return -GS_PI; }
    worst = -GS_R(2.0); kw = 0u;
    for (k = 0u; k < GS_PLAN_CHECK_POINTS; ++k) {
        if (gs_coning_stepper_next(&st, q, 0) != GS_OK) { return -GS_PI; }
        gsq_rotate(q, c->cone.boresight_B, d);
        g = sgn * gsv_dot(d, c->cone.axis_R);
        if (g > worst) { worst = g; kw = k; }
    }
    c->evals += GS_PLAN_CHECK_POINTS;
    lo = (kw > 0u) ? dt * (gs_real_t)(kw - 1u) : GS_R(0.0);
    hi = gs_min(c->T, dt * (gs_real_t)(kw + 1u));
    x1 = lo + PLAN_GOLDEN * (hi - lo); x2 = hi - PLAN_GOLDEN * (hi - lo);
    g1 = sgn * cone_cos(c, &mot, x1); g2 = sgn * cone_cos(c, &mot, x2);
    for (it = 0u; it < GS_PLAN_REFINE_MAX / 2u; ++it) {
        if (g1 > g2) { hi = x2; x2 = x1; g2 = g1; x1 = lo + PLAN_GOLDEN * (hi - lo); g1 = sgn * cone_cos(c, &mot, x1); }
        else { lo = x1; x1 = x2; g1 = g2; x2 = hi - PLAN_GOLDEN * (hi - lo); g2 = sgn * cone_cos(c, &mot, x2); }
    }
    c->evals += 2u + GS_PLAN_REFINE_MAX / 2u;
    worst = gs_max(worst, gs_max(g1, g2));
    /* angle margin: keep-out acos(g) - cone; keep-in cone - acos(-g') with g' = -g */
    if (c->cone.kind == GS_CONE_KEEP_OUT) { return gs_acos(gs_clamp(worst, -GS_R(1.0), GS_R(1.0))) - gs_acos(c->cos_cone); }
    return gs_acos(c->cos_cone) - gs_acos(gs_clamp(-worst, -GS_R(1.0), GS_R(1.0)));
}

/* Offer a candidate rate vector: bound, cost, constraint (only if it would win). */
static void plan_offer(plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, int32_t n)
{
    gs_real_t cost, margin;
    if (!plan_cost(c, a, b0, &cost)) { return; }
    if (c->have && !(cost < c->best_cost)) { return; }
    margin = plan_cone_margin(c, a, b0);
    if (margin < GS_R(0.0)) { return; }
    c->have = 1;
    c->best_cost = cost;
    gs_copy(a, c->best_a, 3u);
    c->best_b0 = b0;
    c->best_n = n;
    c->best_margin = margin;
}

/* ---- the scalar equation ------------------------------------------------------ */

/* theta(chi), f(chi) = A sin chi / D, s(chi). */
static void plan_base(const plan_ctx_t *c, gs_real_t chi, gs_real_t sc, gs_real_t cc,
                      gs_real_t *theta, gs_real_t *f, gs_real_t *s)
{
    const gs_real_t ac = c->A * cc;
    const gs_real_t D = gs_sqrt(gs_max(GS_R(1.0) - ac * ac, GS_R(0.0)));
    *theta = GS_R(2.0) * gs_atan2(D, ac);
    *f = (D > GS_R(0.0)) ? c->A * sc / D : ((sc >= GS_R(0.0)) ? GS_R(1.0) : -GS_R(1.0));
    *s = (GS_R(2.0) * (c->gamma - chi) - c->T * c->b0) / c->b1;
}

static gs_real_t plan_h(plan_ctx_t *c, int32_t n, gs_real_t chi, gs_real_t *theta, gs_real_t *s)
{
    gs_real_t sc, cc, f;
    gs_sincos(chi, &sc, &cc);
    plan_base(c, chi, sc, cc, theta, &f, s);
    c->evals += 1u;
    return (*theta + GS_TWO_PI * (gs_real_t)n) * f - *s;
}

/* u = log_n(Q (x) exp(-phi e_x)) at chi = gamma - phi/2. */
static void plan_u(const plan_ctx_t *c, int32_t n, gs_real_t chi, gs_real_t u[3])
{
    gs_real_t sc, cc, sh, ch, ac, D, th, k;
    gs_sincos(chi, &sc, &cc);
    gs_sincos(c->gamma - chi, &sh, &ch);
    ac = c->A * cc;
    D = gs_sqrt(gs_max(GS_R(1.0) - ac * ac, GS_R(0.0)));
    th = GS_R(2.0) * gs_atan2(D, ac) + GS_TWO_PI * (gs_real_t)n;
    k = (D > GS_R(0.0)) ? th / D : GS_R(0.0);
    u[0] = k * c->A * sc;
    u[1] = k * (c->Q[2] * ch - c->Q[3] * sh);
    u[2] = k * (c->Q[3] * ch + c->Q[2] * sh);
}

/* Rate vector a = u / T of the solution at chi on branch n. */
static void plan_rates(const plan_ctx_t *c, int32_t n, gs_real_t chi, gs_real_t a[3])
{
    gs_real_t u[3];
    plan_u(c, n, chi, u);
    a[0] = u[0] / c->T; a[1] = u[1] / c->T; a[2] = u[2] / c->T;
}

/* Illinois false position on h_n over [xa, xb] (ha, hb of opposite signs). */
static gs_real_t plan_refine(plan_ctx_t *c, int32_t n, gs_real_t xa, gs_real_t ha, gs_real_t xb, gs_real_t hb)
{
    gs_real_t x = xb, hx, th, sx;
    int32_t side = 0;
    uint32_t it;
    if (hb == GS_R(0.0)) { return xb; }
    for (it = 0u; it < GS_PLAN_REFINE_MAX; ++it) {
        c->iters += 1u;
        x = (ha * xb - hb * xa) / (ha - hb);
        if (!(x > gs_min(xa, xb) && x < gs_max(xa, xb))) { x = GS_R(0.5) * (xa + xb); }
        hx = plan_h(c, n, x, &th, &sx);
        if (hx == GS_R(0.0)) { break; }
        if ((hx > GS_R(0.0)) == (hb > GS_R(0.0))) {
            xb = x; hb = hx;
            if (side == -1) { ha *= GS_R(0.5); }
            side = -1;
        } else {
            xa = x; ha = hx;
            if (side == 1) { hb *= GS_R(0.5); }
            side = 1;
        }
        if (gs_fabs(xb - xa) <= GS_R(4.0) * PLAN_EPS * (GS_R(1.0) + gs_fabs(x))) { break; }
    }
    return x;
}

/* Rate bound and cost estimated from a bracket by linear interpolation of s = T a_x and
 * |u| = |theta + 2 pi n| (no transcendental call): returns the estimated (|w| / w_max)^2
 * (spin: the larger of that and (|psi| / psi_max)^2); *cost is a natural-motion energy, or 0
 * for spin plans (no cheap estimate). */
static gs_real_t plan_estimate(const plan_ctx_t *c, gs_real_t lam, gs_real_t sa, gs_real_t sb,
                               gs_real_t ua, gs_real_t ub, gs_real_t *cost)
{
    const gs_real_t s = sa + lam * (sb - sa);
    const gs_real_t u = ua + lam * (ub - ua);
    const gs_real_t t2 = gs_max(u * u - s * s, GS_R(0.0)) / (c->T * c->T);
    const gs_real_t ax = s / c->T;
    gs_real_t r2;
    if (c->kind == PLAN_NATURAL) {
        const gs_real_t w1 = c->J[1] * ax / c->J[0];
        r2 = w1 * w1 + t2;
        *cost = GS_R(0.5) * (c->J[0] * w1 * w1 + c->J[1] * t2);
    } else {
        /* F2 of eq 5.44 with its beta-dependent terms at their least: a lower bound */
        const gs_real_t z2 = t2;
        const gs_real_t al = c->b0 - ax;
        const gs_real_t x = c->T * al;
        const gs_real_t s1 = gs_fabs(gs_sinc(x)), s2 = gs_fabs(gs_sinc(GS_R(2.0) * x));
        const gs_real_t d1 = c->J[1] - c->J[2];
        const gs_real_t g2 = c->J[1] * al + (c->J[0] - c->J[2]) * c->b0;
        const gs_real_t g3 = c->J[2] * al + (c->J[0] - c->J[1]) * c->b0;
        *cost = z2 * GS_R(0.03125) * c->T * (z2 * d1 * d1 * GS_R(4.0) * (GS_R(1.0) - s2)
                + GS_R(16.0) * (g2 * g2 + g3 * g3) * (GS_R(1.0) - s1));
        return gs_max((c->b0 * c->b0 + t2) / (c->w_max * c->w_max), (ax * ax) / (c->psi_max * c->psi_max));
    }
    return r2 / (c->w_max * c->w_max);
}

/* The exact solution at chi on branch n: polish it and offer it as the plan. */
static void plan_take(plan_ctx_t *c, int32_t n, gs_real_t chi)
{
    gs_real_t a[3];
    plan_rates(c, n, chi, a);
    plan_polish(c, a);
    plan_offer(c, a, c->b0, n);
}

/* A bracket [xa, xb] of h_n with its theta and s at both ends. Pass 0 counts roots inside
 * the bound and records the least estimated cost; pass 1 refines those whose estimated
 * cost is within the threshold. */
static void plan_bracket(plan_ctx_t *c, int32_t pass, gs_real_t threshold, int32_t n,
                         gs_real_t xa, gs_real_t ha, gs_real_t tha, gs_real_t sa,
                         gs_real_t xb, gs_real_t hb, gs_real_t thb, gs_real_t sb)
{
    const gs_real_t lam = (hb == ha) ? GS_R(0.5) : ha / (ha - hb);
    const gs_real_t tn = GS_TWO_PI * (gs_real_t)n;
    gs_real_t est;
    const gs_real_t ratio = plan_estimate(c, lam, sa, sb, gs_fabs(tha + tn), gs_fabs(thb + tn), &est);
    if (pass == 0) {
        gs_real_t r2 = ratio;
        if (gs_fabs(ratio - GS_R(1.0)) < GS_R(0.02)) {
            /* too close to the bound for the estimate: refine to count it exactly */
            gs_real_t a[3], cost;
            plan_rates(c, n, plan_refine(c, n, xa, ha, xb, hb), a);
            r2 = plan_cost(c, a, c->b0, &cost) ? GS_R(0.0) : GS_R(2.0);
        }
        if (r2 <= GS_R(1.0)) {
            c->roots += 1u;
            if (est < c->est_min) { c->est_min = est; }
        }
        return;
    }
    /* 5% slack on the rate: the refined root decides (plan_offer checks the exact bound).
     * Spin plans: est is a lower bound of F2, so a root that cannot beat the best so far
     * (5% margin for the interpolation) is not refined. */
    if (ratio > GS_R(1.1025) || est > threshold) { return; }
    if (c->kind == PLAN_SPIN && !c->effort && c->have && est > GS_R(1.05) * c->best_cost) { return; }
    plan_take(c, n, plan_refine(c, n, xa, ha, xb, hb));
}

/* Scan every branch over the admissible chi interval and process each bracketed root. */
static gs_status_t plan_scan(plan_ctx_t *c, int32_t pass, gs_real_t threshold)
{
    /* theta, f, s at the two previous grid points: h of any branch there is recomputed
     * from them (bit-identical), so no per-branch history is stored */
    gs_real_t chi_lo, chi_hi, step, chi, sc, cc, dsc, dcc, th, f, s, h, g, tmp, thp = GS_R(0.0), sp = GS_R(0.0);
    gs_real_t thpp = GS_R(0.0), spp = GS_R(0.0), fp = GS_R(0.0), fpp = GS_R(0.0);
    int32_t nlo, nhi, n, nb;
    uint32_t npts, k;

    nlo = (int32_t)gs_fabs(c->rot_max / GS_TWO_PI) + 1;
    nhi = nlo - 1;
    nlo = -nlo;
    nb = nhi - nlo + 1;
    if (nb > 2 * GS_PLAN_BRANCH_MAX + 1) { return GS_ERR_RANGE; }

    if (gs_fabs(c->b1) < GS_R(1.0e-6)) {
        /* phi does not depend on s (spherical inertia): chi is fixed, one root per branch */
        chi = c->gamma - GS_R(0.5) * c->T * c->b0;
        for (n = nlo; n <= nhi; ++n) {
            if (pass == 0) { c->roots += 1u; } else { plan_take(c, n, chi); }
        }
        return GS_OK;
    }

    tmp = GS_R(0.5) * gs_fabs(c->b1) * c->s_max;
    chi_lo = c->gamma - GS_R(0.5) * c->T * c->b0 - tmp;
    chi_hi = chi_lo + GS_R(2.0) * tmp;
    npts = (uint32_t)((chi_hi - chi_lo) / GS_TWO_PI * (gs_real_t)GS_PLAN_GRID_PER_TURN) + 8u;
    if ((chi_hi - chi_lo) > GS_TWO_PI * (gs_real_t)GS_PLAN_GRID_MAX / (gs_real_t)GS_PLAN_GRID_PER_TURN ||
        npts > GS_PLAN_GRID_MAX) {
        return GS_ERR_RANGE;
    }
    step = (chi_hi - chi_lo) / (gs_real_t)(npts - 1u);
    gs_sincos(chi_lo, &sc, &cc);
    gs_sincos(step, &dsc, &dcc);
    for (k = 0u; k < npts; ++k) {
        chi = chi_lo + step * (gs_real_t)k;
        if (k % 64u == 0u) { gs_sincos(chi, &sc, &cc); }  /* re-anchor the recurrence */
        plan_base(c, chi, sc, cc, &th, &f, &s);
        c->evals += 1u;
        for (n = nlo; n <= nhi; ++n) {
            const gs_real_t tn = GS_TWO_PI * (gs_real_t)n;
            const gs_real_t hp = (thp + tn) * fp - sp;
            h = (th + tn) * f - s;
            if (k > 0u) {
                const int32_t change = (hp < GS_R(0.0) && h >= GS_R(0.0)) || (hp > GS_R(0.0) && h <= GS_R(0.0));
                if (change) {
                    if (c->roots >= GS_PLAN_ROOTS_MAX) { return GS_ERR_RANGE; }
                    plan_bracket(c, pass, threshold, n, chi - step, hp, thp, sp, chi, h, th, s);
                } else if (k > 1u) {
                    const gs_real_t hpp = (thpp + tn) * fpp - spp;
                    /* |h| has a local minimum at the previous point with no sign change on
                     * either side: test the parabola's vertex for a hidden pair of roots */
                    if (((hpp > GS_R(0.0)) == (hp > GS_R(0.0))) && gs_fabs(hp) < gs_fabs(hpp) && gs_fabs(hp) < gs_fabs(h)) {
                        const gs_real_t den = hpp - GS_R(2.0) * hp + h;
                        if (den != GS_R(0.0)) {
                            const gs_real_t xv = (chi - step) + GS_R(0.5) * step * (hpp - h) / den;
                            if (xv > chi - GS_R(2.0) * step && xv < chi) {
                                gs_real_t thv, sv;
                                g = plan_h(c, n, xv, &thv, &sv);
                                if ((g > GS_R(0.0)) != (hp > GS_R(0.0)) && g != GS_R(0.0)) {
                                    if (c->roots + 2u > GS_PLAN_ROOTS_MAX) { return GS_ERR_RANGE; }
                                    plan_bracket(c, pass, threshold, n, chi - GS_R(2.0) * step, hpp, thpp, spp, xv, g, thv, sv);
                                    plan_bracket(c, pass, threshold, n, xv, g, thv, sv, chi, h, th, s);
                                }
                            }
                        }
                    }
                }
            }
        }
        thpp = thp; spp = sp; fpp = fp; thp = th; sp = s; fp = f;
        /* advance sin/cos of chi by one step */
        tmp = sc * dcc + cc * dsc;
        cc = cc * dcc - sc * dsc;
        sc = tmp;
    }

    /* near-axial targets: the smooth equation is steep there, so also try the axial roots */
    if (pass == 1 && c->Dmin < PLAN_AXIAL_DMIN && gs_fabs(GS_R(1.0) + c->b1) > GS_R(1.0e-6)) {
        int32_t m;
        const int32_t mmax = (int32_t)(c->s_max * gs_fabs(GS_R(1.0) + c->b1) / GS_TWO_PI) + 2;
        for (m = -mmax; m <= mmax && m <= GS_PLAN_BRANCH_MAX && m >= -GS_PLAN_BRANCH_MAX; ++m) {
            gs_real_t a[3];
            s = (GS_R(2.0) * c->gamma + GS_TWO_PI * (gs_real_t)m - c->T * c->b0) / (GS_R(1.0) + c->b1);
            if (gs_fabs(s) > c->s_max) { continue; }
            a[0] = s / c->T; a[1] = GS_R(0.0); a[2] = GS_R(0.0);
            plan_polish(c, a);
            plan_offer(c, a, c->b0, m);
        }
    }
    return GS_OK;
}

/* Two passes over the grid: count roots and find the least estimated cost, then refine
 * only the roots that can win (all of them for spin plans, or when a cone constraint may
 * reject the cheapest). The 10% margin covers the interpolation error of the estimate. */
static gs_status_t plan_enumerate(plan_ctx_t *c)
{
    gs_status_t st;
    gs_real_t threshold = GS_R(3.0e38);
    c->est_min = GS_R(3.0e38);
    st = plan_scan(c, 0, threshold);
    if (st != GS_OK) { return st; }
    if (c->kind == PLAN_NATURAL && c->cone.kind == GS_CONE_NONE) {
        threshold = GS_R(1.1) * c->est_min + GS_R(1.0e-30);
    }
    st = plan_scan(c, 1, threshold);
    if (st == GS_OK && !c->have && threshold < GS_R(3.0e38)) {
        /* the estimate misled (should not happen): refine everything */
        st = plan_scan(c, 1, GS_R(3.0e38));
    }
    return st;
}

/* ---- continuum families (spin: axis target, or v free) -------------------------- */

/* Cost over the one-parameter family at chi on branch n (and spin-rate index m for v free). */
static int32_t plan_family_point(plan_ctx_t *c, int32_t n, int32_t m, int32_t v_free, gs_real_t chi,
                                 gs_real_t a[3], gs_real_t *b0, gs_real_t *cost)
{
    plan_rates(c, n, chi, a);
    c->evals += 1u;
    /* v free: phi = T v - s = 2 (gamma - chi) + 4 pi m, with s = T a_x */
    *b0 = v_free ? (GS_R(2.0) * (c->gamma - chi) + GS_R(2.0) * GS_TWO_PI * (gs_real_t)m) / c->T + a[0] : c->v;
    return plan_cost(c, a, *b0, cost);
}

static gs_status_t plan_family(plan_ctx_t *c, int32_t v_free)
{
    const gs_real_t step = GS_TWO_PI / (gs_real_t)GS_PLAN_CONTINUUM_GRID;
    int32_t nlo, nhi, n, m, mlo, mhi;
    uint32_t k, it;
    nlo = (int32_t)gs_fabs(c->rot_max / GS_TWO_PI) + 1;
    nhi = nlo - 1;
    nlo = -nlo;
    if (nhi - nlo + 1 > 2 * GS_PLAN_BRANCH_MAX + 1) { return GS_ERR_RANGE; }
    mlo = 0; mhi = 0;
    if (v_free) {
        mhi = (int32_t)((c->T * c->w_max + GS_R(4.0) * GS_PI + c->rot_max) / (GS_R(2.0) * GS_TWO_PI)) + 1;
        if (mhi > PLAN_VFREE_M_MAX) { return GS_ERR_RANGE; }
        mlo = -mhi;
    }
    for (n = nlo; n <= nhi; ++n) {
        for (m = mlo; m <= mhi; ++m) {
            gs_real_t a[3], b0, cost, best = GS_R(0.0), chib = GS_R(0.0);
            int32_t found = 0;
            for (k = 0u; k < GS_PLAN_CONTINUUM_GRID; ++k) {
                const gs_real_t chi = step * (gs_real_t)k;
                if (plan_family_point(c, n, m, v_free, chi, a, &b0, &cost) && (!found || cost < best)) {
                    best = cost; chib = chi; found = 1;
                }
            }
            if (!found) { continue; }
            c->roots += 1u;
            {
                /* golden section on [chib - step, chib + step]; out-of-bound points rank last */
                gs_real_t lo = chib - step, hi = chib + step, x1, x2, f1, f2;
                x1 = lo + PLAN_GOLDEN * (hi - lo); x2 = hi - PLAN_GOLDEN * (hi - lo);
                if (!plan_family_point(c, n, m, v_free, x1, a, &b0, &f1)) { f1 = GS_R(3.0e38); }
                if (!plan_family_point(c, n, m, v_free, x2, a, &b0, &f2)) { f2 = GS_R(3.0e38); }
                for (it = 0u; it < GS_PLAN_REFINE_MAX; ++it) {
                    c->iters += 1u;
                    if (f1 < f2) {
                        hi = x2; x2 = x1; f2 = f1; x1 = lo + PLAN_GOLDEN * (hi - lo);
                        if (!plan_family_point(c, n, m, v_free, x1, a, &b0, &f1)) { f1 = GS_R(3.0e38); }
                    } else {
                        lo = x1; x1 = x2; f1 = f2; x2 = hi - PLAN_GOLDEN * (hi - lo);
                        if (!plan_family_point(c, n, m, v_free, x2, a, &b0, &f2)) { f2 = GS_R(3.0e38); }
                    }
                    if (hi - lo <= GS_R(8.0) * PLAN_EPS * (GS_R(1.0) + gs_fabs(lo))) { break; }
                }
                {
                    const gs_real_t xb = (f1 < f2) ? x1 : x2;
                    const gs_real_t fb = gs_min(f1, f2);
                    gs_real_t xbest = (fb < best) ? xb : chib;
                    if (plan_family_point(c, n, m, v_free, xbest, a, &b0, &cost)) {
                        if (v_free) {
                            c->b0 = b0;
                            plan_polish(c, a);
                        }
                        plan_offer(c, a, b0, n);
                    }
                }
            }
        }
    }
    return GS_OK;
}

/* ---- set-up and validation ---------------------------------------------------- */

static gs_status_t plan_unit3(const gs_real_t v[3], gs_real_t o[3])
{
    gs_real_t n;
    if (!gs_all_finite(v, 3u)) { return GS_ERR_NONFINITE; }
    n = gsv_norm(v);
    if (!(n > GS_R(1.0e-12))) { return GS_ERR_ZERO_NORM; }
    o[0] = v[0] / n; o[1] = v[1] / n; o[2] = v[2] / n;
    return GS_OK;
}

static gs_status_t plan_setup(plan_ctx_t *c, const gs_real_t qi[4], const gs_real_t qf[4], gs_real_t T,
                              gs_real_t w_max, const gs_cone_t *cone)
{
    gs_real_t t[4];
    gs_status_t st;
    if (!gs_isfinite(T) || !gs_isfinite(w_max)) { return GS_ERR_NONFINITE; }
    st = gsq_check_unit(qi, c->qi);
    if (st != GS_OK) { return st; }
    st = gsq_check_unit(qf, c->qf);
    if (st != GS_OK) { return st; }
    if (!(T > GS_R(0.0))) { return GS_ERR_TIME; }
    if (!(w_max > GS_R(0.0)) || w_max > GS_RATE_MAX) { return GS_ERR_RANGE; }
    c->cone.kind = cone->kind;
    if (cone->kind != GS_CONE_NONE) {
        if (cone->kind != GS_CONE_KEEP_OUT && cone->kind != GS_CONE_KEEP_IN) { return GS_ERR_RANGE; }
        st = plan_unit3(cone->boresight_B, c->cone.boresight_B);
        if (st == GS_OK) { st = plan_unit3(cone->axis_R, c->cone.axis_R); }
        if (st != GS_OK) { return st; }
        if (!gs_isfinite(cone->half_angle)) { return GS_ERR_NONFINITE; }
        if (!(cone->half_angle > GS_R(0.0) && cone->half_angle < GS_PI)) { return GS_ERR_RANGE; }
        c->cone.half_angle = cone->half_angle;
        gs_sincos(cone->half_angle, &t[1], &c->cos_cone);
    }
    c->T = T;
    c->w_max = w_max;
    gsq_conj(c->qi, t);
    gsq_mul(t, c->qf, c->Q);
    c->A = gs_min(gs_sqrt(c->Q[0] * c->Q[0] + c->Q[1] * c->Q[1]), GS_R(1.0));
    c->gamma = gs_atan2(c->Q[1], c->Q[0]);
    c->Dmin = gs_sqrt(gs_max(GS_R(1.0) - c->A * c->A, GS_R(0.0)));
    c->have = 0;
    c->roots = 0u; c->iters = 0u; c->evals = 0u;
    return GS_OK;
}

/* Final check of the chosen plan: attitude reached and the error it leaves. */
static gs_status_t plan_finish(plan_ctx_t *c, gs_real_t q_T[4])
{
    gs_coning_t mot;
    gs_status_t st = plan_motion(c, c->best_a, c->best_b0, &mot);
    if (st == GS_OK) { st = gs_coning_eval(&mot, c->T, q_T, 0); }
    return st;
}

/* Size checks of the searches, in floating point before any conversion to an integer (NaN
 * and Inf fail every compare): the branch count 2 floor(rot_max / 2 pi) + 2 of the scans and
 * families, the grid of the h_n scan, and the spin-rate indices of the v-free family. */
static gs_status_t plan_check_size(const plan_ctx_t *c)
{
    const gs_real_t nb = c->rot_max / GS_TWO_PI;
    if (!(nb < (gs_real_t)GS_PLAN_BRANCH_MAX)) { return GS_ERR_RANGE; }
    if (c->mode == GS_PLAN_MODE_NATURAL || c->mode == GS_PLAN_MODE_SPIN) {
        const gs_real_t span = gs_fabs(c->b1) * c->s_max;
        if (!(span <= GS_TWO_PI * (gs_real_t)(GS_PLAN_GRID_MAX - 8u) / (gs_real_t)GS_PLAN_GRID_PER_TURN)) {
            return GS_ERR_RANGE;
        }
    }
    if (c->mode == GS_PLAN_MODE_VFREE) {
        const gs_real_t m = (c->T * c->w_max + GS_R(4.0) * GS_PI + c->rot_max) / (GS_R(2.0) * GS_TWO_PI);
        if (!(m < (gs_real_t)(PLAN_VFREE_M_MAX - 1))) { return GS_ERR_RANGE; }
    }
    return GS_OK;
}

static void planner_clear(gs_planner_t *p)
{
    p->magic = 0u;
    p->status = (int32_t)GS_ERR_NOT_INIT;
    p->stage = (int32_t)GS_PLAN_STAGE_IDLE;
    p->work_used = 0u;
    p->work_cap = 0u;
}

gs_status_t gs_planner_begin_natural(gs_planner_t *p, const gs_plan_natural_req_t *req)
{
    plan_ctx_t *c;
    gs_status_t st;
    if (p == 0 || req == 0) { return GS_ERR_NULL; }
    planner_clear(p);
    c = &p->pb;
    st = gsi_check_axisym(req->J1, req->Js);
    if (st != GS_OK) { return st; }
    st = plan_setup(c, req->q_i, req->q_f, req->T, req->w_max, &req->cone);
    if (st != GS_OK) { return st; }
    c->kind = PLAN_NATURAL;
    c->mode = GS_PLAN_MODE_NATURAL;
    c->J[0] = req->J1; c->J[1] = req->Js; c->J[2] = req->Js;
    c->v = GS_R(0.0);
    c->psi_max = GS_R(0.0);
    c->effort = 0;
    c->v_free = 0;
    c->axis_target = 0;
    c->b0 = GS_R(0.0);
    c->b1 = (req->Js - req->J1) / req->J1;
    /* |w0| <= w_max bounds |c| = Js |a_x| / J1 and |a| <= w_max max(1, J1/Js) */
    c->s_max = c->T * c->w_max * req->J1 / req->Js;
    c->rot_max = c->T * c->w_max * gs_max(GS_R(1.0), req->J1 / req->Js);
    st = plan_check_size(c);
    if (st != GS_OK) { return st; }
    p->nat_req = *req;
    p->work_cap = GS_PLAN_CAP_NATURAL;
    p->stage = (int32_t)GS_PLAN_STAGE_SETUP;
    p->status = (int32_t)GS_PENDING;
    p->magic = PLANNER_MAGIC;
    return GS_OK;
}

static gs_status_t planner_run_natural(gs_planner_t *p)
{
    plan_ctx_t *c = &p->pb;
    gs_plan_natural_out_t *out = &p->nat_out;
    gs_real_t q_T[4], err;
    gs_status_t st = plan_enumerate(c);
    if (st != GS_OK) { return st; }
    if (!c->have) { return (c->roots > 0u) ? GS_ERR_NO_FEASIBLE_PLAN : GS_ERR_RATE_LIMIT; }
    st = plan_finish(c, q_T);
    if (st != GS_OK) { return st; }
    st = gs_quat_angle(q_T, c->qf, &err);
    if (st != GS_OK) { return st; }
    out->w0[0] = c->J[1] * c->best_a[0] / c->J[0];
    out->w0[1] = c->best_a[1];
    out->w0[2] = c->best_a[2];
    gs_copy(q_T, out->q_T, 4u);
    out->angle_error = err;
    out->energy = c->best_cost;
    out->cone_margin = c->best_margin;
    out->roots_found = c->roots;
    out->iterations = c->iters;
    out->evaluations = c->evals;
    out->branch = c->best_n;
    return GS_OK;
}

/* Attitude whose body x points along d (shortest rotation from e_x). */
static void plan_axis_attitude(const gs_real_t d[3], gs_real_t q[4])
{
    const gs_real_t c0 = GS_R(1.0) + d[0];
    if (c0 > GS_R(1.0e-6)) {
        /* q = [1 + d_x, e_x x d] normalised */
        const gs_real_t n = gs_sqrt(c0 * c0 + d[1] * d[1] + d[2] * d[2]);
        q[0] = c0 / n; q[1] = GS_R(0.0); q[2] = -d[2] / n; q[3] = d[1] / n;
    } else {
        q[0] = GS_R(0.0); q[1] = GS_R(0.0); q[2] = GS_R(0.0); q[3] = GS_R(1.0);
    }
}

gs_status_t gs_planner_begin_spin(gs_planner_t *p, const gs_plan_spin_req_t *req)
{
    plan_ctx_t *c;
    gs_real_t qf[4], axis[3] = {GS_R(1.0), GS_R(0.0), GS_R(0.0)};
    gs_status_t st;
    if (p == 0 || req == 0) { return GS_ERR_NULL; }
    planner_clear(p);
    c = &p->pb;
    st = gsi_check_principal(req->J);
    if (st != GS_OK) { return st; }
    if (req->target != (int32_t)GS_TARGET_ATTITUDE && req->target != (int32_t)GS_TARGET_AXIS) { return GS_ERR_CONFIG; }
    if (req->v_free && req->target == (int32_t)GS_TARGET_AXIS) { return GS_ERR_CONFIG; }
    if (req->cost != (int32_t)GS_PLAN_COST_F2 && req->cost != (int32_t)GS_PLAN_COST_EFFORT) { return GS_ERR_CONFIG; }
    if (req->cost == (int32_t)GS_PLAN_COST_EFFORT &&
        (!gs_all_finite(req->w_start, 3u) || !gs_all_finite(req->w_end, 3u))) {
        return GS_ERR_NONFINITE;
    }
    if (!req->v_free && !gs_isfinite(req->v)) { return GS_ERR_NONFINITE; }
    if (req->target == (int32_t)GS_TARGET_AXIS) {
        st = plan_unit3(req->axis_R, axis);
        if (st != GS_OK) { return st; }
        plan_axis_attitude(axis, qf);
    } else {
        gs_copy(req->q_f, qf, 4u);
    }
    st = plan_setup(c, req->q_i, qf, req->T, req->w_max, &req->cone);
    if (st != GS_OK) { return st; }
    c->kind = PLAN_SPIN;
    gs_copy(req->J, c->J, 3u);
    c->effort = (req->cost == (int32_t)GS_PLAN_COST_EFFORT) ? 1 : 0;
    gs_copy(req->w_start, c->w_start, 3u);
    gs_copy(req->w_end, c->w_end, 3u);
    c->v = req->v_free ? GS_R(0.0) : req->v;
    if (!req->v_free && !(gs_fabs(c->v) < c->w_max)) { return GS_ERR_RATE_LIMIT; }
    c->v_free = req->v_free ? 1 : 0;
    c->axis_target = (req->target == (int32_t)GS_TARGET_AXIS) ? 1 : 0;
    gs_copy(axis, c->axis, 3u);
    c->b0 = c->v;
    c->b1 = -GS_R(1.0);
    /* zeta <= sqrt(w_max^2 - v^2); psi does not change |w|, so it gets its own bound,
     * |psi| <= w_max + |v| J1 / min(J2, J3), which keeps the torque-free psi = -J1 v / Js
     * inside (the same bound as pyharness.reference.plan); v free: |v| <= w_max */
    c->psi_max = c->w_max + (req->v_free ? c->w_max : gs_fabs(c->v)) * c->J[0] / gs_min(c->J[1], c->J[2]);
    c->s_max = c->T * c->psi_max;
    c->rot_max = c->T * gs_sqrt(c->psi_max * c->psi_max + c->w_max * c->w_max - c->v * c->v);
    c->mode = c->v_free ? GS_PLAN_MODE_VFREE : (c->axis_target ? GS_PLAN_MODE_FAMILY : GS_PLAN_MODE_SPIN);
    st = plan_check_size(c);
    if (st != GS_OK) { return st; }
    p->spin_req = *req;
    p->work_cap = (c->mode == GS_PLAN_MODE_VFREE) ? GS_PLAN_CAP_VFREE
                : (c->mode == GS_PLAN_MODE_FAMILY) ? GS_PLAN_CAP_FAMILY : GS_PLAN_CAP_SPIN;
    p->stage = (int32_t)GS_PLAN_STAGE_SETUP;
    p->status = (int32_t)GS_PENDING;
    p->magic = PLANNER_MAGIC;
    return GS_OK;
}

static gs_status_t planner_run_spin(gs_planner_t *p)
{
    plan_ctx_t *c = &p->pb;
    gs_plan_spin_out_t *out = &p->spin_out;
    gs_real_t q_T[4], err, bx[3], cr[3];
    const gs_real_t ex[3] = {GS_R(1.0), GS_R(0.0), GS_R(0.0)};
    gs_status_t st;
    if (c->axis_target || c->v_free) {
        st = plan_family(c, c->v_free);
    } else {
        st = plan_enumerate(c);
    }
    if (st != GS_OK) { return st; }
    if (!c->have) { return (c->roots > 0u) ? GS_ERR_NO_FEASIBLE_PLAN : GS_ERR_RATE_LIMIT; }
    st = plan_finish(c, q_T);
    if (st != GS_OK) { return st; }
    if (c->axis_target) {
        gsq_rotate(q_T, ex, bx);
        gsv_cross(bx, c->axis, cr);
        err = gs_atan2(gsv_norm(cr), gsv_dot(bx, c->axis));
    } else {
        st = gs_quat_angle(q_T, c->qf, &err);
        if (st != GS_OK) { return st; }
    }
    out->v = c->best_b0;
    out->zeta = gs_sqrt(c->best_a[1] * c->best_a[1] + c->best_a[2] * c->best_a[2]);
    out->psi = -c->best_a[0];
    out->beta = gs_atan2(c->best_a[1], c->best_a[2]);
    gs_copy(q_T, out->q_T, 4u);
    out->angle_error = err;
    {
        const gs_real_t F2 = plan_f2(c, c->best_a, c->best_b0);
        out->F2 = F2;
        out->effort = plan_effort(c, c->best_a, c->best_b0, F2);
    }
    out->cone_margin = c->best_margin;
    out->roots_found = c->roots;
    out->iterations = c->iters;
    out->evaluations = c->evals;
    out->branch = c->best_n;
    return GS_OK;
}

gs_status_t gs_planner_resume(gs_planner_t *p, uint32_t budget)
{
    gs_status_t st;
    if (p == 0) { return GS_ERR_NULL; }
    if (p->magic != PLANNER_MAGIC) { return GS_ERR_NOT_INIT; }
    if (p->status != (int32_t)GS_PENDING) { return (gs_status_t)p->status; }
    if (budget == 0u) { return GS_ERR_RANGE; }
    st = (p->pb.kind == PLAN_NATURAL) ? planner_run_natural(p) : planner_run_spin(p);
    p->work_used = p->pb.evals;
    p->status = (int32_t)st;
    p->stage = (int32_t)GS_PLAN_STAGE_DONE;
    return st;
}

gs_status_t gs_planner_progress(const gs_planner_t *p, gs_plan_progress_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->magic != PLANNER_MAGIC) { return GS_ERR_NOT_INIT; }
    out->work_used = p->work_used;
    out->work_cap = p->work_cap;
    out->stage = p->stage;
    out->roots = p->pb.roots;
    return GS_OK;
}

gs_status_t gs_planner_result_natural(const gs_planner_t *p, gs_plan_natural_out_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->magic != PLANNER_MAGIC) { return GS_ERR_NOT_INIT; }
    if (p->pb.kind != PLAN_NATURAL) { return GS_ERR_CONFIG; }
    if (p->status != (int32_t)GS_OK) { return (gs_status_t)p->status; }
    *out = p->nat_out;
    return GS_OK;
}

gs_status_t gs_planner_result_spin(const gs_planner_t *p, gs_plan_spin_out_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->magic != PLANNER_MAGIC) { return GS_ERR_NOT_INIT; }
    if (p->pb.kind != PLAN_SPIN) { return GS_ERR_CONFIG; }
    if (p->status != (int32_t)GS_OK) { return (gs_status_t)p->status; }
    *out = p->spin_out;
    return GS_OK;
}

/* One-shot wrappers: begin + resume(cap) + result, with the planner on the caller's stack. */

gs_status_t gs_plan_natural(const gs_plan_natural_req_t *req, gs_plan_natural_out_t *out)
{
    gs_planner_t pl;
    gs_status_t st;
    if (req == 0 || out == 0) { return GS_ERR_NULL; }
    st = gs_planner_begin_natural(&pl, req);
    while (st == GS_OK || st == GS_PENDING) {
        st = gs_planner_resume(&pl, GS_PLAN_CAP_NATURAL);
        if (st == GS_OK) { return gs_planner_result_natural(&pl, out); }
    }
    return st;
}

gs_status_t gs_plan_spin(const gs_plan_spin_req_t *req, gs_plan_spin_out_t *out)
{
    gs_planner_t pl;
    gs_status_t st;
    if (req == 0 || out == 0) { return GS_ERR_NULL; }
    st = gs_planner_begin_spin(&pl, req);
    while (st == GS_OK || st == GS_PENDING) {
        st = gs_planner_resume(&pl, GS_PLAN_CAP_NATURAL);
        if (st == GS_OK) { return gs_planner_result_spin(&pl, out); }
    }
    return st;
}
