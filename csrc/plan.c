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
/* A spin target within this fraction of GS_PLAN_ANGLE_TOL of a rotation about body x
 * (|(Q2, Q3)|) is planned by the whole-turn family alone (docs/derivations.md §17). */
#define PLAN_AXIAL_EXACT GS_R(0.05)
#define PLAN_VFREE_M_MAX 64
/* units of the actions (plan.h, "work accounting") */
#define PLAN_U_SCALAR 1u
#define PLAN_U_COST 3u
#define PLAN_U_BRANCHES 1u
#define PLAN_U_CONE 1u

/* GS_PLAN_FLIGHT (geoslew/config.h): the planner of the flight module only, which commands
 * neither an attitude constraint nor a free v: their code is compiled out and such requests
 * are GS_ERR_CONFIG (flight images, tools/target/flight_main.c; README, issue 10). */
#ifdef GS_PLAN_FLIGHT
#define PLAN_VFREE(c) 0
#define PLAN_CONE_NONE(c) 1
#else
#define PLAN_VFREE(c) ((c)->v_free)
#define PLAN_CONE_NONE(c) ((c)->cone.kind == (int32_t)GS_CONE_NONE)
#endif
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

/* ---- costs and bounds --------------------------------------------------------- */

/* F2 of the spin-family member with rate vector a and spin rate b0: psi = -a_x,
 * alpha = b0 + psi, zeta = |(a_y, a_z)|, beta = atan2(a_y, a_z), in two actions (a Cortex-M3
 * flight step holds one planner action, and F2 whole with its bound was the costliest,
 * ~6,200 instructions there): plan_f2_args keeps zeta and beta (the square root and the
 * arctangent) in c, plan_f2_eval is gsp_f2 from them (~3,700). Every spin cost goes through
 * the pair, which the actions after a rate bound call in consecutive actions (the job's, or
 * the driver's with the job idle), so c holds that member's arguments. */
static void plan_f2_args(plan_ctx_t *c, const gs_real_t a[3])
{
    c->f2_zeta = gs_sqrt(a[1] * a[1] + a[2] * a[2]);
    c->f2_beta = gs_atan2(a[1], a[2]);
}

static gs_real_t plan_f2_eval(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0)
{
    return gsp_f2(c->J, b0, c->f2_zeta, b0 - a[0], c->f2_beta, c->T);
}

/* sqrt(T F2) + |J (w(0) - w_start)| + |J (w(T) - w_end)| for the spin-family member with
 * rate vector a: w(0) = [v, a_y, a_z], w(T) = [v, a_y cos aT + a_z sin aT, a_z cos aT - a_y sin aT]. */
static gs_real_t plan_effort(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, gs_real_t F2)
{
    gs_real_t s, co, d[3], e0, e1;
    gs_sincos(gs_reduce_2pi((b0 - a[0]) * c->T), &s, &co);
    d[0] = c->J[0] * (b0 - c->w_start[0]); d[1] = c->J[1] * (a[1] - c->w_start[1]); d[2] = c->J[2] * (a[2] - c->w_start[2]);
    e0 = gsv_norm(d);
    d[0] = c->J[0] * (b0 - c->w_end[0]);
    d[1] = c->J[1] * (a[1] * co + a[2] * s - c->w_end[1]);
    d[2] = c->J[2] * (a[2] * co - a[1] * s - c->w_end[2]);
    e1 = gsv_norm(d);
    return gs_sqrt(c->T * gs_max(F2, GS_R(0.0))) + e0 + e1;
}

/* The rate bound alone (plan_cost's first test). */
static int32_t plan_bound_ok(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0)
{
    const gs_real_t t2 = a[1] * a[1] + a[2] * a[2];
    if (c->kind == PLAN_NATURAL) {
        const gs_real_t w1 = c->J[1] * a[0] / c->J[0];
        return (w1 * w1 + t2 <= c->w_max * c->w_max) ? 1 : 0;
    }
    return (b0 * b0 + t2 <= c->w_max * c->w_max && gs_fabs(a[0]) <= c->psi_max) ? 1 : 0;
}

/* Nonzero when a family member (rate vector a, spin rate b0, inside the rate bound) can be
 * flown by the final check (docs/derivations.md §17, "members the final check can fly"): its
 * motion sets up, |a_x| <= GS_RATE_MAX (|a_y|, |a_z| <= w_max <= GS_RATE_MAX by the bound,
 * |b| = |b0 - a_x| <= 2 GS_RATE_MAX follows), and is evaluated up to T, T max(|a|, |b|) <=
 * (1 - 1e-4) 2 GS_PHASE_MAX (gs_coning_setup's t_max; the margin covers the rounding of the
 * reported rates and of t_max). Family members are offered without a polish (whose forward
 * model would drop them), so the family search ranks the others last, like points outside
 * the bound, and takes the best member that can be flown. */
static int32_t plan_flyable(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0)
{
    const gs_real_t lim = GS_R(1.9998) * GS_PHASE_MAX;   /* (1 - 1e-4) 2 GS_PHASE_MAX */
    const gs_real_t b = b0 + c->b1 * a[0];
    const gs_real_t r2 = gs_max(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], b * b);   /* max(|a|, |b|)^2 */
    return (gs_fabs(a[0]) <= GS_RATE_MAX && c->T * c->T * r2 <= lim * lim) ? 1 : 0;
}

/* Rate bound and cost of a natural motion with rate vector a: its energy (spin plans: the
 * bound, then F2 in two actions, plan_f2_args / plan_f2_eval). Returns 0 when outside the bound. */
static int32_t plan_cost(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0, gs_real_t *cost)
{
    const gs_real_t w1 = c->J[1] * a[0] / c->J[0];
    if (!plan_bound_ok(c, a, b0)) { return 0; }
    *cost = GS_R(0.5) * (c->J[0] * w1 * w1 + c->J[1] * (a[1] * a[1] + a[2] * a[2]));
    return gs_isfinite(*cost);
}

/* |w(0)|^2 of the motion with rate vector a: the tie-break between plans of equal cost. */
static gs_real_t plan_rate2(const plan_ctx_t *c, const gs_real_t a[3], gs_real_t b0)
{
    if (c->kind == PLAN_NATURAL) {
        const gs_real_t w1 = c->J[1] * a[0] / c->J[0];
        return w1 * w1 + a[1] * a[1] + a[2] * a[2];
    }
    return b0 * b0 + a[1] * a[1] + a[2] * a[2];
}

/* A candidate of this cost beats the best so far: cheaper by more than ctol, or as cheap
 * (within ctol) and gentler. */
static gs_real_t plan_tol(const plan_ctx_t *c)
{
    return c->ctol + GS_R(1.0e-6) * c->best_cost;
}

static int32_t plan_better(const plan_ctx_t *c, gs_real_t cost, const gs_real_t a[3], gs_real_t b0)
{
    if (!c->have || cost < c->best_cost - plan_tol(c)) { return 1; }
    return (cost <= c->best_cost + plan_tol(c) && plan_rate2(c, a, b0) < c->best_rate2) ? 1 : 0;
}

/* ---- attitude constraint ------------------------------------------------------ */

#ifndef GS_PLAN_FLIGHT
static gs_real_t cone_cos(const plan_ctx_t *c, const gs_coning_t *mot, gs_real_t t)
{
    gs_real_t q[4], d[3];
    (void)gs_coning_eval(mot, t, q, 0);
    gsq_rotate(q, c->cone.boresight_B, d);
    return gsv_dot(d, c->cone.axis_R);
}
#endif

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

/* |sin(x) / x| for the bracket estimate, with sin taken at x reduced by 2 pi k
 * (gs_reduce_2pi): the library's sinf takes its multi-word reduction beyond |x| ~ 200 rad,
 * thousands of instructions inside one unit on Cortex-M4F (docs/derivations.md §6). Beyond
 * the reduction's range (|x| >= 2e5, or a non-finite x) the bound 1/|x| (>= |sinc x|, so F2
 * stays a lower bound; 0 for an infinite x, NaN for NaN). */
static gs_real_t plan_sinc_abs(gs_real_t x)
{
    gs_real_t s, c;
    const gs_real_t ax = gs_fabs(x);
    if (!(ax > GS_PI)) { return gs_fabs(gs_sinc(x)); }
    if (!(ax < GS_R(2.0e5))) { return GS_R(1.0) / ax; }   /* GCOVR_EXCL_BR_LINE COV-34 */
    gs_sincos(gs_reduce_2pi(x), &s, &c);
    (void)c;
    return gs_fabs(s) / ax;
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
        const gs_real_t s1 = plan_sinc_abs(x), s2 = plan_sinc_abs(GS_R(2.0) * x);
        const gs_real_t d1 = c->J[1] - c->J[2];
        const gs_real_t g2 = c->J[1] * al + (c->J[0] - c->J[2]) * c->b0;
        const gs_real_t g3 = c->J[2] * al + (c->J[0] - c->J[1]) * c->b0;
        *cost = z2 * GS_R(0.03125) * c->T * (z2 * d1 * d1 * GS_R(4.0) * (GS_R(1.0) - s2)
                + GS_R(16.0) * (g2 * g2 + g3 * g3) * (GS_R(1.0) - s1));
        return gs_max((c->b0 * c->b0 + t2) / (c->w_max * c->w_max), (ax * ax) / (c->psi_max * c->psi_max));
    }
    return r2 / (c->w_max * c->w_max);
}

/* Final check of the chosen plan (docs/derivations.md §6): the forward model re-evaluated at
 * T must reach the target within GS_PLAN_ANGLE_TOL (axis target: the body-x pointing error),
 * the rates must meet the bound, and every output must be finite; the result is written
 * into the planner only then. */
/* q(T) of a set-up motion: the product form of gs_coning_eval (docs/derivations.md §2 and
 * §6) with the two half-angle phases reduced by 2 pi first, the same attitude to
 * ~1e-7 rad in float at the cost of small-argument sines (the final check's phases reach
 * hundreds of rad, where the library's sin/cos take a slow path). */
static gs_status_t plan_attitude_at_T(const plan_ctx_t *c, const gs_coning_t *m, gs_real_t q[4])
{
    gs_real_t ca, sa, cb, sb, e[4];
    uint32_t i;
    if (!(c->T <= m->t_max)) { return GS_ERR_TIME; }
    gs_sincos(gs_reduce_2pi(GS_R(0.5) * m->amag * c->T), &sa, &ca);
    gs_sincos(gs_reduce_2pi(GS_R(0.5) * m->b * c->T), &sb, &cb);
    for (i = 0u; i < 4u; ++i) { e[i] = ca * m->q_i[i] + sa * m->qa[i]; }
    q[0] = e[0] * cb - e[1] * sb;
    q[1] = e[0] * sb + e[1] * cb;
    q[2] = e[2] * cb + e[3] * sb;
    q[3] = e[3] * cb - e[2] * sb;
    return gs_all_finite(q, 4u) ? GS_OK : GS_ERR_NONFINITE;   /* GCOVR_EXCL_BR_LINE COV-35 */
}

/* |(x, y, z)| scaled by its largest component first: no square underflows or overflows
 * (the rate bound of the final check holds for the reported rates at any scale). */
static gs_real_t plan_norm_scaled(gs_real_t x, gs_real_t y, gs_real_t z)
{
    const gs_real_t m = gs_max(gs_fabs(x), gs_max(gs_fabs(y), gs_fabs(z)));
    gs_real_t u, v, w;
    if (!(m > GS_R(0.0))) { return m; }   /* 0 (or NaN, which fails every bound) */
    u = x / m; v = y / m; w = z / m;
    return m * gs_sqrt(u * u + v * v + w * w);
}

/* The reported plan (docs/derivations.md §6), computed at D_FINISH: natural w0 = [a_x / (J1/Js),
 * a_y, a_z] into d->pa, spin (v, zeta, psi, beta) into d->pa[0..2] = (zeta, psi, beta) and
 * d->pb0 = v; and the motion of exactly these numbers, as gs_natural_init and gs_spin_init
 * set it up, into the idle job's j->tp (rate vector a) and j->h (spin rate b), which the final
 * check flies (so an output that underflowed or lost its value is caught). */
static void plan_report_rates(const plan_ctx_t *c, gs_plan_driver_t *d, gs_plan_job_t *j)
{
    if (c->kind == PLAN_NATURAL) {
        /* r = J1 / Js in (0, 2] (Js / J1 may overflow); r = 0 with a_x != 0 gives a
         * non-finite w0, refused by the output check */
        const gs_real_t r = c->J[0] / c->J[1];
        d->pa[0] = (c->best_a[0] == GS_R(0.0)) ? GS_R(0.0) : c->best_a[0] / r;
        d->pa[1] = c->best_a[1];
        d->pa[2] = c->best_a[2];
        d->pb0 = GS_R(0.0);
        j->tp[0] = r * d->pa[0];
        j->tp[1] = d->pa[1];
        j->tp[2] = d->pa[2];
        j->h = d->pa[0] * ((c->J[1] - c->J[0]) / c->J[1]);
    } else {
        gs_real_t sb, cb;
        d->pa[0] = gs_sqrt(c->best_a[1] * c->best_a[1] + c->best_a[2] * c->best_a[2]);
        d->pa[1] = -c->best_a[0];
        d->pa[2] = gs_atan2(c->best_a[1], c->best_a[2]);
        d->pb0 = c->best_b0;
        if (!(d->pa[0] > GS_R(0.0))) {
            /* zeta underflowed (or is 0): scaled, as plan_norm_scaled */
            d->pa[0] = plan_norm_scaled(GS_R(0.0), c->best_a[1], c->best_a[2]);
        }
        gs_sincos(d->pa[2], &sb, &cb);
        j->tp[0] = -d->pa[1];
        j->tp[1] = d->pa[0] * sb;
        j->tp[2] = d->pa[0] * cb;
        j->h = d->pb0 + d->pa[1];
    }
}

/* The forward model of the reported plan (plan_report_rates). */
static gs_status_t plan_report_motion(const plan_ctx_t *c, const gs_plan_job_t *j, gs_coning_t *mot)
{
    gs_copy(j->tp, mot->a, 3u);
    mot->b = j->h;
    gs_copy(c->qi, mot->q_i, 4u);
    return gs_coning_setup(mot);
}

/* The rate bound on the reported rates, exact up to rounding (4 eps): natural |w0| <= w_max;
 * spin sqrt(v^2 + zeta^2) <= w_max. (Spin |psi| <= psi_max needs no re-check: psi = -a_x
 * exactly, and the accepted a_x met plan_bound_ok's |a_x| <= psi_max.) */
static int32_t plan_report_bound_ok(const plan_ctx_t *c, const gs_plan_driver_t *d)
{
    const gs_real_t slack = GS_R(1.0) + GS_R(4.0) * PLAN_EPS;
    if (c->kind == PLAN_NATURAL) {
        return (plan_norm_scaled(d->pa[0], d->pa[1], d->pa[2]) <= c->w_max * slack) ? 1 : 0;
    }
    return (plan_norm_scaled(d->pb0, d->pa[0], GS_R(0.0)) <= c->w_max * slack) ? 1 : 0;
}

static gs_status_t plan_check_forward(gs_planner_t *p)
{
    const gs_status_t st = plan_attitude_at_T(&p->pb, &p->job.mot, p->drv.qT);   /* set up by D_CHECK */
    return (st == GS_OK) ? GS_OK : GS_ERR_NO_CONVERGENCE;   /* GCOVR_EXCL_BR_LINE COV-35 */
}

/* The final check's miss of the attitude reached at T (plan_check_forward, the action
 * before: the two in one were ~5,500-6,000 instructions on Cortex-M3). */
static gs_status_t plan_check_miss(gs_planner_t *p)
{
    const plan_ctx_t *c = &p->pb;
    gs_plan_driver_t *d = &p->drv;
    gs_real_t bx[3], cr[3];
    const gs_real_t ex[3] = {GS_R(1.0), GS_R(0.0), GS_R(0.0)};
    gs_status_t st;
    if (c->axis_target != 0) {
        gsq_rotate(d->qT, ex, bx);
        gsv_cross(bx, c->axis, cr);
        d->err = gs_atan2(gsv_norm(cr), gsv_dot(bx, c->axis));
    } else {
        st = gs_quat_angle(d->qT, c->qf, &d->err);
        if (st != GS_OK) { return GS_ERR_NO_CONVERGENCE; }   /* GCOVR_EXCL_BR_LINE COV-35 */
    }
    return (d->err <= GS_PLAN_ANGLE_TOL) ? GS_OK : GS_ERR_NO_CONVERGENCE;
}

static gs_status_t plan_check_outputs(gs_planner_t *p)
{
    const plan_ctx_t *c = &p->pb;
    const gs_plan_driver_t *d = &p->drv;
    if (c->kind == PLAN_NATURAL) {
        gs_plan_natural_out_t o;
        gs_copy(d->pa, o.w0, 3u);   /* the reported rates the final check flew */
        gs_copy(d->qT, o.q_T, 4u);
        o.angle_error = d->err;
        o.energy = c->best_cost;
        o.cone_margin = c->best_margin;
        o.roots_found = (c->roots > 0u) ? c->roots : 1u;   /* plan.h: >= 1 on GS_OK */
        o.iterations = c->iters;
        o.evaluations = c->evals;
        o.branch = c->best_n;
        /* energy = (J1 w1^2 + Js wt^2) / 2 >= 0 whenever finite */
        if (!gs_all_finite(o.w0, 3u) || !gs_isfinite(o.energy) || !gs_isfinite(o.cone_margin)) { return GS_ERR_NONFINITE; }   /* GCOVR_EXCL_BR_LINE COV-36 */
        p->nat_out = o;
    } else {
        gs_plan_spin_out_t o;
        const gs_real_t F2 = d->pcost;   /* D_CHECK_F2 */
        o.v = d->pb0;          /* the reported parameters the final check flew */
        o.zeta = d->pa[0];
        o.psi = d->pa[1];
        o.beta = d->pa[2];
        gs_copy(d->qT, o.q_T, 4u);
        o.angle_error = d->err;
        o.F2 = F2;
        o.effort = plan_effort(c, c->best_a, c->best_b0, F2);
        o.cone_margin = c->best_margin;
        o.roots_found = (c->roots > 0u) ? c->roots : 1u;   /* plan.h: >= 1 on GS_OK */
        o.iterations = c->iters;
        o.evaluations = c->evals;
        o.branch = c->best_n;
        if (!gs_isfinite(o.v) || !gs_isfinite(o.zeta) || !gs_isfinite(o.psi) || !gs_isfinite(o.beta) ||   /* GCOVR_EXCL_BR_LINE COV-36 */
            !gs_isfinite(o.F2) || !gs_isfinite(o.effort) || !gs_isfinite(o.cone_margin) || !(o.F2 >= GS_R(0.0))) {
            return GS_ERR_NONFINITE;
        }
        p->spin_out = o;
    }
    return GS_OK;
}

/* ---- the resumable engine ------------------------------------------------------
 * Every action below does a bounded amount of work and returns the units it cost (plan.h,
 * "work accounting"); gs_planner_resume runs actions until its budget is spent. The job
 * (one candidate root) runs before the driver whenever it is active. */

/* job steps */
#define J_IDLE 0
#define J_REFINE 1
#define J_COUNT 2
#define J_RATES 3
#define J_GN_R0 4
#define J_GN_COL 5
#define J_GN_STEP 6
#define J_OFFER 7
#define J_CONE_INIT 8
#define J_CONE_GRID 9
#define J_CONE_G1 10
#define J_CONE_G2 11
#define J_CONE_GOLD 12
#define J_OFFER_EFFORT 13
#define J_COUNT_BOUND 14
#define J_COUNT_EFFORT 15
#define J_COUNT_F2 16
#define J_OFFER_F2 17
#define J_GN_SOLVE 18
#define J_CONE_END 19

/* driver steps */
#define D_START 0
#define D_SCAN_INIT 1
#define D_SCAN_POINT 2
#define D_SCAN_BRANCH 3
#define D_BRACKET 4
#define D_VERTEX 5
#define D_SCAN_END 6
#define D_AXIAL 7
#define D_SPHERE 8
#define D_FAM_INIT 9
#define D_FAM_PICK 10
#define D_FAM_GRID 11
#define D_FAM_GOLD_INIT 12
#define D_FAM_GOLD 13
#define D_FAM_FINAL 14
#define D_FAM_NEXT 15
#define D_PT_RATES 16
#define D_PT_COST 17
#define D_FINISH 18
#define D_CHECK 19
#define D_CHECK_COST 20
#define D_CHECK_OUT 21
#define D_CHECK_F2 24
#define D_CHECK_EVAL 25
#define D_PT_EFFORT 26
#define D_SPIN_AX_INIT 27
#define D_SPIN_AX 28
#define D_PT_F2 29
#define D_CHECK_F2_EVAL 30
#define D_CHECK_MISS 31

/* family return points (after a family point was evaluated) */
#define R_GRID 1
#define R_GINIT1 2
#define R_GINIT2 3
#define R_GOLD_X1 4
#define R_GOLD_X2 5
#define R_FINAL 6

#define PLAN_BIG GS_R(3.0e38)
#define U1 1u

static void job_idle(gs_plan_job_t *j) { j->step = J_IDLE; }

/* A near-bound root counted (J_COUNT_BOUND): count_only 2 (spin plans' single scan pass, a
 * root that may win) goes on to its rates and polish, as pass 1 would refine it. */
static void job_counted(plan_ctx_t *c, gs_plan_job_t *j)
{
    c->roots += 1u;
    if (j->count_only == 2) { j->count_only = 0; j->step = J_RATES; }
}

/* Start the pipeline from a bracket [xa, xb] of h_n. */
static void job_refine(gs_plan_job_t *j, const gs_plan_bracket_t *b, int32_t count_only)
{
    j->n = b->n; j->count_only = count_only;
    j->xa = b->xa; j->ha = b->ha; j->xb = b->xb; j->hb = b->hb; j->x = b->xb;
    j->side = 0; j->it = 0u;
    j->step = (b->hb == GS_R(0.0)) ? (count_only ? J_COUNT : J_RATES) : J_REFINE;
}

/* Start at the polish of rate vector a (spin rate b0) on branch n. */
static void job_polish(gs_plan_job_t *j, int32_t n, const gs_real_t a[3], gs_real_t b0)
{
    j->n = n; j->count_only = 0;
    gs_copy(a, j->a, 3u); j->b0 = b0;
    j->gn_it = 0u;
    j->fwd = 0;
    j->step = J_GN_R0;
}

static void job_offer(gs_plan_job_t *j, int32_t n, const gs_real_t a[3], gs_real_t b0)
{
    j->n = n; j->count_only = 0;
    j->best = GS_R(0.0);   /* a family member: exact by construction, no residual */
    gs_copy(a, j->a, 3u); j->b0 = b0;
    j->step = J_OFFER;
}

/* Cramer solve of the Gauss-Newton step d = -Jm^-1 r; 0 when Jm is singular. */
static int32_t gn_solve(const gs_real_t Jm[3][3], const gs_real_t r[3], gs_real_t d[3])
{
    const gs_real_t det = Jm[0][0] * (Jm[1][1] * Jm[2][2] - Jm[1][2] * Jm[2][1])
                        - Jm[0][1] * (Jm[1][0] * Jm[2][2] - Jm[1][2] * Jm[2][0])
                        + Jm[0][2] * (Jm[1][0] * Jm[2][1] - Jm[1][1] * Jm[2][0]);
    if (!(gs_fabs(det) > GS_R(1.0e-30))) { return 0; }
    d[0] = -(r[0] * (Jm[1][1] * Jm[2][2] - Jm[1][2] * Jm[2][1])
           - Jm[0][1] * (r[1] * Jm[2][2] - Jm[1][2] * r[2])
           + Jm[0][2] * (r[1] * Jm[2][1] - Jm[1][1] * r[2])) / det;
    d[1] = -(Jm[0][0] * (r[1] * Jm[2][2] - Jm[1][2] * r[2])
           - r[0] * (Jm[1][0] * Jm[2][2] - Jm[1][2] * Jm[2][0])
           + Jm[0][2] * (Jm[1][0] * r[2] - r[1] * Jm[2][0])) / det;
    d[2] = -(Jm[0][0] * (Jm[1][1] * r[2] - r[1] * Jm[2][1])
           - Jm[0][1] * (Jm[1][0] * r[2] - r[1] * Jm[2][0])
           + r[0] * (Jm[1][0] * Jm[2][1] - Jm[1][1] * Jm[2][0])) / det;
    return gs_all_finite(d, 3u);
}

static void plan_accept(plan_ctx_t *c, const gs_plan_job_t *j, gs_real_t margin)
{
    c->have = 1;
    c->best_cost = j->cost;
    gs_copy(j->a, c->best_a, 3u);
    c->best_b0 = j->b0;
    c->best_n = j->n;
    c->best_margin = margin;
    c->best_rate2 = plan_rate2(c, j->a, j->b0);
}

#ifndef GS_PLAN_FLIGHT
/* Angular margin [rad] of the worst sample sgn * cos(angle) = g (positive: constraint kept). */
static gs_real_t cone_margin_of(const plan_ctx_t *c, gs_real_t worst)
{
    /* keep-out (s = 1): acos(g) - cone; keep-in (s = -1): cone - acos(-g) */
    const gs_real_t sg = (c->cone.kind == (int32_t)GS_CONE_KEEP_OUT) ? GS_R(1.0) : -GS_R(1.0);
    return sg * (gs_acos(gs_clamp(sg * worst, -GS_R(1.0), GS_R(1.0))) - gs_acos(c->cos_cone));
}
#endif

/* The forward model in two actions: set up the motion with rates t in j->mot (1: done, j->fwd
 * set), then evaluate the residual r = vec(q_f* (x) q(T)) (scalar made >= 0) from it. */
static int32_t job_fwd_setup(const plan_ctx_t *c, gs_plan_job_t *j, const gs_real_t t[3])
{
    gs_copy(t, j->tp, 3u);
    if (plan_motion(c, t, j->b0, &j->mot) != GS_OK) { return 0; }
    j->fwd = 1;
    return 1;
}

/* Largest half-angle phase [rad] the forward model takes to gs_coning_eval: beyond it (a
 * root on a high branch, |u| = theta + 2 pi n of hundreds of rad) newlib's sinf/cosf switch to
 * their multi-word reduction, about 1,700 instructions each on Cortex-M4F, so the model takes
 * plan_attitude_at_T (phases reduced by 2 pi first; the same attitude to ~1e-7 rad in float).
 * 2^7 pi/2 ~ 201 rad is where that reduction starts; below it the result is gs_coning_eval's. */
#define PLAN_PHASE_FAST GS_R(200.0)

static gs_status_t job_fwd_eval(plan_ctx_t *c, const gs_plan_job_t *j, gs_real_t r[3])
{
    gs_real_t q[4], e[4], fc[4];
    const gs_real_t pa = GS_R(0.5) * j->mot.amag * c->T, pb = GS_R(0.5) * j->mot.b * c->T;
    const gs_status_t st = (gs_fabs(pa) <= PLAN_PHASE_FAST && gs_fabs(pb) <= PLAN_PHASE_FAST)
                           ? gs_coning_eval(&j->mot, c->T, q, 0) : plan_attitude_at_T(c, &j->mot, q);
    c->evals += 1u;
    if (st != GS_OK) { return st; }
    gsq_conj(c->qf, fc);
    gsq_mul(fc, q, e);
    if (e[0] < GS_R(0.0)) { e[1] = -e[1]; e[2] = -e[2]; e[3] = -e[3]; }
    r[0] = e[1]; r[1] = e[2]; r[2] = e[3];
    return GS_OK;
}

/* After the cost of the job's candidate (ok: inside the bound, finite): drop it, accept it, or
 * go on to the cone check (only for a candidate that would win). */
static void offer_decide(plan_ctx_t *c, gs_plan_job_t *j, int32_t ok)
{
    if (!ok || !plan_better(c, j->cost, j->a, j->b0)) {
        job_idle(j);
    } else if (PLAN_CONE_NONE(c)) {
        plan_accept(c, j, GS_R(0.0));
        job_idle(j);
    } else {
        j->step = J_CONE_INIT;
    }
}

/* One action of the candidate pipeline. */
GS_NOINLINE static uint32_t job_action(plan_ctx_t *c, gs_plan_job_t *j)
{
    gs_real_t th, sx, hx, rp[3], d[3], t[3], g;
#ifndef GS_PLAN_FLIGHT
    gs_real_t q[4], dv[3];
#endif
    uint32_t i;
    switch (j->step) {
    case J_REFINE:
        /* one Illinois false-position step on h_n over [xa, xb] */
        c->iters += 1u;
        j->x = (j->ha * j->xb - j->hb * j->xa) / (j->ha - j->hb);
        if (!(j->x > gs_min(j->xa, j->xb) && j->x < gs_max(j->xa, j->xb))) { j->x = GS_R(0.5) * (j->xa + j->xb); }
        hx = plan_h(c, j->n, j->x, &th, &sx);
        j->it += 1u;
        if (hx != GS_R(0.0)) {
            if ((hx > GS_R(0.0)) == (j->hb > GS_R(0.0))) {
                j->xb = j->x; j->hb = hx;
                if (j->side == -1) { j->ha *= GS_R(0.5); }
                j->side = -1;
            } else {
                j->xa = j->x; j->ha = hx;
                if (j->side == 1) { j->hb *= GS_R(0.5); }
                j->side = 1;
            }
        }
        if (hx == GS_R(0.0) || j->it >= GS_PLAN_REFINE_MAX ||
            gs_fabs(j->xb - j->xa) <= GS_R(4.0) * PLAN_EPS * (GS_R(1.0) + gs_fabs(j->x))) {
            j->step = j->count_only ? J_COUNT : J_RATES;
        }
        return PLAN_U_SCALAR;
    case J_COUNT:
        /* near the rate bound: count the refined root exactly (its rates; the bound next) */
        plan_rates(c, j->n, j->x, j->a);
        j->step = J_COUNT_BOUND;
        return PLAN_U_SCALAR;
    case J_COUNT_BOUND:
        if (c->kind == PLAN_SPIN) {
            /* the bound and F2's arguments here, F2 next action (J_COUNT_F2; least effort: the
             * effort measure after it) */
            if (plan_bound_ok(c, j->a, c->b0) != 0) {
                plan_f2_args(c, j->a);
                j->step = J_COUNT_F2;
                return PLAN_U_SCALAR;
            }
            job_idle(j);
            return PLAN_U_COST;
        }
        job_idle(j);
        if (plan_cost(c, j->a, c->b0, &j->cost) != 0) { job_counted(c, j); }
        return PLAN_U_COST;
    case J_COUNT_F2:
        j->cost = plan_f2_eval(c, j->a, c->b0);
        if (c->effort != 0) {
            j->step = J_COUNT_EFFORT;
        } else {
            job_idle(j);
            if (gs_isfinite(j->cost) != 0) { job_counted(c, j); }
        }
        return PLAN_U_COST - PLAN_U_SCALAR;
    case J_COUNT_EFFORT:
        job_idle(j);
        if (gs_isfinite(plan_effort(c, j->a, c->b0, j->cost)) != 0) { job_counted(c, j); }
        return PLAN_U_COST;
    case J_RATES:
        plan_rates(c, j->n, j->x, j->a);
        j->b0 = c->b0;
        j->gn_it = 0u;
        j->fwd = 0;
        j->step = J_GN_R0;
        return PLAN_U_SCALAR;
    case J_GN_R0:
        /* Gauss-Newton on the full quaternion residual: residual at the start point */
        if (!j->fwd) {
            if (!job_fwd_setup(c, j, j->a)) { job_idle(j); }
            return PLAN_U_SCALAR;
        }
        j->fwd = 0;
        if (job_fwd_eval(c, j, j->r) != GS_OK) { job_idle(j); return GS_PLAN_UNITS_FORWARD - 1u; }   /* GCOVR_EXCL_BR_LINE COV-91 */
        j->best = gsv_norm(j->r);
        j->col = 0u;
        j->step = (j->best > PLAN_GN_TOL && GS_PLAN_GN_MAX > 0u) ? J_GN_COL : J_OFFER;
        return GS_PLAN_UNITS_FORWARD - 1u;
    case J_GN_COL:
        /* one column of the forward-difference Jacobian */
        if (!j->fwd) {
            if (j->col == 0u) { c->iters += 1u; j->h = GS_R(1.0e-3) * gsv_norm(j->a) + GS_R(1.0e-9); }
            gs_copy(j->a, t, 3u);
            /* a_x also turns body x at (1 + b1) times its own rate (slender bodies: b1 >> 1), so
             * its step is scaled by min(1, 4 / (1 + |b1|)) to keep the difference in the linear range
             * (not below: near-axial targets need the full step against float rounding) */
            j->gstep = (j->col == 0u) ? j->h * gs_min(GS_R(1.0), GS_R(4.0) / (GS_R(1.0) + gs_fabs(c->b1))) : j->h;
            t[j->col] += j->gstep;
            if (!job_fwd_setup(c, j, t)) { j->step = J_OFFER; }
            return PLAN_U_SCALAR;
        }
        j->fwd = 0;
        if (job_fwd_eval(c, j, rp) != GS_OK) { j->step = J_OFFER; return GS_PLAN_UNITS_FORWARD - 1u; }
        for (i = 0u; i < 3u; ++i) { j->Jm[i][j->col] = (rp[i] - j->r[i]) / j->gstep; }
        j->col += 1u;
        if (j->col >= 3u) { j->step = J_GN_SOLVE; }
        return GS_PLAN_UNITS_FORWARD - 1u;
    case J_GN_SOLVE:
        /* the Gauss-Newton step solved, its trial point kept in tp (an action of its own: with
         * the forward model's set-up ~5,700 instructions on Cortex-M3) */
        j->step = J_OFFER;
        if (!gn_solve(j->Jm, j->r, d)) { return PLAN_U_SCALAR; }
        t[0] = j->a[0] + d[0]; t[1] = j->a[1] + d[1]; t[2] = j->a[2] + d[2];
        if (gs_all_finite(t, 3u) != 0) {
            gs_copy(t, j->tp, 3u);
            j->step = J_GN_STEP;
        }
        return PLAN_U_SCALAR;
    case J_GN_STEP:
        if (!j->fwd) {
            /* the trial point's forward model set up */
            gs_copy(j->tp, t, 3u);
            j->step = job_fwd_setup(c, j, t) ? J_GN_STEP : J_OFFER;
            return PLAN_U_SCALAR;
        }
        j->fwd = 0;
        j->step = J_OFFER;
        if (job_fwd_eval(c, j, rp) != GS_OK) { return GS_PLAN_UNITS_FORWARD - 1u; }
        g = gsv_norm(rp);
        if (g < j->best) {
            gs_copy(j->tp, j->a, 3u);
            gs_copy(rp, j->r, 3u);
            j->best = g;
            j->gn_it += 1u;
            if (j->gn_it < GS_PLAN_GN_MAX && g > PLAN_GN_TOL) { j->col = 0u; j->step = J_GN_COL; }
        }
        return GS_PLAN_UNITS_FORWARD - 1u;
    case J_OFFER:
        /* a polished candidate whose quaternion residual |r| = sin(miss / 2) is beyond the final
         * check's tolerance is no plan: dropped here, so that it cannot displace a converged
         * root (e.g. the rest point polished towards a rotation about a transverse axis, where
         * the Jacobian at a = 0 is singular in float32) and fail the final check */
        if (!(j->best <= GS_R(0.5) * GS_PLAN_ANGLE_TOL)) { job_idle(j); return PLAN_U_COST; }
        /* bound and cost; spin plans: the bound and F2's arguments here, F2 next action
         * (J_OFFER_F2; least effort: the effort measure after it) */
        if (c->kind == PLAN_SPIN) {
            if (plan_bound_ok(c, j->a, j->b0) != 0) {
                plan_f2_args(c, j->a);
                j->step = J_OFFER_F2;
                return PLAN_U_SCALAR;
            }
            if (c->effort != 0) { job_idle(j); } else { offer_decide(c, j, 0); }
            return PLAN_U_COST;
        }
        offer_decide(c, j, plan_cost(c, j->a, j->b0, &j->cost));
        return PLAN_U_COST;
    case J_OFFER_F2:
        j->cost = plan_f2_eval(c, j->a, j->b0);
        if (c->effort != 0) {
            j->step = gs_isfinite(j->cost) ? J_OFFER_EFFORT : J_IDLE;
        } else {
            offer_decide(c, j, gs_isfinite(j->cost));
        }
        return PLAN_U_COST - PLAN_U_SCALAR;
    case J_OFFER_EFFORT:
        j->cost = plan_effort(c, j->a, j->b0, j->cost);
        offer_decide(c, j, gs_isfinite(j->cost));
        return PLAN_U_COST;
#ifndef GS_PLAN_FLIGHT
    case J_CONE_INIT:
        j->sgn = (c->cone.kind == (int32_t)GS_CONE_KEEP_OUT) ? GS_R(1.0) : GS_R(-1.0);
        j->dt = c->T / ((gs_real_t)GS_PLAN_CHECK_POINTS - GS_R(1.0));
        /* every candidate here sets up and is evaluated up to T (polished ones were, family
         * members passed plan_flyable): the check stays so that a failure cannot be ignored */
        if (plan_motion(c, j->a, j->b0, &j->mot) != GS_OK) { job_idle(j); return PLAN_U_SCALAR; }   /* GCOVR_EXCL_BR_LINE COV-90 */
        if (gs_coning_stepper_init(&j->mot, GS_R(0.0), j->dt, &j->stp) != GS_OK) { job_idle(j); return PLAN_U_SCALAR; }   /* GCOVR_EXCL_BR_LINE COV-51 */
        j->worst = -GS_R(2.0); j->kw = 0u; j->ck = 0u;
        j->step = J_CONE_GRID;
        return PLAN_U_SCALAR;
    case J_CONE_GRID:
        j->stp.mot = &j->mot;   /* the planner may have been copied since the last action */
        for (i = 0u; i < GS_PLAN_CONE_CHUNK && j->ck < GS_PLAN_CHECK_POINTS; ++i) {   /* GCOVR_EXCL_BR_LINE COV-51 */
            if (gs_coning_stepper_next(&j->stp, q, 0) != GS_OK) { job_idle(j); return PLAN_U_CONE; }   /* GCOVR_EXCL_BR_LINE COV-90 */
            gsq_rotate(q, c->cone.boresight_B, dv);
            g = j->sgn * gsv_dot(dv, c->cone.axis_R);
            if (g > j->worst) { j->worst = g; j->kw = j->ck; }
            j->ck += 1u;
        }
        c->evals += i;
        if (j->ck >= GS_PLAN_CHECK_POINTS) {
            j->lo = (j->kw > 0u) ? j->dt * ((gs_real_t)j->kw - GS_R(1.0)) : GS_R(0.0);
            j->hi = gs_min(c->T, j->dt * ((gs_real_t)j->kw + GS_R(1.0)));
            j->x1 = j->lo + PLAN_GOLDEN * (j->hi - j->lo); j->x2 = j->hi - PLAN_GOLDEN * (j->hi - j->lo);
            j->step = J_CONE_G1;
        }
        return PLAN_U_CONE;
    case J_CONE_G1:
        j->g1 = j->sgn * cone_cos(c, &j->mot, j->x1);
        c->evals += 1u;
        j->step = J_CONE_G2;
        return PLAN_U_SCALAR;
    case J_CONE_G2:
        j->g2 = j->sgn * cone_cos(c, &j->mot, j->x2);
        c->evals += 1u;
        j->cit = 0u;
        j->step = J_CONE_GOLD;
        return PLAN_U_SCALAR;
    case J_CONE_GOLD:
        /* golden section on the worst sample's neighbourhood */
        if (j->g1 > j->g2) {
            j->hi = j->x2; j->x2 = j->x1; j->g2 = j->g1; j->x1 = j->lo + PLAN_GOLDEN * (j->hi - j->lo);
            j->g1 = j->sgn * cone_cos(c, &j->mot, j->x1);
        } else {
            j->lo = j->x1; j->x1 = j->x2; j->g1 = j->g2; j->x2 = j->hi - PLAN_GOLDEN * (j->hi - j->lo);
            j->g2 = j->sgn * cone_cos(c, &j->mot, j->x2);
        }
        c->evals += 1u;
        j->cit += 1u;
        if (j->cit >= GS_PLAN_REFINE_MAX / 2u) { j->step = J_CONE_END; }
        return PLAN_U_SCALAR;
    case J_CONE_END: {
        /* the margin (two arc cosines) and the acceptance in an action of their own: with the
         * last golden-section step they were one unit of up to 7,645 instructions on Cortex-M3
         * (plan.h, "work accounting") */
        const gs_real_t m = cone_margin_of(c, gs_max(j->worst, gs_max(j->g1, j->g2)));
        /* plan_better held at the offer (offer_decide) and still holds: only this job
         * accepts, and the driver does not run while it is busy (gs_planner_resume) */
        if (m >= GS_R(0.0)) { plan_accept(c, j, m); }
        job_idle(j);
        return PLAN_U_SCALAR;
    }
#endif
    default:
        job_idle(j);
        return U1;
    }
}

/* ---- driver: the h_n grid scan ---- */

static void scan_setup(plan_ctx_t *c, gs_plan_driver_t *d)
{
    /* sizes validated in floating point by plan_check_size before these conversions */
    const gs_real_t nbr = c->rot_max / GS_TWO_PI;
    d->nlo = (int32_t)nbr + 1;
    d->nhi = d->nlo - 1;
    d->nlo = -d->nlo;
    d->mmax = 0;
    if (gs_fabs(c->b1) >= GS_R(1.0e-6)) {
        const gs_real_t half = GS_R(0.5) * gs_fabs(c->b1) * c->s_max;
        d->chi_lo = c->gamma - GS_R(0.5) * c->T * c->b0 - half;
        const gs_real_t ngrid = GS_R(2.0) * half / GS_TWO_PI * (gs_real_t)GS_PLAN_GRID_PER_TURN;
        d->npts = (uint32_t)ngrid + 8u;
        d->dchi = GS_R(2.0) * half / ((gs_real_t)d->npts - GS_R(1.0)); /* npts <= GS_PLAN_GRID_MAX: exact */
    } else {
        d->npts = 0u;
        d->dchi = GS_R(0.0);
        d->chi_lo = c->gamma - GS_R(0.5) * c->T * c->b0;
    }
}

/* Distance of the interval [lo, hi] from 0. */
static gs_real_t plan_dist0(gs_real_t lo, gs_real_t hi)
{
    return (lo > GS_R(0.0)) ? lo : ((hi < GS_R(0.0)) ? -hi : GS_R(0.0));
}

/* Nonzero when the bracket's root (estimated rate ratio, cost estimate est) may beat the best
 * plan so far and is refined. 5% slack on the rate: the refined root decides (the offer checks
 * the exact bound). Spin plans: est is a lower bound of F2, so a root that cannot beat the best
 * so far (5% margin for the interpolation) is not refined; least effort likewise with
 * effort >= sqrt(T F2) >= sqrt(T est / 1.05) (docs/derivations.md §17). */
static int32_t scan_may_win(const plan_ctx_t *c, const gs_plan_driver_t *d, gs_real_t ratio, gs_real_t est)
{
    if (ratio > GS_R(1.1025) || est > d->threshold) { return 0; }
    if (c->kind == PLAN_SPIN && !c->effort && c->have && est > GS_R(1.05) * c->best_cost) { return 0; }
    if (c->kind == PLAN_SPIN && c->effort && c->have && c->T * est > GS_R(1.05) * c->best_cost * c->best_cost) { return 0; }
    return 1;
}

/* The bracket d->pend[d->ipend] of h_n: pass 0 counts roots inside the bound and records the
 * least estimated cost (a near-bound root is refined to count it exactly); pass >= 1 refines
 * those that can win. Spin plans have no pass 1 (their threshold does not use est_min): pass 0
 * also refines, at once, the roots pass 1 would have refined (a counted near-bound root goes on
 * from its count, count_only 2), in the same order with the same pruning, so the plan is the
 * same for half the scan's work (docs/derivations.md §17). */
static void scan_bracket(plan_ctx_t *c, const gs_plan_driver_t *d, gs_plan_job_t *j)
{
    const gs_plan_bracket_t *b = &d->pend[d->ipend];
    const gs_real_t lam = (b->hb == b->ha) ? GS_R(0.5) : b->ha / (b->ha - b->hb);
    gs_real_t est;
    const gs_real_t ratio = plan_estimate(c, lam, b->sa, b->sb, b->ua, b->ub, &est);
    if (d->pass == 0) {
        const int32_t win = (c->kind == PLAN_SPIN) ? scan_may_win(c, d, ratio, est) : 0;
        if (gs_fabs(ratio - GS_R(1.0)) < GS_R(0.02)) {
            job_refine(j, b, (win != 0) ? 2 : 1);
        } else if (ratio <= GS_R(1.0)) {
            c->roots += 1u;
            if (est < c->est_min) { c->est_min = est; }
            if (win != 0) { job_refine(j, b, 0); }
        } else if (win != 0) {
            job_refine(j, b, 0);   /* within the 5% slack: the refined root decides */
        } else {
            /* outside the rate bound (or NaN): not a root */
        }
        return;
    }
    if (scan_may_win(c, d, ratio, est) != 0) { job_refine(j, b, 0); }
}

/* floor(x) for |x| < 2^30 (callers validate the range in floating point first). */
static int32_t plan_floor_i(gs_real_t x)
{
    const int32_t t = (int32_t)x;
    return ((gs_real_t)t > x) ? (t - 1) : t;
}

/* The branch window [n, mhi] of the current grid point (docs/derivations.md §17): the only
 * branches where a test of scan_branches can fire. h_n = beta (n - n0) at the current point
 * (beta = 2 pi f, n0 = -(theta f - s) / beta), likewise beta1, n1 at the previous point and
 * beta2, n2 two points back. With beta beta1 > 0 a sign change needs n between n0 and n1; a
 * vertex needs |h_n(k-1)| < |h_n(k)|, so |n - n1| < r |n1 - n0| / (1 - r) with r =
 * |beta| / |beta1| <= 1 / 1.01 (and likewise with beta2: the smaller radius); when |f| has
 * its local least at k-1 (neither ratio holds) a vertex may fire on any branch. Margin: 4
 * branches, and |f| >= 1e-5 (1 + |s|) at every point used, so that the tests' rounding (~1e-7
 * of |theta + 2 pi n| |f| + |s|) stays far below the |h| (and |h| differences) of 4 branches.
 * Everything else: every branch. At the first point no test fires (no previous point). */
static void scan_window(gs_plan_driver_t *d)
{
    const gs_real_t fl = GS_R(1.0e-5);
    gs_real_t lo = (gs_real_t)d->nlo, hi = (gs_real_t)d->nhi;
    d->n = d->nlo;
    d->mhi = d->nhi;
    if (d->k == 0u) { d->mhi = d->nlo - 1; return; }
    if (d->f * d->fp > GS_R(0.0) && gs_fabs(d->f) >= fl * (GS_R(1.0) + gs_fabs(d->s)) &&
        gs_fabs(d->fp) >= fl * (GS_R(1.0) + gs_fabs(d->sp))) {
        const gs_real_t n0 = (d->s / d->f - d->th) / GS_TWO_PI, n1 = (d->sp / d->fp - d->thp) / GS_TWO_PI;
        const gs_real_t b0 = gs_fabs(d->f), b1 = gs_fabs(d->fp);
        gs_real_t rv = GS_R(0.0);
        if (d->k > 1u) {
            const gs_real_t b2 = gs_fabs(d->fpp);
            rv = PLAN_BIG;
            if (b0 * GS_R(1.01) < b1) { rv = b0 * gs_fabs(n1 - n0) / (b1 - b0); }
            if (b2 * GS_R(1.01) < b1 && b2 >= fl * (GS_R(1.0) + gs_fabs(d->spp))) {
                const gs_real_t n2 = (d->spp / d->fpp - d->thpp) / GS_TWO_PI;
                rv = gs_min(rv, b2 * gs_fabs(n1 - n2) / (b1 - b2));
            }
        }
        lo = gs_max(lo, gs_min(gs_min(n0, n1), n1 - rv) - GS_R(4.0));
        hi = gs_min(hi, gs_max(gs_max(n0, n1), n1 + rv) + GS_R(4.0));
    }
    if (!(lo <= hi)) { d->mhi = d->nlo - 1; return; }   /* no branch can fire here */
    /* lo, hi within [nlo, nhi] (|n| <= GS_PLAN_BRANCH_MAX + 1): exact conversions, and
     * floor(lo) >= nlo, ceil(hi) <= nhi (integers; lo, hi are gs_max/gs_min with them) */
    d->n = plan_floor_i(lo);
    d->mhi = -plan_floor_i(-hi);
}

/* Branch tests at the current grid point over its window, GS_PLAN_BRANCH_CHUNK at a time; a
 * sign change or a vertex candidate ends the action (it is processed by the next one). The
 * window is empty at the first point (scan_window: mhi = nlo - 1), so here k >= 1. */
static uint32_t scan_branches(gs_plan_driver_t *d)
{
    int32_t i;
    for (i = 0; i < GS_PLAN_BRANCH_CHUNK && d->n <= d->mhi; ++i) {
        const int32_t n = d->n;
        const gs_real_t tn = GS_TWO_PI * (gs_real_t)n;
        const gs_real_t h = (d->th + tn) * d->f - d->s;
        d->n += 1;
        const gs_real_t hp = (d->thp + tn) * d->fp - d->sp;
        if ((hp < GS_R(0.0) && h >= GS_R(0.0)) || (hp > GS_R(0.0) && h <= GS_R(0.0))) {
            d->pend[0].n = n;
            d->pend[0].xa = d->chi - d->dchi; d->pend[0].ha = hp;
            d->pend[0].ua = gs_fabs(d->thp + tn); d->pend[0].sa = d->sp;
            d->pend[0].xb = d->chi; d->pend[0].hb = h;
            d->pend[0].ub = gs_fabs(d->th + tn); d->pend[0].sb = d->s;
            d->npend = 1u; d->ipend = 0u;
            d->step = D_BRACKET;
            return PLAN_U_BRANCHES;
        }
        if (d->k > 1u) {
            const gs_real_t hpp = (d->thpp + tn) * d->fpp - d->spp;
            /* |h| has a local minimum at the previous point with no sign change on either
             * side: the parabola's vertex may hide a pair of roots (tested next action) */
            if (((hpp > GS_R(0.0)) == (hp > GS_R(0.0))) && gs_fabs(hp) < gs_fabs(hpp) && gs_fabs(hp) < gs_fabs(h)) {
                const gs_real_t den = hpp - GS_R(2.0) * hp + h;
                if (den != GS_R(0.0)) {
                    const gs_real_t xv = (d->chi - d->dchi) + GS_R(0.5) * d->dchi * (hpp - h) / den;
                    if (xv > d->chi - GS_R(2.0) * d->dchi && xv < d->chi) {
                        d->pend[0].n = n;
                        d->pend[0].xa = d->chi - GS_R(2.0) * d->dchi; d->pend[0].ha = hpp;
                        d->pend[0].ua = gs_fabs(d->thpp + tn); d->pend[0].sa = d->spp;
                        d->pend[0].xb = xv; d->pend[0].hb = hp;
                        d->pend[1].n = n;
                        d->pend[1].xa = xv; d->pend[1].xb = d->chi; d->pend[1].hb = h;
                        d->pend[1].ub = gs_fabs(d->th + tn); d->pend[1].sb = d->s;
                        d->step = D_VERTEX;
                        return PLAN_U_BRANCHES;
                    }
                }
            }
        }
    }
    if (d->n > d->mhi) {
        gs_real_t tmp;
        d->thpp = d->thp; d->spp = d->sp; d->fpp = d->fp;
        d->thp = d->th; d->sp = d->s; d->fp = d->f;
        /* advance sin/cos of chi by one step */
        tmp = d->sc * d->dcc + d->cc * d->dsc;
        d->cc = d->cc * d->dcc - d->sc * d->dsc;
        d->sc = tmp;
        d->k += 1u;
        d->step = (d->k < d->npts) ? D_SCAN_POINT : D_SCAN_END;
    }
    return PLAN_U_BRANCHES;
}


/* Branch of visiting index i: 0, -1, 1, -2, 2, ... */
static int32_t plan_branch_of(int32_t i)
{
    return ((i % 2) == 0) ? (i / 2) : -((i + 1) / 2);
}

/* Lower bound of the family cost on branch n (and spin-rate index m, v free) from the ranges of
 * |u| (theta in [0, 2 pi]), u_x (|u_x| <= |u|) and chi: F2 >= T z^2 min(g2^2, g3^2) with
 * z >= |u|_min sqrt(1 - A^2) / T (docs/derivations.md §6); effort >= sqrt(T F2). PLAN_BIG when
 * no member of the branch can meet the rate bound. */
static gs_real_t family_lb(const plan_ctx_t *c, const gs_plan_driver_t *d, int32_t n, int32_t m)
{
    const gs_real_t tn = GS_TWO_PI * (gs_real_t)n;
    const gs_real_t umin = (n >= 0) ? tn : gs_max(-tn - GS_TWO_PI, GS_R(0.0));
    const gs_real_t umax = gs_fabs(tn) + GS_TWO_PI;
    const gs_real_t z = umin * d->zk / c->T;
    const gs_real_t ux = c->A * umax / c->T;   /* |u_x| <= A |u| / T */
    gs_real_t g2min = PLAN_BIG, f2, alo, ahi, uxlo = GS_R(0.0);
    uint32_t i;
    if (PLAN_VFREE(c) != 0) {
        /* alpha = (2 (gamma - chi) + 4 pi m) / T over chi in [-step, 2 pi + step] (the golden
         * section may leave [0, 2 pi) by a grid step); b0 = alpha + u_x */
        const gs_real_t fs = GS_TWO_PI / (gs_real_t)GS_PLAN_CONTINUUM_GRID;
        alo = (GS_R(2.0) * (c->gamma - GS_TWO_PI - fs) + GS_R(2.0) * GS_TWO_PI * (gs_real_t)m) / c->T;
        ahi = (GS_R(2.0) * (c->gamma + fs) + GS_R(2.0) * GS_TWO_PI * (gs_real_t)m) / c->T;
        {
            const gs_real_t b0min = plan_dist0(alo - ux, ahi + ux);
            if (b0min * b0min + z * z > c->w_max * c->w_max) { return PLAN_BIG; }
        }
    } else {
        /* alpha = v - u_x, and from the rate bound (T z)^2 = |u|^2 - (T u_x)^2 <= T^2 (w_max^2 - v^2):
         * |u_x| >= sqrt(umin^2 / T^2 - (w_max^2 - v^2)) */
        const gs_real_t r2 = umin * umin / (c->T * c->T) - (c->w_max * c->w_max - c->v * c->v);
        if (r2 > GS_R(0.0)) { uxlo = gs_sqrt(r2); }
        if (c->v * c->v + z * z > c->w_max * c->w_max || uxlo > ux) { return PLAN_BIG; }
        alo = c->v; ahi = c->v;
    }
    for (i = 0u; i < 2u; ++i) {
        /* i = 0: g2 = (J2 + J1 - J3) alpha + (J1 - J3) b0 (v free) or (J2 + J1 - J3) v - J2 u_x;
         * i = 1: g3 likewise with J2 and J3 exchanged */
        const gs_real_t gc = (i == 0u) ? d->gc2 : d->gc3;
        gs_real_t g;
        if (PLAN_VFREE(c) != 0) {
            const gs_real_t k = gs_fabs(c->J[0] - c->J[2u - i]) * ux;
            g = plan_dist0(gc * ((gc >= GS_R(0.0)) ? alo : ahi) - k, gc * ((gc >= GS_R(0.0)) ? ahi : alo) + k);   /* GCOVR_EXCL_BR_LINE COV-37 */
        } else {
            const gs_real_t Ji = c->J[1u + i];
            g = gs_min(plan_dist0(gc * c->v - Ji * ux, gc * c->v - Ji * uxlo),
                       plan_dist0(gc * c->v + Ji * uxlo, gc * c->v + Ji * ux));
        }
        g2min = gs_min(g2min, g * g);
    }
    /* F2 >= T z^2 min(g2^2, g3^2); effort >= sqrt(T F2) */
    f2 = c->T * z * z * g2min;
    return c->effort ? gs_sqrt(c->T * f2) : f2;
}

/* Largest relative cost decrease the golden refinement is allowed to find below a family
 * grid minimum: a branch whose grid minimum is above (1 + PLAN_FAM_SLACK) x best is not refined. */
#define PLAN_FAM_SLACK GS_R(0.1)

/* A family point's cost is known (d->pok, d->pcost): back to the step that asked for it. */
static void fam_point_return(const plan_ctx_t *c, gs_plan_driver_t *d, gs_plan_job_t *j)
{
    (void)c;   /* unused under GS_PLAN_FLIGHT */
    switch (d->ret) {
    case R_GRID: d->step = D_FAM_GRID; break;
    case R_GINIT1:
        d->f1 = d->pok ? d->pcost : PLAN_BIG;
        d->px = d->x2; d->ret = R_GINIT2; d->step = D_PT_RATES;
        break;
    case R_GINIT2:
    case R_GOLD_X2:
        d->f2 = d->pok ? d->pcost : PLAN_BIG;
        d->step = D_FAM_GOLD;
        break;
    case R_GOLD_X1:
        d->f1 = d->pok ? d->pcost : PLAN_BIG;
        d->step = D_FAM_GOLD;
        break;
    default:
        /* R_FINAL: offer the branch's best member (v free: polish it first) */
        d->step = D_FAM_NEXT;
        if (d->pok != 0) {
            if (PLAN_VFREE(c) != 0) { job_polish(j, d->pick_n, d->pa, d->pb0); }
            else { job_offer(j, d->pick_n, d->pa, d->pb0); }
        }
        break;
    }
}

/* One action of the driver. */
GS_NOINLINE static uint32_t driver_action(gs_planner_t *p)
{
    plan_ctx_t *c = &p->pb;
    gs_plan_driver_t *d = &p->drv;
    gs_plan_job_t *j = &p->job;
    const gs_real_t fstep = GS_TWO_PI / (gs_real_t)GS_PLAN_CONTINUUM_GRID;
    switch (d->step) {
    case D_START:
        c->gamma = gs_atan2(c->Q[1], c->Q[0]);
        c->Dmin = gs_sqrt(gs_max(GS_R(1.0) - c->A * c->A, GS_R(0.0)));
        c->est_min = PLAN_BIG;
        d->threshold = PLAN_BIG;
        d->pass = 0;
        d->npend = 0u;
        if (c->mode == GS_PLAN_MODE_FAMILY || c->mode == GS_PLAN_MODE_VFREE) {
            d->step = D_FAM_INIT;
        } else if (c->kind == PLAN_SPIN &&
                   gs_sqrt(c->Q[2] * c->Q[2] + c->Q[3] * c->Q[3]) <= PLAN_AXIAL_EXACT * GS_PLAN_ANGLE_TOL) {
            /* a spin plan to a rotation about body x: no roots of h_n (docs/derivations.md §17),
             * only the whole-turn family, each member within 2 |(Q2, Q3)| <= GS_PLAN_ANGLE_TOL / 10
             * of q_f before its polish */
            d->step = D_SPIN_AX_INIT;
            p->stage = (int32_t)GS_PLAN_STAGE_REFINE;
            return U1;
        } else {
            scan_setup(c, d);
            d->step = D_SCAN_INIT;
        }
        p->stage = (int32_t)GS_PLAN_STAGE_SCAN;
        return U1;
    case D_SCAN_INIT:
        if (d->npts == 0u) {
            /* phi does not depend on s (spherical inertia): chi is fixed, one root per branch */
            d->n = d->nlo;
            d->step = D_SPHERE;
            return U1;
        }
        gs_sincos(d->dchi, &d->dsc, &d->dcc);   /* sin/cos of chi itself: anchored at k = 0 */
        d->k = 0u;
        d->step = D_SCAN_POINT;
        return PLAN_U_SCALAR;
    case D_SCAN_POINT:
        d->chi = d->chi_lo + d->dchi * (gs_real_t)d->k;
        if (d->k % 64u == 0u) { gs_sincos(d->chi, &d->sc, &d->cc); }  /* re-anchor the recurrence */
        plan_base(c, d->chi, d->sc, d->cc, &d->th, &d->f, &d->s);
        c->evals += 1u;
        scan_window(d);
        d->step = D_SCAN_BRANCH;
        return PLAN_U_SCALAR;
    case D_SCAN_BRANCH: {
        return scan_branches(d);
    }
    case D_VERTEX: {
        /* evaluate h_n at the parabola's vertex: a sign change there splits two roots */
        gs_real_t thv, sv;
        const gs_real_t g = plan_h(c, d->pend[0].n, d->pend[0].xb, &thv, &sv);
        const gs_real_t hp = d->pend[0].hb;
        d->step = D_SCAN_BRANCH;
        if ((g > GS_R(0.0)) != (hp > GS_R(0.0)) && g != GS_R(0.0)) {
            const gs_real_t uv = gs_fabs(thv + GS_TWO_PI * (gs_real_t)d->pend[0].n);
            d->pend[0].hb = g; d->pend[0].ub = uv; d->pend[0].sb = sv;
            d->pend[1].ha = g; d->pend[1].ua = uv; d->pend[1].sa = sv;
            d->npend = 2u; d->ipend = 0u;
            d->step = D_BRACKET;
        }
        return PLAN_U_SCALAR;
    }
    case D_BRACKET: {
        scan_bracket(c, d, j);
        d->ipend += 1u;
        if (d->ipend >= d->npend) { d->npend = 0u; d->step = D_SCAN_BRANCH; }
        return PLAN_U_SCALAR;
    }
    case D_SCAN_END:
        if (d->pass == 0 && c->kind == PLAN_SPIN) {
            d->pass = 1;   /* spin plans refined their roots in pass 0 (scan_bracket) */
            d->m = -GS_PLAN_BRANCH_MAX - 1;
            d->step = D_AXIAL;
        } else if (d->pass == 0) {   /* natural plans (spin ones took the branch above) */
            if (PLAN_CONE_NONE(c) != 0) {
                d->threshold = GS_R(1.1) * c->est_min + GS_R(1.0e-30);
            }
            d->pass = 1;
            d->step = D_SCAN_POINT;
        } else {
            d->m = -GS_PLAN_BRANCH_MAX - 1;
            d->step = D_AXIAL;
        }
        d->k = 0u;
        p->stage = (int32_t)GS_PLAN_STAGE_REFINE;
        return PLAN_U_SCALAR;
    case D_AXIAL:
        /* near-axial targets: the smooth equation is steep there, so also try the axial roots
         * s = (2 gamma + 2 pi m - T b0) / (1 + b1), |m| <= min(mmax, GS_PLAN_BRANCH_MAX) */
        if (d->m < -GS_PLAN_BRANCH_MAX) {
            const gs_real_t k1 = gs_fabs(GS_R(1.0) + c->b1);
            if (!(c->Dmin < PLAN_AXIAL_DMIN && k1 > GS_R(1.0e-6))) { d->mmax = -1; d->m = 0; return U1; }
            {
                const gs_real_t mm = c->s_max * k1 / GS_TWO_PI + GS_R(2.0);
                d->mmax = (mm < (gs_real_t)GS_PLAN_BRANCH_MAX) ? (int32_t)mm : GS_PLAN_BRANCH_MAX;
            }
            d->m = -d->mmax;
            return U1;
        }
        if (d->m > d->mmax) {
            if (d->pass == 1 && !c->have && d->threshold < PLAN_BIG) {
                /* the estimate misled (should not happen): refine everything */
                d->threshold = PLAN_BIG;
                d->pass = 2;
                d->step = D_SCAN_POINT;
                d->k = 0u;
                return U1;
            }
            /* spin plans to a target about body x: the closed-form family below */
            d->step = (c->kind == PLAN_SPIN && c->Dmin < PLAN_AXIAL_DMIN) ? D_SPIN_AX_INIT : D_FINISH;
            return U1;
        }
        {
            gs_real_t a[3];
            const gs_real_t s = (GS_R(2.0) * c->gamma + GS_TWO_PI * (gs_real_t)d->m - c->T * c->b0) / (GS_R(1.0) + c->b1);
            const int32_t m = d->m;
            d->m += 1;
            if (gs_fabs(s) <= c->s_max) {
                a[0] = s / c->T; a[1] = GS_R(0.0); a[2] = GS_R(0.0);
                job_polish(j, m, a, c->b0);
            }
        }
        return U1;
    case D_SPIN_AX_INIT: {
        /* Spin plans to a rotation about body x (A = 1, docs/derivations.md §17): h_n is piecewise
         * constant there (its sign changes are the jumps at sin chi = 0, no roots), and the exact
         * plans are the whole turns |T a| = 2 pi k, exp(T a) = (-1)^k, with
         * T (v - a_x) = 2 gamma + 2 pi m and a transverse rate zeta = sqrt((2 pi k / T)^2 - a_x^2)
         * of free direction beta. m over |a_x| <= psi_max, k over 0 < zeta <= sqrt(w_max^2 - v^2)
         * (the rate bound); |m| <= (rot_max + 2 pi) / 2 pi < GS_PLAN_BRANCH_MAX + 2, validated by
         * plan_check_size (T |v| <= T w_max <= rot_max, T psi_max = s_max <= rot_max). */
        const gs_real_t z2 = c->w_max * c->w_max - c->v * c->v;
        d->zk = gs_sqrt(gs_max(z2, GS_R(0.0)));
        d->m = plan_floor_i((c->T * (c->v - c->psi_max) - GS_R(2.0) * c->gamma) / GS_TWO_PI) + 1;
        d->mmax = plan_floor_i((c->T * (c->v + c->psi_max) - GS_R(2.0) * c->gamma) / GS_TWO_PI);
        d->n = 0; d->idx = 0;
        d->step = D_SPIN_AX;   /* zk = 0 (v^2 = w_max^2 after rounding): no member, k range empty */
        {
            /* and the pure spin a = 0 (k = 0), a plan when T v = 2 gamma mod 2 pi: polished and
             * offered like the members, dropped at the offer when it misses */
            const gs_real_t a0[3] = {GS_R(0.0), GS_R(0.0), GS_R(0.0)};
            job_polish(j, 0, a0, c->v);
        }
        return U1;
    }
    case D_SPIN_AX: {
        /* one member (m, k, beta) a call; beta in {0, pi/4, pi/2, 3 pi/4} (the costs have period
         * pi in beta; J2 = J3: beta does not matter, 0 only) */
        const gs_real_t ax = c->v - (GS_R(2.0) * c->gamma + GS_TWO_PI * (gs_real_t)d->m) / c->T;
        const int32_t nbeta = (c->J[1] == c->J[2]) ? 1 : 4;
        if (d->m > d->mmax) { d->step = D_FINISH; return U1; }
        if (d->n == 0) {
            /* k from the first whole turn above |T a_x| to the rate bound; <= rot_max / 2 pi */
            d->n = plan_floor_i(c->T * gs_fabs(ax) / GS_TWO_PI) + 1;
            d->nhi = plan_floor_i(c->T * gs_sqrt(ax * ax + d->zk * d->zk) / GS_TWO_PI);
            return U1;
        }
        if (d->n > d->nhi) { d->m += 1; d->n = 0; return U1; }
        {
            static const gs_real_t sb[4] = {GS_R(0.0), GS_R(0.70710678118654752), GS_R(1.0), GS_R(0.70710678118654752)};
            static const gs_real_t cb[4] = {GS_R(1.0), GS_R(0.70710678118654752), GS_R(0.0), -GS_R(0.70710678118654752)};
            const gs_real_t ut = GS_TWO_PI * (gs_real_t)d->n / c->T;
            const gs_real_t z = gs_sqrt(gs_max(ut * ut - ax * ax, GS_R(0.0)));
            gs_real_t a[3];
            a[0] = ax; a[1] = z * sb[d->idx]; a[2] = z * cb[d->idx];
            if (d->idx == 0) { c->roots += 1u; }
            job_polish(j, d->n, a, c->v);
            d->idx += 1;
            if (d->idx >= nbeta) { d->idx = 0; d->n += 1; }
        }
        return PLAN_U_SCALAR;
    }
    case D_SPHERE:
        if (d->n > d->nhi) {
            if (d->pass == 0) { d->pass = 1; d->n = d->nlo; p->stage = (int32_t)GS_PLAN_STAGE_REFINE; return U1; }
            d->step = D_FINISH;
            return U1;
        }
        if (d->pass == 0) {
            c->roots += 1u;
        } else {
            j->x = d->chi_lo;
            j->n = d->n;
            j->count_only = 0;
            j->step = J_RATES;
        }
        d->n += 1;
        return U1;

    /* ---- continuum families (axis target, or v free) ---- */
    case D_FAM_INIT: {
        const gs_real_t nbr = c->rot_max / GS_TWO_PI;
        uint32_t i;
        /* validated in floating point by plan_check_size */
        d->nhi = (int32_t)nbr;
        d->nlo = -d->nhi - 1;
        d->mhi = 0;
        if (PLAN_VFREE(c) != 0) {
            const gs_real_t mh = (c->T * c->w_max + GS_R(4.0) * GS_PI + c->rot_max) / (GS_R(2.0) * GS_TWO_PI);
            d->mhi = (int32_t)mh + 1;
        }
        d->mlo = -d->mhi;
        for (i = 0u; i < 33u; ++i) { d->done_bits[i] = 0u; }
        d->zk = gs_sqrt(gs_max(GS_R(1.0) - c->A * c->A, GS_R(0.0)));
        d->gc2 = c->J[1] + c->J[0] - c->J[2];
        d->gc3 = c->J[2] + c->J[0] - c->J[1];
        d->idx = 0; d->m = 0;
        d->pick_idx = -1;
        d->pick_lb = PLAN_BIG;
        p->stage = (int32_t)GS_PLAN_STAGE_FAMILY;
        d->step = D_FAM_PICK;
        return U1;
    }
    case D_FAM_PICK: {
        /* the next (n, m) to search, branches in the order n = 0, -1, 1, -2, 2, ... (|u| growing):
         * axis target, the unvisited branch of least cost lower bound (GS_PLAN_BRANCH_CHUNK bounds
         * per action), stopping when none can beat the best; v free, the next pair (m in the
         * same order) whose bound can beat the best so far */
        const int32_t nb = d->nhi - d->nlo + 1;
        int32_t i;
        if (PLAN_VFREE(c) != 0) {
            const int32_t mb = 2 * d->mhi + 1;
            for (i = 0; i < GS_PLAN_FAMILY_CHUNK; ++i) {
                const int32_t n = plan_branch_of(d->idx), m = plan_branch_of(d->m);
                gs_real_t lb;
                if (d->idx >= nb) { d->step = D_FINISH; return PLAN_U_BRANCHES; }
                lb = family_lb(c, d, n, m);
                d->m += 1;
                if (d->m >= mb) { d->m = 0; d->idx += 1; }
                if (lb < PLAN_BIG && (!c->have || lb < c->best_cost - plan_tol(c))) {
                    d->pick_n = n; d->pick_m = m;
                    d->gk = 0u; d->found = 0;
                    d->step = D_FAM_GRID;
                    return PLAN_U_BRANCHES;
                }
            }
            return PLAN_U_BRANCHES;
        }
        for (i = 0; i < GS_PLAN_FAMILY_CHUNK && d->idx < nb; ++i) {   /* GCOVR_EXCL_BR_LINE COV-50 */
            const uint32_t bit = (uint32_t)d->idx;
            if ((d->done_bits[bit >> 5u] & (1u << (bit & 31u))) == 0u) {
                const gs_real_t lb = family_lb(c, d, plan_branch_of(d->idx), 0);
                if (lb < d->pick_lb) { d->pick_lb = lb; d->pick_idx = d->idx; }
            }
            d->idx += 1;
        }
        if (d->idx >= nb) {
            /* pick_idx >= 0 only with pick_lb < PLAN_BIG (set by lb < pick_lb, from PLAN_BIG) */
            if (d->pick_idx < 0 || (c->have && !(d->pick_lb < c->best_cost - plan_tol(c)))) {
                d->step = D_FINISH;   /* no unvisited branch can beat the best */
            } else {
                const uint32_t bit = (uint32_t)d->pick_idx;
                d->done_bits[bit >> 5u] |= (1u << (bit & 31u));
                d->pick_n = plan_branch_of(d->pick_idx);
                d->pick_m = 0;
                d->gk = 0u; d->found = 0;
                d->step = D_FAM_GRID;
            }
        }
        return PLAN_U_BRANCHES;
    }
    case D_FAM_GRID:
        if (d->gk > 0u && d->pok && (!d->found || d->pcost < d->fbest)) {
            d->fbest = d->pcost; d->chib = d->px; d->found = 1;
        }
        if (d->gk >= GS_PLAN_CONTINUUM_GRID) {
            d->step = D_FAM_NEXT;
            if (d->found != 0) {
                c->roots += 1u;
                if (!c->have || d->fbest < (GS_R(1.0) + PLAN_FAM_SLACK) * c->best_cost + plan_tol(c)) { d->step = D_FAM_GOLD_INIT; }
            }
            return U1;
        }
        d->px = fstep * (gs_real_t)d->gk;
        d->gk += 1u;
        d->ret = R_GRID;
        d->step = D_PT_RATES;
        return U1;
    case D_FAM_GOLD_INIT:
        d->lo = d->chib - fstep; d->hi = d->chib + fstep;
        d->x1 = d->lo + PLAN_GOLDEN * (d->hi - d->lo); d->x2 = d->hi - PLAN_GOLDEN * (d->hi - d->lo);
        d->git = 0u;
        d->px = d->x1; d->ret = R_GINIT1; d->step = D_PT_RATES;
        return U1;
    case D_FAM_GOLD:
        /* golden section on [chib - step, chib + step]; out-of-bound points rank last */
        if (d->git >= GS_PLAN_FAMILY_GOLDEN_MAX || d->hi - d->lo <= GS_R(8.0) * PLAN_EPS * (GS_R(1.0) + gs_fabs(d->lo))) {
            const gs_real_t xb = (d->f1 < d->f2) ? d->x1 : d->x2;
            d->px = (gs_min(d->f1, d->f2) < d->fbest) ? xb : d->chib;
            d->ret = R_FINAL; d->step = D_PT_RATES;
            return U1;
        }
        c->iters += 1u;
        d->git += 1u;
        if (d->f1 < d->f2) {
            d->hi = d->x2; d->x2 = d->x1; d->f2 = d->f1; d->x1 = d->lo + PLAN_GOLDEN * (d->hi - d->lo);
            d->px = d->x1; d->ret = R_GOLD_X1;
        } else {
            d->lo = d->x1; d->x1 = d->x2; d->f1 = d->f2; d->x2 = d->hi - PLAN_GOLDEN * (d->hi - d->lo);
            d->px = d->x2; d->ret = R_GOLD_X2;
        }
        d->step = D_PT_RATES;
        return U1;
    case D_FAM_NEXT:
        if (!PLAN_VFREE(c)) { d->idx = 0; d->pick_idx = -1; d->pick_lb = PLAN_BIG; }
        d->step = D_FAM_PICK;
        return U1;
    case D_PT_RATES:
        /* a family point, part 1: the rates at chi = px on branch pick_n */
        plan_rates(c, d->pick_n, d->px, d->pa);
        c->evals += 1u;
        /* v free: phi = T v - s = 2 (gamma - chi) + 4 pi m, with s = T a_x */
        d->pb0 = PLAN_VFREE(c) ? (GS_R(2.0) * (c->gamma - d->px) + GS_R(2.0) * GS_TWO_PI * (gs_real_t)d->pick_m) / c->T + d->pa[0] : c->v;
        d->step = D_PT_COST;
        return PLAN_U_SCALAR;
    case D_PT_COST:
        /* part 2: the bound and F2's arguments (the family steps are entered only in the spin
         * modes FAMILY and VFREE: the cost is F2), F2 in part 3, least effort the effort measure
         * in part 4, then back to the caller */
        if (plan_bound_ok(c, d->pa, d->pb0) != 0 && plan_flyable(c, d->pa, d->pb0) != 0) {
            plan_f2_args(c, d->pa);
            d->step = D_PT_F2;
            return PLAN_U_SCALAR;
        }
        d->pok = 0;
        fam_point_return(c, d, j);
        return PLAN_U_COST;
    case D_PT_F2:
        d->pcost = plan_f2_eval(c, d->pa, d->pb0);
        d->pok = gs_isfinite(d->pcost);
        if (d->pok != 0 && c->effort) {
            d->step = D_PT_EFFORT;
        } else {
            fam_point_return(c, d, j);
        }
        return PLAN_U_COST - PLAN_U_SCALAR;
    case D_PT_EFFORT:
        /* part 3 (least effort): the effort measure from F2, then back to the caller */
        d->pcost = plan_effort(c, d->pa, d->pb0, d->pcost);
        d->pok = gs_isfinite(d->pcost);
        fam_point_return(c, d, j);
        return PLAN_U_COST;

    /* ---- final check ---- */
    case D_FINISH:
        p->stage = (int32_t)GS_PLAN_STAGE_CHECK;
        if (!c->have) {
            p->status = (int32_t)((c->roots > 0u) ? GS_ERR_NO_FEASIBLE_PLAN : GS_ERR_RATE_LIMIT);
            return U1;
        }
        plan_report_rates(c, d, j);   /* the outputs as they will be reported */
        d->step = D_CHECK;
        return U1;
    case D_CHECK:
        /* the forward model of the reported plan, set up (the job is idle: its motion is free) */
        if (plan_report_motion(c, j, &j->mot) != GS_OK) { p->status = (int32_t)GS_ERR_NO_CONVERGENCE; }
        else { d->step = D_CHECK_EVAL; }
        return PLAN_U_SCALAR;
    case D_CHECK_EVAL: {
        /* ... re-evaluated at T: the miss must meet GS_PLAN_ANGLE_TOL */
        const gs_status_t st = plan_check_forward(p);
        if (st != GS_OK) { p->status = (int32_t)st; } else { d->step = D_CHECK_MISS; }   /* GCOVR_EXCL_BR_LINE COV-35 */
        return PLAN_U_SCALAR;
    }
    case D_CHECK_MISS: {
        /* ... and its miss (with D_CHECK_EVAL the forward model's GS_PLAN_UNITS_FORWARD - 1) */
        const gs_status_t st = plan_check_miss(p);
        if (st != GS_OK) { p->status = (int32_t)st; } else { d->step = D_CHECK_COST; }
        return GS_PLAN_UNITS_FORWARD - 1u - PLAN_U_SCALAR;
    }
    case D_CHECK_COST:
        /* the rate bound, re-checked on the reported rates (scaled: exact at any scale); the
         * best rates themselves met plan_bound_ok when accepted (plan_accept runs only from
         * offer_decide and the cone check after J_OFFER's plan_cost / plan_bound_ok held for the
         * same j->a, j->b0; c's bounds do not change after begin) */
        if (!plan_report_bound_ok(c, d)) { p->status = (int32_t)GS_ERR_NO_CONVERGENCE; }
        else { d->step = D_CHECK_F2; }
        return PLAN_U_SCALAR;
    case D_CHECK_F2:
        /* spin plans: F2's arguments here, F2 next action (D_CHECK_F2_EVAL) */
        if (c->kind == PLAN_SPIN) {
            plan_f2_args(c, c->best_a);
            d->step = D_CHECK_F2_EVAL;
            return PLAN_U_SCALAR;
        }
        d->pcost = GS_R(0.0);
        d->step = D_CHECK_OUT;
        return PLAN_U_COST;
    case D_CHECK_F2_EVAL:
        d->pcost = plan_f2_eval(c, c->best_a, c->best_b0);
        d->step = D_CHECK_OUT;
        return PLAN_U_COST - PLAN_U_SCALAR;
    default: /* D_CHECK_OUT: outputs, all finite and in range, or no plan */
        p->status = (int32_t)plan_check_outputs(p);
        return PLAN_U_COST;
    }
}
/* ---- set-up and validation ---------------------------------------------------- */

/* v / |v|, scaled by its largest component first (plan.h): no square overflows (1e222 in
 * double, 2^127 in float) or underflows (2^-121 in float); GS_ERR_ZERO_NORM only for v = 0. */
static gs_status_t plan_unit3(const gs_real_t v[3], gs_real_t o[3])
{
    gs_real_t m, w[3], n;
    if (!gs_all_finite(v, 3u)) { return GS_ERR_NONFINITE; }
    m = gs_max(gs_fabs(v[0]), gs_max(gs_fabs(v[1]), gs_fabs(v[2])));
    if (!(m > GS_R(0.0))) { return GS_ERR_ZERO_NORM; }
    w[0] = v[0] / m; w[1] = v[1] / m; w[2] = v[2] / m;   /* largest |component| exactly 1 */
    n = gsv_norm(w);                                     /* in [1, sqrt 3] */
    o[0] = w[0] / n; o[1] = w[1] / n; o[2] = w[2] / n;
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
    if (!(w_max >= GS_PLAN_W_MAX_MIN) || w_max > GS_RATE_MAX) { return GS_ERR_RANGE; }
    c->cone.kind = cone->kind;
#ifdef GS_PLAN_FLIGHT
    if (cone->kind != GS_CONE_NONE) { return GS_ERR_CONFIG; }
#endif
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
    /* gamma and Dmin: the first resume action (D_START), not begin (its atan2 is ~1,500
     * instructions of soft float on Cortex-M3, and begin runs inside one flight step) */
    c->have = 0;
    c->roots = 0u; c->iters = 0u; c->evals = 0u;
    return GS_OK;
}

/* Size checks of the searches, in floating point before any conversion to an integer (NaN
 * and Inf fail every compare): the branch count 2 floor(rot_max / 2 pi) + 2 of the scans and
 * families, the grid of the h_n scan, and the spin-rate indices of the v-free family. */
static gs_status_t plan_check_size(const plan_ctx_t *c)
{
    const gs_real_t nb = c->rot_max / GS_TWO_PI;
    const int32_t nmax = (c->mode == GS_PLAN_MODE_FAMILY) ? GS_PLAN_FAMILY_BRANCH_MAX : GS_PLAN_BRANCH_MAX;
    if (!(nb < (gs_real_t)nmax)) { return GS_ERR_RANGE; }
    if (c->mode == GS_PLAN_MODE_NATURAL || c->mode == GS_PLAN_MODE_SPIN) {
        const gs_real_t span = gs_fabs(c->b1) * c->s_max;
        if (!(span <= GS_TWO_PI * ((gs_real_t)GS_PLAN_GRID_MAX - GS_R(8.0)) / (gs_real_t)GS_PLAN_GRID_PER_TURN)) {
            return GS_ERR_RANGE;
        }
    }
    if (c->mode == GS_PLAN_MODE_VFREE) {
        const gs_real_t m = (c->T * c->w_max + GS_R(4.0) * GS_PI + c->rot_max) / (GS_R(2.0) * GS_TWO_PI);
        if (!(m < ((gs_real_t)PLAN_VFREE_M_MAX - GS_R(1.0)))) { return GS_ERR_RANGE; }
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
    p->job.step = J_IDLE;
    p->drv.step = D_START;
    p->drv.npend = 0u;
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
    c->ctol = GS_R(0.0);
    st = plan_check_size(c);
    if (st != GS_OK) { return st; }
    p->work_cap = GS_PLAN_CAP_NATURAL;
    p->stage = (int32_t)GS_PLAN_STAGE_SETUP;
    p->status = (int32_t)GS_PENDING;
    p->magic = PLANNER_MAGIC;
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
#ifdef GS_PLAN_FLIGHT
    if (req->v_free != 0) { return GS_ERR_CONFIG; }
#endif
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
    {
        /* absolute part of the cost tie tolerance: 1e-10 of the scale T (J w_max^2)^2 of F2
         * (effort: 1e-5 of T J w_max^2); plan_tol adds 1e-6 of the best cost */
        const gs_real_t jw = gs_max(c->J[0], gs_max(c->J[1], c->J[2])) * c->w_max * c->w_max;
        c->ctol = c->effort ? GS_R(1.0e-5) * c->T * jw : GS_R(1.0e-10) * c->T * jw * jw;
    }
    c->mode = PLAN_VFREE(c) ? GS_PLAN_MODE_VFREE : (c->axis_target ? GS_PLAN_MODE_FAMILY : GS_PLAN_MODE_SPIN);
    st = plan_check_size(c);
    if (st != GS_OK) { return st; }
    p->work_cap = (c->mode == GS_PLAN_MODE_VFREE) ? GS_PLAN_CAP_VFREE
                : (c->mode == GS_PLAN_MODE_FAMILY) ? GS_PLAN_CAP_FAMILY : GS_PLAN_CAP_SPIN;
    p->stage = (int32_t)GS_PLAN_STAGE_SETUP;
    p->status = (int32_t)GS_PENDING;
    p->magic = PLANNER_MAGIC;
    return GS_OK;
}

gs_status_t gs_planner_resume(gs_planner_t *p, uint32_t budget)
{
    uint32_t spent = 0u;
    if (p == 0) { return GS_ERR_NULL; }
    if (p->magic != PLANNER_MAGIC) { return GS_ERR_NOT_INIT; }
    if (p->status != (int32_t)GS_PENDING) { return (gs_status_t)p->status; }
    if (budget == 0u) { return GS_ERR_RANGE; }
    /* spent <= work_used <= work_cap: no overflow whatever the budget */
    while (spent < budget && p->status == (int32_t)GS_PENDING) {
        uint32_t u;
        if (p->work_used + GS_PLAN_STEP_UNITS_MAX > p->work_cap) {
            p->status = (int32_t)GS_ERR_WORK_CAP;
            break;
        }
        u = (p->job.step != J_IDLE) ? job_action(&p->pb, &p->job) : driver_action(p);
        spent += u;
        p->work_used += u;
    }
    if (p->status != (int32_t)GS_PENDING) { p->stage = (int32_t)GS_PLAN_STAGE_DONE; }
    return (gs_status_t)p->status;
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

/* GS_OK when p finished with GS_OK as a plan of this kind, else the status to return. */
static gs_status_t planner_result_status(const gs_planner_t *p, const void *out, int32_t kind)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->magic != PLANNER_MAGIC) { return GS_ERR_NOT_INIT; }
    if (p->pb.kind != kind) { return GS_ERR_CONFIG; }
    return (gs_status_t)p->status;
}

gs_status_t gs_planner_result_natural(const gs_planner_t *p, gs_plan_natural_out_t *out)
{
    const gs_status_t st = planner_result_status(p, out, PLAN_NATURAL);
    if (st == GS_OK) { *out = p->nat_out; }
    return st;
}

gs_status_t gs_planner_result_spin(const gs_planner_t *p, gs_plan_spin_out_t *out)
{
    const gs_status_t st = planner_result_status(p, out, PLAN_SPIN);
    if (st == GS_OK) { *out = p->spin_out; }
    return st;
}

/* One-shot wrappers: begin + resume + result, with the planner on the caller's stack. One
 * resume of this budget ends every plan (never GS_PENDING): it returns only when the plan is
 * done or spent >= budget, and spent <= work_used <= work_cap <= GS_PLAN_CAP_NATURAL (the
 * largest mode cap, GS_PLAN_CAP_SPIN = GS_PLAN_CAP_NATURAL) < budget. */
#define PLAN_ONE_SHOT_BUDGET (GS_PLAN_CAP_NATURAL + GS_PLAN_STEP_UNITS_MAX)
#if GS_PLAN_CAP_SPIN > GS_PLAN_CAP_NATURAL || GS_PLAN_CAP_FAMILY > GS_PLAN_CAP_NATURAL || GS_PLAN_CAP_VFREE > GS_PLAN_CAP_NATURAL
#error "PLAN_ONE_SHOT_BUDGET needs GS_PLAN_CAP_NATURAL to be the largest mode cap"
#endif

gs_status_t gs_plan_natural(const gs_plan_natural_req_t *req, gs_plan_natural_out_t *out)
{
    gs_planner_t pl;
    gs_status_t st;
    if (req == 0 || out == 0) { return GS_ERR_NULL; }
    st = gs_planner_begin_natural(&pl, req);
    if (st == GS_OK) { st = gs_planner_resume(&pl, PLAN_ONE_SHOT_BUDGET); }
    return (st == GS_OK) ? gs_planner_result_natural(&pl, out) : st;
}

gs_status_t gs_plan_spin(const gs_plan_spin_req_t *req, gs_plan_spin_out_t *out)
{
    gs_planner_t pl;
    gs_status_t st;
    if (req == 0 || out == 0) { return GS_ERR_NULL; }
    st = gs_planner_begin_spin(&pl, req);
    if (st == GS_OK) { st = gs_planner_resume(&pl, PLAN_ONE_SHOT_BUDGET); }
    return (st == GS_OK) ? gs_planner_result_spin(&pl, out) : st;
}
