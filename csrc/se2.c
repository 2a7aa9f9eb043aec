/* SE(2) wheeled robot (se2.h): thesis-family closed forms on m' = 1 - m, the resumable
 * planner (one-variable root per winding branch, circle obstacles, two-segment fallback),
 * the reachable-set ratio and the unit-speed elastica. docs/derivations.md §10. */
#include "geoslew/se2.h"
#include "geoslew/gsmath.h"

#ifdef GS_REAL_DOUBLE
#define SE2_PI_HI 3.141592653589793116
#define SE2_PI_LO 1.224646799147353207e-16
#define SE2_EPS 2.220446049250313e-16
#define SE2_BIG 1.0e30
#else
#define SE2_PI_HI 3.14159274101257f
#define SE2_PI_LO (-8.742278e-8f)
#define SE2_EPS 1.1920929e-7f
#define SE2_BIG 1.0e30f
#endif
#define SE2_HALF_PI (GS_R(0.5) * GS_PI)
/* fixed-c search: two converged costates with H this close (relative) are one solution */
#ifdef GS_REAL_DOUBLE
#define SE2_DUP_REL 1.0e-7
#else
#define SE2_DUP_REL 1.0e-4f
#endif
#define SE2_NB ((GS_SE2_BRANCH_MAX + 1) + (2 * GS_SE2_BRANCH_MAX + 2))
#define SE2_LMAX GS_R(1.0e6)
#define SE2_UNIT_TMAX GS_R(1.0e3)

/* ------------------------------------------------------------------ elliptic helpers */
typedef struct {
    gs_real_t mp, m, K, D0;   /* m', m, K(m'), RD(0, m', 1) */
} fe_ctx_t;

/* m given separately (m = 1 - mp computed without cancellation by the caller). */
static gs_status_t fe_init_m(fe_ctx_t *f, gs_real_t mp, gs_real_t m)
{
    gs_status_t st;
    /* m' <= 1 and m in [0, 1] from every caller (exp(-z), z > 0; quotients of the checked
     * H, M; sol_ok's m'; the unit-speed 1 - k^2 and (k^2 - 1)/k^2 with m = k^2, 1/k^2);
     * gs_ell_kc rejects an m' above 1 itself */
    if (!(mp >= GS_SE2_MP_MIN)) { return GS_ERR_RANGE; }
    f->mp = mp;
    f->m = m;
    st = gs_ell_kc(mp, &f->K);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
    return gs_ell_rd(GS_R(0.0), mp, GS_R(1.0), &f->D0);
}

/* F and D = F - E of the amplitude n pi + r, |r| <= pi/2 (Carlson). */
static gs_status_t fe_eval(const fe_ctx_t *f, int32_t n, gs_real_t r, gs_real_t *F, gs_real_t *D)
{
    gs_real_t s, c, x, y, rf, rd;
    gs_status_t st;
    gs_sincos(r, &s, &c);
    x = c * c;
    y = x + f->mp * s * s;
    st = gs_ell_rf(x, y, GS_R(1.0), &rf);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
    st = gs_ell_rd(x, y, GS_R(1.0), &rd);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
    *F = GS_R(2.0) * (gs_real_t)n * f->K + s * rf;
    *D = (f->m / GS_R(3.0)) * (GS_R(2.0) * (gs_real_t)n * f->D0 + s * s * s * rd);
    return GS_OK;
}

/* (int32_t)q for a q the callers' range checks bound far inside the int32 range; a q outside
 * +-2^30 (or NaN, which no validated input gives) saturates there, so the conversion is
 * never undefined behaviour whatever the input. */
static int32_t se2_trunc(gs_real_t q)
{
    const gs_real_t lim = GS_R(1073741824.0);
    if (!(q < lim)) { return (q > GS_R(0.0)) ? (int32_t)1073741824 : (int32_t)-1073741824; } /* GCOVR_EXCL_BR_LINE COV-12 */
    if (!(q > -lim)) { return (int32_t)-1073741824; } /* GCOVR_EXCL_BR_LINE COV-12 */
    return (int32_t)q;
}

/* phi = n pi + r with |r| <= pi/2 (|phi| bounded by the callers' range checks). */
static void split_pi(gs_real_t phi, int32_t *n, gs_real_t *r)
{
    gs_real_t q = phi / GS_PI + GS_R(0.5);
    int32_t k = se2_trunc(q);
    if ((gs_real_t)k > q) { k -= 1; }
    *n = k;
    *r = (phi - (gs_real_t)k * SE2_PI_HI) - (gs_real_t)k * SE2_PI_LO;
}

static gs_real_t wrap_pi(gs_real_t a_in)
{
    /* a to (-pi, pi]: k = floor(a / 2 pi + 1/2) whole turns off, 2 pi as hi + lo (exact for an
     * a already there: no rounding of a + 2 pi, which in float moved a negative heading by up
     * to 2.4e-7 rad, a cost error of up to 1e-4 on ill-conditioned targets), then one turn
     * for the rounding of the quotient. Up to 2^30 turns (a request's heading
     * may be 1e3 rad, a fixed-c extremal's end heading more). */
    gs_real_t q = a_in / GS_TWO_PI + GS_R(0.5);
    gs_real_t a;
    int32_t k = se2_trunc(q);
    if ((gs_real_t)k > q) { k -= 1; }
    a = (a_in - (gs_real_t)k * GS_R(2.0) * SE2_PI_HI) - (gs_real_t)k * GS_R(2.0) * SE2_PI_LO;
    if (!(a > -GS_PI)) { a = (a + GS_R(2.0) * SE2_PI_HI) + GS_R(2.0) * SE2_PI_LO; }
    if (a > GS_PI) { a = (a - GS_R(2.0) * SE2_PI_HI) - GS_R(2.0) * SE2_PI_LO; }
    return a;
}

/* 1 - e^-z for z >= 0 without cancellation. */
static gs_real_t em1(gs_real_t z)
{
    if (z < GS_R(1.0e-2)) {
        return z * (GS_R(1.0) - z * (GS_R(0.5) - z * (GS_R(1.0) / GS_R(6.0) - z * GS_R(1.0) / GS_R(24.0))));
    }
    return GS_R(1.0) - gs_exp(-z);
}

static gs_real_t asin_r(gs_real_t x)
{
    gs_real_t c = GS_R(1.0) - x * x;
    return gs_atan2(x, gs_sqrt(c));   /* c >= 0: the caller clamps |x| <= 1 */
}

/* ------------------------------------------------------------------ motion */
/* m = 1 - mp is passed separately: where m is small, 1 - mp in floating point has lost its
 * relative precision (float: an absolute 6e-8), the callers have it from M/(2H) or 2H/M. */
static gs_status_t motion_setup(gs_se2_motion_t *t, int32_t regime, gs_real_t mp, gs_real_t m)
{
    gs_status_t st;
    t->regime = regime;
    if (mp == GS_R(0.0)) {
        /* separatrix: sn = tanh, cn = dn = sech; no period */
        st = gs_ell_jacobi_init(&t->jc, mp);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
        t->K = GS_R(0.0);
        t->m = GS_R(1.0);
        return gs_ell_rd(GS_R(0.0), GS_R(1.0), GS_R(1.0), &t->D0); /* unused (no winding) */
    } else {
        fe_ctx_t f;
        st = fe_init_m(&f, mp, m);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        st = gs_ell_jacobi_init(&t->jc, mp);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
        t->K = f.K;
        t->D0 = f.D0;
        t->m = f.m;
    }
    return GS_OK;
}

/* am(u) = j pi + a and (sn, cn, dn) of u. */
static gs_status_t motion_am(const gs_se2_motion_t *mo, gs_real_t u, int32_t *j, gs_real_t *a, gs_real_t scd[3])
{
    gs_real_t q, r;
    int32_t k = 0;
    gs_status_t st;
    r = u;
    if (mo->K > GS_R(0.0)) {
        q = u / (GS_R(2.0) * mo->K);
        if (!(gs_fabs(q) <= (gs_real_t)GS_ELL_JACOBI_J_MAX)) { return GS_ERR_RANGE; }
        q = q + (q >= GS_R(0.0) ? GS_R(0.5) : GS_R(-0.5));
        k = (int32_t)q;
        r = u - GS_R(2.0) * mo->K * (gs_real_t)k;
    } else if (!(gs_fabs(u) <= GS_R(40.0))) {
        return GS_ERR_RANGE;
    } else {
        /* no period (K = 0) and |u| <= 40: r = u */
    }
    st = gs_ell_jacobi_reduced(&mo->jc, r, scd);   /* float: for |u| ~ 1e6 the rounding of r may
                                                  * pass 1.0625 K: GS_ERR_RANGE */
    if (st != GS_OK) { return st; }
    *j = k;
    *a = gs_atan2(scd[0], scd[1]);   /* cn r >= 0 for |r| <= K */
    if ((k & 1) != 0) { scd[0] = -scd[0]; scd[1] = -scd[1]; }
    return GS_OK;
}

/* force-frame point and heading at amplitude (n, a) with sn, cn, dn */
static gs_status_t motion_point(const gs_se2_motion_t *mo, int32_t n, gs_real_t a, const gs_real_t scd[3],
                                gs_real_t P[2], gs_real_t *psi)
{
    fe_ctx_t f;
    gs_real_t F, D, sn = scd[0], cn = scd[1], dn = scd[2], smu, omc;
    gs_status_t st;
    f.mp = mo->jc.mc;
    f.m = mo->m;
    f.K = mo->K;
    f.D0 = mo->D0;
    st = fe_eval(&f, n, a, &F, &D);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    (void)F;
    if (mo->regime == GS_SE2_CIRCULATING) {
        P[0] = mo->scale * mo->m * sn * sn / (GS_R(1.0) + dn);
        P[1] = mo->scale * D;
        *psi = (gs_real_t)n * GS_PI + a;
    } else {
        smu = gs_sqrt(mo->m);
        omc = cn > GS_R(0.0) ? sn * sn / (GS_R(1.0) + cn) : GS_R(1.0) - cn;
        P[0] = mo->scale * smu * omc;
        P[1] = mo->scale * D;
        *psi = gs_atan2(smu * sn, dn);
    }
    return GS_OK;
}

static gs_status_t check_T(gs_real_t T)
{
    if (!gs_isfinite(T)) { return GS_ERR_NONFINITE; }
    if (!(T > GS_R(0.0)) || T > GS_SE2_T_MAX) { return GS_ERR_RANGE; }
    return GS_OK;
}

static void motion_frame_identity(gs_se2_motion_t *t)
{
    t->u0 = GS_R(0.0);
    t->dir = GS_R(1.0);
    t->psi_base = GS_R(0.0);
    t->cr = GS_R(1.0);
    t->sr_ = GS_R(0.0);
    t->P0[0] = GS_R(0.0);
    t->P0[1] = GS_R(0.0);
    t->fx = GS_R(1.0);
    t->fy = GS_R(1.0);
    t->fth = GS_R(1.0);
    t->end_exact = 0;
    t->end_n = 0;
    t->end_r = GS_R(0.0);
}

gs_status_t gs_se2_motion_init(gs_se2_motion_t *mo, gs_real_t H, gs_real_t M, gs_real_t c, gs_real_t T)
{
    gs_se2_motion_t t;
    gs_real_t mp, twoH;
    int32_t reg;
    gs_status_t st;
    if (mo == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(H) || !gs_isfinite(M) || !gs_isfinite(c)) { return GS_ERR_NONFINITE; }
    st = check_T(T);
    if (st != GS_OK) { return st; }
    if (!(H > GS_R(0.0)) || H > SE2_LMAX || !(M >= GS_R(0.0)) || M > SE2_LMAX) { return GS_ERR_RANGE; }
    if (!(c >= GS_SE2_C_MIN) || c > GS_SE2_C_MAX) { return GS_ERR_RANGE; }
    if (M == GS_R(0.0)) { return GS_ERR_RANGE; }  /* rotation in place: no force direction */
    memset(&t, 0, sizeof t);
    motion_frame_identity(&t);
    twoH = GS_R(2.0) * H;
    if (M <= twoH) {
        reg = GS_SE2_CIRCULATING;
        mp = (twoH - M) / twoH;
        t.rate = gs_sqrt(twoH / c);
        t.scale = gs_sqrt(c * twoH / M);
        t.vsc = gs_sqrt(M);
        t.wsc = t.rate;
    } else {
        reg = GS_SE2_OSCILLATING;
        mp = (M - twoH) / M;
        t.rate = gs_sqrt(M / c);
        t.scale = gs_sqrt(c);
        t.vsc = gs_sqrt(twoH);
        t.wsc = gs_sqrt(twoH / c);
    }
    /* 0 < m' < GS_SE2_MP_MIN: motion_setup's fe_init_m returns GS_ERR_RANGE */
    st = motion_setup(&t, reg, mp, reg == GS_SE2_CIRCULATING ? M / twoH : twoH / M);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    t.T = T;
    t.H = H; t.M = M; t.c = c;
    t.ready = 1;
    *mo = t;
    return GS_OK;
}

static gs_status_t sol_ok(const gs_se2_sol_t *s)
{
    if (s->family == 1) {
        if (!gs_all_finite(s->l0, 3u) || !gs_isfinite(s->c) || !gs_isfinite(s->H)) { return GS_ERR_NONFINITE; }
        if (!(s->c >= GS_SE2_C_MIN) || s->c > GS_SE2_C_MAX || !(s->H > GS_R(0.0))) { return GS_ERR_RANGE; }
        return GS_OK;
    }
    if (s->family != 0) { return GS_ERR_RANGE; }
    if (!gs_isfinite(s->mp) || !gs_isfinite(s->r) || !gs_isfinite(s->scale) || !gs_isfinite(s->H)
        || !gs_isfinite(s->M) || !gs_isfinite(s->c)) { return GS_ERR_NONFINITE; }
    if (s->regime != GS_SE2_CIRCULATING && s->regime != GS_SE2_OSCILLATING) { return GS_ERR_RANGE; }
    if (!(s->mp >= GS_SE2_MP_MIN) || s->mp > GS_R(1.0)) { return GS_ERR_RANGE; }
    if (s->nhalf < 0 || s->nhalf > 4 * GS_SE2_BRANCH_MAX + 4 || !(gs_fabs(s->r) <= GS_R(1.6))) { return GS_ERR_RANGE; }
    if (!(s->scale > GS_R(0.0)) || s->scale > SE2_LMAX) { return GS_ERR_RANGE; }
    if ((s->sv != 1 && s->sv != -1) || (s->sr != 1 && s->sr != -1)) { return GS_ERR_RANGE; }
    if (!(s->H > GS_R(0.0)) || s->H > SE2_LMAX * SE2_LMAX || !(s->M > GS_R(0.0)) || s->M > SE2_LMAX * SE2_LMAX
        || !(s->c > GS_R(0.0))) { return GS_ERR_RANGE; }
    return GS_OK;
}

gs_status_t gs_se2_motion_from_sol(gs_se2_motion_t *mo, const gs_se2_sol_t *sol, gs_real_t T)
{
    gs_se2_motion_t t;
    fe_ctx_t f;
    gs_real_t F, D, m;
    gs_status_t st;
    if (mo == 0 || sol == 0) { return GS_ERR_NULL; }
    st = sol_ok(sol);
    if (st != GS_OK) { return st; }
    st = check_T(T);
    if (st != GS_OK) { return st; }
    if (sol->family == 1) { return gs_se2_motion_init_costate(mo, sol->l0, sol->c, T); }
    memset(&t, 0, sizeof t);
    motion_frame_identity(&t);
    /* m from the solution's own M/(2H) (2H/M oscillating) when it agrees with 1 - mp: it
     * keeps its relative precision where m is small */
    m = (sol->regime == GS_SE2_CIRCULATING) ? sol->M / (GS_R(2.0) * sol->H) : (GS_R(2.0) * sol->H) / sol->M;
    if (!(gs_fabs(m - (GS_R(1.0) - sol->mp)) <= GS_R(1.0e-4)) || m > GS_R(1.0)) { m = GS_R(1.0) - sol->mp; }
    st = fe_init_m(&f, sol->mp, m);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    st = fe_eval(&f, sol->nhalf, sol->r, &F, &D);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    t.rate = F;
    t.scale = sol->scale;
    if (sol->regime == GS_SE2_CIRCULATING) {
        t.vsc = gs_sqrt(sol->M);
    } else {
        t.vsc = gs_sqrt(GS_R(2.0) * sol->H);
    }
    t.wsc = gs_sqrt(GS_R(2.0) * sol->H / sol->c);
    st = motion_setup(&t, sol->regime, sol->mp, m);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    t.end_exact = 1;
    t.end_n = sol->nhalf;
    t.end_r = sol->r;
    t.fx = (gs_real_t)sol->sv;
    t.fy = (gs_real_t)sol->sr;
    t.T = T;
    t.H = sol->H; t.M = sol->M; t.c = sol->c;
    t.ready = 1;
    *mo = t;
    return GS_OK;
}

gs_status_t gs_se2_motion_init_costate(gs_se2_motion_t *mo, const gs_real_t l0[3], gs_real_t c, gs_real_t T)
{
    gs_se2_motion_t t;
    gs_real_t l1, l2, l3, M, H, twoH, mp, psi0, sp, cp, scd[3], a, d0, smu, sphi, cphi, phi, F, D, P[2], psi;
    int32_t n, j, reg;
    fe_ctx_t f;
    gs_status_t st;
    if (mo == 0 || l0 == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(l0, 3u) || !gs_isfinite(c)) { return GS_ERR_NONFINITE; }
    st = check_T(T);
    if (st != GS_OK) { return st; }
    l1 = l0[0]; l2 = l0[1]; l3 = l0[2];
    if (gs_fabs(l1) > SE2_LMAX || gs_fabs(l2) > SE2_LMAX || gs_fabs(l3) > SE2_LMAX) { return GS_ERR_RANGE; }
    if (!(c >= GS_SE2_C_MIN) || c > GS_SE2_C_MAX) { return GS_ERR_RANGE; }
    M = l1 * l1 + l2 * l2;
    H = GS_R(0.5) * (l1 * l1 + l3 * l3 / c);
    if (!(M > GS_R(0.0)) || !(H > GS_R(0.0))) { return GS_ERR_RANGE; }
    memset(&t, 0, sizeof t);
    motion_frame_identity(&t);
    twoH = GS_R(2.0) * H;
    psi0 = gs_atan2(l1, l2);
    gs_sincos(psi0, &sp, &cp);
    t.cr = cp;
    t.sr_ = sp;
    if (M < twoH) {
        reg = GS_SE2_CIRCULATING;
        mp = (l3 * l3 / c - l2 * l2) / twoH;
        if (mp < GS_SE2_MP_MIN) { return GS_ERR_RANGE; }
        t.dir = l3 >= GS_R(0.0) ? GS_R(1.0) : GS_R(-1.0);
        t.rate = gs_sqrt(twoH / c);
        t.scale = gs_sqrt(c * twoH / M);
        t.vsc = gs_sqrt(M);
        t.wsc = t.rate;
        st = motion_setup(&t, reg, mp, M / twoH);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        st = fe_init_m(&f, mp, M / twoH);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        split_pi(t.dir * psi0, &n, &a);
        st = fe_eval(&f, n, a, &F, &D);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        t.u0 = F;
    } else {
        reg = GS_SE2_OSCILLATING;
        mp = (M - twoH) / M;
        if (mp < GS_SE2_MP_MIN) { return GS_ERR_RANGE; }
        t.rate = gs_sqrt(M / c);
        t.scale = gs_sqrt(c);
        t.wsc = gs_sqrt(twoH / c);
        st = motion_setup(&t, reg, mp, twoH / M);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        /* centre psic = 0 or pi: the equilibrium of c psi'' = -(M/2) sin 2psi nearest psi0 */
        if (cp >= GS_R(0.0)) { d0 = psi0; t.vsc = gs_sqrt(twoH); }
        else { d0 = psi0 >= GS_R(0.0) ? psi0 - GS_PI : psi0 + GS_PI; t.vsc = -gs_sqrt(twoH); }
        /* sn w0 = sin(d0)/sqrt(mu) = +-l1/sqrt(2H), cn w0 = l3/sqrt(2Hc): no cancellation at
         * the turning point (l3 = 0) */
        (void)d0;
        (void)smu;
        sphi = (cp >= GS_R(0.0) ? l1 : -l1) / gs_sqrt(twoH);
        cphi = l3 / gs_sqrt(twoH * c);
        phi = gs_atan2(sphi, cphi);
        st = fe_init_m(&f, mp, twoH / M);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        split_pi(phi, &n, &a);
        st = fe_eval(&f, n, a, &F, &D);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        t.u0 = F;
    }
    st = motion_am(&t, t.u0, &j, &a, scd);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    st = motion_point(&t, j, a, scd, P, &psi);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    t.P0[0] = P[0];
    t.P0[1] = P[1];
    t.psi_base = psi;   /* am(u0), or asin(sqrt(mu) sn w0) about the oscillation centre */
    t.T = T;
    t.H = H; t.M = M; t.c = c;
    t.ready = 1;
    *mo = t;
    return GS_OK;
}

gs_status_t gs_se2_motion_eval(const gs_se2_motion_t *mo, gs_real_t tau, gs_se2_state_t *out)
{
    gs_real_t u, scd[3], a, P[2], psi, dx, dy, th, v, w, X, Y, s, cc;
    int32_t j;
    gs_status_t st;
    if (mo == 0 || out == 0) { return GS_ERR_NULL; }
    if (mo->ready != 1) { return GS_ERR_NOT_INIT; }
    if (!gs_isfinite(tau)) { return GS_ERR_NONFINITE; }
    if (!(tau >= GS_R(0.0)) || tau > mo->T) { return GS_ERR_TIME; }
    if (mo->end_exact == 1 && tau == mo->T) {
        j = mo->end_n;
        a = mo->end_r;
        gs_sincos(a, &s, &cc);
        if ((j & 1) != 0) { s = -s; cc = -cc; }
        scd[0] = s;
        scd[1] = cc;
        scd[2] = gs_sqrt(cc * cc + mo->jc.mc * s * s);   /* dn = sqrt(1 - m sn^2) */
    } else {
        u = mo->u0 + mo->rate * (tau / mo->T);
        st = motion_am(mo, u, &j, &a, scd);
        if (st != GS_OK) { return st; }
    }
    st = motion_point(mo, j, a, scd, P, &psi);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
    if (mo->regime == GS_SE2_CIRCULATING) {
        dx = mo->dir * (P[0] - mo->P0[0]);
        dy = P[1] - mo->P0[1];
        th = mo->dir * (psi - mo->psi_base);
        v = mo->dir * mo->vsc * scd[0];
        w = mo->dir * mo->wsc * scd[2];
    } else {
        dx = P[0] - mo->P0[0];
        dy = P[1] - mo->P0[1];
        th = psi - mo->psi_base;
        v = mo->vsc * scd[0];
        w = mo->wsc * scd[1];
    }
    /* world = R(-psi0) force frame */
    X = mo->cr * dx + mo->sr_ * dy;
    Y = -mo->sr_ * dx + mo->cr * dy;
    {
        /* checked before it is written: *out untouched on error */
        gs_se2_state_t o;
        o.X = mo->fx * X;
        o.Y = mo->fx * mo->fy * Y;
        o.theta = mo->fy * th;
        o.v = mo->fx * v / mo->T;
        o.omega = mo->fy * w / mo->T;
        /* X: the scale sqrt(c 2H / M) overflows for a tiny M; v, omega: / T for a tiny T */
        if (!gs_isfinite(o.X) || !gs_isfinite(o.v) || !gs_isfinite(o.omega)) { return GS_ERR_NONFINITE; }
        if (!gs_isfinite(o.Y) || !gs_isfinite(o.theta)) { return GS_ERR_NONFINITE; } /* GCOVR_EXCL_BR_LINE COV-13 */
        *out = o;
    }
    return GS_OK;
}

/* ------------------------------------------------------------------ single-segment search */
/* Branch b: 0..BRANCH_MAX circulating k = b; then oscillating j = b - (BRANCH_MAX + 1). */

/* Ratio X/Y at z of branch b; also the amplitude (n, r) and m'. Returns GS_ERR_RANGE for
 * a branch that does not exist for this target. */
static gs_status_t branch_eval(const gs_se2_search_t *s, int32_t b, gs_real_t z, gs_real_t *ratio,
                               int32_t *n_out, gs_real_t *r_out, gs_real_t *mp_out, fe_ctx_t *f)
{
    gs_real_t mp, r, sr, cr, dn, F, D, mu, smu, st2, ct2, a, omc;
    int32_t n, n0, j, half;
    gs_status_t st;
    if (b <= GS_SE2_BRANCH_MAX) {
        /* th0 = thw (+ 2 pi when thw <= 0): the amplitude of thw, two half-turns up */
        split_pi(s->thw, &n0, &r);
        if (!(s->thw > GS_R(0.0))) { n0 += 2; }
        n = n0 + 2 * b;   /* n = 0 only for 0 < thw < pi/2, where r = thw > 0: always present */
        mp = gs_exp(-z);
        st = fe_init_m(f, mp, em1(z));
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        st = fe_eval(f, n, r, &F, &D);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        gs_sincos(r, &sr, &cr);
        dn = gs_sqrt(cr * cr + mp * sr * sr);
        if (!(D > GS_R(0.0))) { return GS_ERR_RANGE; }
        *ratio = f->m * sr * sr / ((GS_R(1.0) + dn) * D);
    } else {
        j = b - (GS_SE2_BRANCH_MAX + 1);
        if (!(gs_fabs(s->thw) < SE2_HALF_PI)) { return GS_ERR_CONFIG; }   /* branch absent */
        gs_sincos(s->thw, &st2, &ct2);
        mp = ct2 * ct2 * gs_exp(-z);
        /* mu = 1 - mp: directly while mp <= 1/2 (no cancellation; sin^2 + cos^2 (1 - e^-z)
         * rounds above 1 once e^-z is below an ulp, which lost the roots near the
         * separatrix), by the sum where mu is small */
        mu = (mp <= GS_R(0.5)) ? GS_R(1.0) - mp : gs_min(GS_R(1.0), st2 * st2 + ct2 * ct2 * em1(z));
        st = fe_init_m(f, mp, mu);
        if (st != GS_OK) { return st; }
        mu = f->m;
        smu = gs_sqrt(mu);
        /* a = asin(sin th / sqrt(mu)), cos a = |cos th| sqrt(1 - e^-z) / sqrt(mu) */
        a = gs_atan2(st2 / smu, ct2 * gs_sqrt(em1(z)) / smu);
        half = j / 2;
        if (s->thw >= GS_R(0.0)) {
            if ((j & 1) == 0) { n = 2 * half; r = a; } else { n = 2 * half + 1; r = -a; }
        } else {
            if ((j & 1) == 0) { n = 2 * half + 1; r = -a; } else { n = 2 * half + 2; r = a; }
        }
        if (n == 0 && !(r > GS_R(0.0))) { return GS_ERR_CONFIG; }   /* branch absent */
        st = fe_eval(f, n, r, &F, &D);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        gs_sincos(r, &sr, &cr);
        /* 1 - cos(n pi + r) */
        omc = ((n & 1) == 0) ? sr * sr / (GS_R(1.0) + cr) : GS_R(1.0) + cr;
        if (!(D > GS_R(0.0))) { return GS_ERR_RANGE; }
        *ratio = smu * omc / D;
    }
    *n_out = n;
    *r_out = r;
    *mp_out = mp;
    return GS_OK;
}

static void search_init(gs_se2_search_t *s, gs_real_t X_in, gs_real_t Y_in, gs_real_t th_in)
{
    gs_real_t X = X_in; /* working copies (MISRA 17.8) */
    gs_real_t Y = Y_in;
    gs_real_t th = th_in;
    memset(s, 0, sizeof *s);
    s->X = X; s->Y = Y; s->theta = th;
    s->sv = 1; s->sr = 1;
    if (X < GS_R(0.0)) { X = -X; Y = -Y; s->sv = -1; }
    if (Y < GS_R(0.0)) { Y = -Y; th = -th; s->sr = -1; }
    s->Xr = X;
    if (!(X > GS_R(0.0)) || !(Y > GS_R(0.0))) { s->done = 1; return; }
    s->R = X / Y;
    /* thw = th wrapped to (-pi, pi]; th0 = thw mod 2 pi in (0, 2 pi] */
    s->thw = wrap_pi(th);
    s->th0 = s->thw > GS_R(0.0) ? s->thw : s->thw + GS_TWO_PI;
    s->branch = 0;
    s->cell = 0;
}

/* Scan grid, quadratic in the cell index: fine near z = 0 (m or mu near its lower end,
 * where a branch can fold back with two close roots), coarse near the separatrix. */
static gs_real_t cell_z(int32_t i)
{
    gs_real_t x = (gs_real_t)i / (gs_real_t)GS_SE2_SCAN_CELLS;
    return GS_SE2_Z_MIN + (GS_SE2_Z_MAX - GS_SE2_Z_MIN) * x * x;
}

#ifndef GS_REAL_DOUBLE
/* ------------------------------------------------------------------ float: root polish in
 * double-float (docs/derivations.md §10, "Float cost conditioning"). A float root of the
 * ratio equation carries the noise of ~10 float elliptic operations, and the least cost is
 * conditioned by kappa_1 = sum |d ln J / d ln x| up to ~1e3 on the seeded targets, so float
 * costs missed the optimum by up to 14 kappa_1 u. The polish re-solves the root in
 * double-float arithmetic (pairs hi + lo of floats, error-free transforms: only correctly
 * rounded + - * /, no fused multiply-add assumed, no double), from the float inputs Xr, Yr
 * and the wrapped heading, in the variable p = e^-z or q = 1 - e^-z (whichever is <= 1/2,
 * the other is 1 minus it without cancellation), by SE2_DD_NEWTON chord-Newton steps; then
 * the cost and parameters in double-float, rounded once. Bounded: fixed step count, the
 * Carlson loops capped at GS_ELL_DUP_MAX. */
typedef struct { gs_real_t h, l; } dd_t;

#define SE2_DD_NEWTON 3
#define SE2_DD_QF_RF 200.0f   /* (3 r)^(-1/6), r ~ 2^-46: duplication stop of RF */
#define SE2_DD_QF_RD 300.0f   /* (r/4)^(-1/6): duplication stop of RD */

static dd_t dd_f(gs_real_t a) { dd_t r; r.h = a; r.l = 0.0f; return r; }

static dd_t dd_qts(gs_real_t a, gs_real_t b)
{
    dd_t r;
    r.h = a + b;
    r.l = b - (r.h - a);
    return r;
}

static dd_t dd_ts(gs_real_t a, gs_real_t b)
{
    dd_t r;
    gs_real_t bb;
    r.h = a + b;
    bb = r.h - a;
    r.l = (a - (r.h - bb)) + (b - bb);
    return r;
}

static void dd_split(gs_real_t a, gs_real_t *hi, gs_real_t *lo)
{
    gs_real_t t = 4097.0f * a;   /* 2^12 + 1: Dekker's split of a 24-bit significand */
    *hi = t - (t - a);
    *lo = a - *hi;
}

static dd_t dd_tp(gs_real_t a, gs_real_t b)
{
    dd_t r;
    gs_real_t ah, al, bh, bl;
    r.h = a * b;
    dd_split(a, &ah, &al);
    dd_split(b, &bh, &bl);
    r.l = ((ah * bh - r.h) + ah * bl + al * bh) + al * bl;
    return r;
}

static dd_t dd_add(dd_t x, dd_t y)
{
    dd_t s = dd_ts(x.h, y.h);
    dd_t t = dd_ts(x.l, y.l);
    s.l += t.h;
    s = dd_qts(s.h, s.l);
    s.l += t.l;
    return dd_qts(s.h, s.l);
}

static dd_t dd_neg(dd_t x) { x.h = -x.h; x.l = -x.l; return x; }
static dd_t dd_sub(dd_t x, dd_t y) { return dd_add(x, dd_neg(y)); }

static dd_t dd_mul(dd_t x, dd_t y)
{
    dd_t p = dd_tp(x.h, y.h);
    p.l += x.h * y.l + x.l * y.h;
    return dd_qts(p.h, p.l);
}

static dd_t dd_mulf(dd_t x, gs_real_t b)
{
    dd_t p = dd_tp(x.h, b);
    p.l += x.l * b;
    return dd_qts(p.h, p.l);
}

static dd_t dd_div(dd_t x, dd_t y)
{
    gs_real_t q1 = x.h / y.h, q2, q3;
    dd_t r = dd_sub(x, dd_mulf(y, q1));
    q2 = r.h / y.h;
    r = dd_sub(r, dd_mulf(y, q2));
    q3 = r.h / y.h;
    r = dd_qts(q1, q2);
    return dd_add(r, dd_f(q3));
}

static dd_t dd_sqrt(dd_t x)
{
    gs_real_t s;
    dd_t e;
    if (!(x.h > 0.0f)) { return dd_f(0.0f); }
    s = gs_sqrt(x.h);
    e = dd_sub(x, dd_tp(s, s));
    return dd_add(dd_f(s), dd_f(e.h / (2.0f * s)));
}

/* sin and cos of |x| <= 1.6 (Horner on exact integer denominators, to x^27 / x^28). */
static void dd_sincos(dd_t x, dd_t *s, dd_t *c)
{
    dd_t x2 = dd_mul(x, x), ts = dd_f(1.0f), tc = dd_f(1.0f);
    int32_t k;
    for (k = 13; k >= 1; --k) {
        const int32_t ds = (2 * k) * (2 * k + 1);
        const int32_t dc = (2 * k - 1) * (2 * k);
        ts = dd_sub(dd_f(1.0f), dd_div(dd_mul(x2, ts), dd_f((gs_real_t)ds)));
        tc = dd_sub(dd_f(1.0f), dd_div(dd_mul(x2, tc), dd_f((gs_real_t)dc)));
    }
    *s = dd_mul(x, ts);
    *c = tc;
}

/* Carlson RF(x, y, 1) (rd = 0) or RD(x, y, 1) (rd = 1), x, y >= 0, x + y > 0: duplication in
 * double-float, the closing series in float (its terms are below 1e-5 there). */
static gs_status_t dd_carlson(dd_t x_in, dd_t y_in, int32_t rd, dd_t *out)
{
    dd_t x = x_in; /* working copies (MISRA 17.8) */
    dd_t y = y_in;
    dd_t z = dd_f(1.0f), a0, a, lam, sx, sy, sz, sum = dd_f(0.0f), r;
    gs_real_t q, f = 1.0f, X, Y, Z, e2, e3, e4, e5, xy, z2, ser;
    int32_t n;
    if (rd == 0) { a0 = dd_div(dd_add(dd_add(x, y), z), dd_f(3.0f)); }
    else { a0 = dd_div(dd_add(dd_add(x, y), dd_f(3.0f)), dd_f(5.0f)); }
    q = (rd == 0 ? SE2_DD_QF_RF : SE2_DD_QF_RD)
        * gs_max(gs_fabs(dd_sub(a0, x).h), gs_max(gs_fabs(dd_sub(a0, y).h), gs_fabs(dd_sub(a0, z).h)));
    X = dd_sub(a0, x).h;
    Y = dd_sub(a0, y).h;
    a = a0;
    for (n = 0; n <= GS_ELL_DUP_MAX; ++n) { /* GCOVR_EXCL_BR_LINE COV-14 */
        if (f * q < gs_fabs(a.h)) { break; }
        if (n == GS_ELL_DUP_MAX) { return GS_ERR_NO_CONVERGENCE; } /* GCOVR_EXCL_BR_LINE COV-14 */
        sx = dd_sqrt(x); sy = dd_sqrt(y); sz = dd_sqrt(z);
        lam = dd_add(dd_add(dd_mul(sx, sy), dd_mul(sx, sz)), dd_mul(sy, sz));
        if (rd != 0) { sum = dd_add(sum, dd_div(dd_f(f), dd_mul(sz, dd_add(z, lam)))); }
        x = dd_mulf(dd_add(x, lam), 0.25f);
        y = dd_mulf(dd_add(y, lam), 0.25f);
        z = dd_mulf(dd_add(z, lam), 0.25f);
        a = dd_mulf(dd_add(a, lam), 0.25f);
        f *= 0.25f;
    }
    X = X * f / a.h;
    Y = Y * f / a.h;
    if (rd == 0) {
        Z = -(X + Y);
        e2 = X * Y - Z * Z;
        e3 = X * Y * Z;
        ser = -e2 / 10.0f + e3 / 14.0f + e2 * e2 / 24.0f - 3.0f * e2 * e3 / 44.0f;
        r = dd_div(dd_add(dd_f(1.0f), dd_f(ser)), dd_sqrt(a));
    } else {
        Z = -(X + Y) / 3.0f;
        xy = X * Y; z2 = Z * Z;
        e2 = xy - 6.0f * z2;
        e3 = (3.0f * xy - 8.0f * z2) * Z;
        e4 = 3.0f * (xy - z2) * z2;
        e5 = xy * z2 * Z;
        ser = -3.0f * e2 / 14.0f + e3 / 6.0f + 9.0f * e2 * e2 / 88.0f - 3.0f * e4 / 22.0f
              - 9.0f * e2 * e3 / 52.0f + 3.0f * e5 / 26.0f;
        r = dd_div(dd_mulf(dd_add(dd_f(1.0f), dd_f(ser)), f), dd_mul(a, dd_sqrt(a)));
        r = dd_add(r, dd_mulf(sum, 3.0f));
    }
    if (!gs_isfinite(r.h) || !gs_isfinite(r.l)) { return GS_ERR_NONFINITE; } /* GCOVR_EXCL_BR_LINE COV-14 */
    *out = r;
    return GS_OK;
}

/* Branch data of the polish: amplitude n pi + r (r as sin / cos; circulating from the exact
 * heading, oscillating from the unknown) and the parameters at the unknown v. */
typedef struct {
    int32_t osc, n, var_q;     /* regime, half-turns, the unknown is q (1) or p (0) */
    gs_real_t sgn;             /* oscillating: r = sgn a */
    dd_t sr, cr, s2, c2, X, Y; /* circulating sin/cos r; oscillating sin^2 / cos^2 of thw */
} dd_branch_t;

/* p = e^-z, q = 1 - p from the unknown v; mp, m of the elliptic integrals; oscillating sin r,
 * cos r, 1 - cos(n pi + r). */
static void dd_params(const dd_branch_t *b, dd_t v, dd_t *mp, dd_t *m, dd_t *sr, dd_t *cr, dd_t *omc)
{
    dd_t p = b->var_q ? dd_sub(dd_f(1.0f), v) : v;
    dd_t q = b->var_q ? v : dd_sub(dd_f(1.0f), v);
    dd_t sa;
    if (b->osc == 0) {
        *mp = p; *m = q; *sr = b->sr; *cr = b->cr;
        *omc = dd_f(0.0f);
        return;
    }
    *mp = dd_mul(b->c2, p);
    *m = dd_add(b->s2, dd_mul(b->c2, q));
    /* sin a = sin thw / sqrt(mu), cos a = cos thw sqrt(q / mu) */
    sa = dd_sqrt(dd_div(b->s2, *m));
    *sr = b->sgn > 0.0f ? sa : dd_neg(sa);
    *cr = dd_sqrt(dd_div(dd_mul(b->c2, q), *m));
    if ((b->n & 1) == 0) { *omc = dd_div(dd_mul(*sr, *sr), dd_add(dd_f(1.0f), *cr)); }
    else { *omc = dd_add(dd_f(1.0f), *cr); }
}

/* D = (m/3)(2 n RD(0, mp, 1) + sin^3 r RD(cos^2 r, cos^2 r + mp sin^2 r, 1)), optionally F. */
static gs_status_t dd_fd(int32_t n, dd_t mp, dd_t m, dd_t sr, dd_t cr, dd_t *D, dd_t *F)
{
    dd_t c2 = dd_mul(cr, cr), y = dd_add(c2, dd_mul(mp, dd_mul(sr, sr))), d0, rd, k, rf;
    const int32_t n2 = 2 * n;
    gs_status_t st = dd_carlson(dd_f(0.0f), mp, 1, &d0);
    if (st == GS_OK) { st = dd_carlson(c2, y, 1, &rd); } /* GCOVR_EXCL_BR_LINE COV-14 */
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-14 */
    *D = dd_div(dd_mul(m, dd_add(dd_mulf(d0, (gs_real_t)n2), dd_mul(dd_mul(sr, dd_mul(sr, sr)), rd))), dd_f(3.0f));
    if (F != 0) {
        st = dd_carlson(dd_f(0.0f), mp, 0, &k);
        if (st == GS_OK) { st = dd_carlson(c2, y, 0, &rf); } /* GCOVR_EXCL_BR_LINE COV-14 */
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-14 */
        *F = dd_add(dd_mulf(k, (gs_real_t)n2), dd_mul(sr, rf));
    }
    return GS_OK;
}

/* Relative residual of the ratio equation: (Y X_end - X Y_end) / (Y X_end) in the scale-free
 * form (circulating X_end ~ m sin^2 r / (1 + dn), oscillating sqrt(mu)(1 - cos); Y_end ~ D). */
static gs_status_t dd_res(const dd_branch_t *b, dd_t v, gs_real_t *g)
{
    dd_t mp, m, sr, cr, omc, D, xe, dn, r;
    gs_status_t st;
    dd_params(b, v, &mp, &m, &sr, &cr, &omc);
    st = dd_fd(b->n, mp, m, sr, cr, &D, 0);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-14 */
    if (b->osc == 0) {
        dn = dd_sqrt(dd_add(dd_mul(cr, cr), dd_mul(mp, dd_mul(sr, sr))));
        xe = dd_div(dd_mul(m, dd_mul(sr, sr)), dd_add(dd_f(1.0f), dn));
    } else {
        xe = dd_mul(dd_sqrt(m), omc);
    }
    r = dd_sub(dd_mul(b->Y, xe), dd_mul(b->X, D));
    *g = r.h / dd_mul(b->Y, xe).h;
    return gs_isfinite(*g) ? GS_OK : GS_ERR_NONFINITE; /* GCOVR_EXCL_BR_LINE COV-14 */
}

/* Polish the float solution o of branch b (root z) in place; o untouched on any failure. */
static void dd_polish(const gs_se2_search_t *s, int32_t b, gs_real_t z, gs_se2_sol_t *o)
{
    dd_branch_t br;
    dd_t v, v2, mp, m, sr, cr, omc, D, F, sc, c, H, M, dn, th;
    gs_real_t g0, g1, g, dv, slope, p0;
    int32_t i, n0;
    gs_se2_sol_t t = *o;
    memset(&br, 0, sizeof br);
    br.X = dd_f(s->Xr);
    br.Y = dd_f(gs_fabs(s->Y));   /* the reduced Y: |Y| (the quadrant flips keep it) */
    br.n = o->nhalf;
    p0 = gs_exp(-z);
    if (b <= GS_SE2_BRANCH_MAX) {
        /* r = thw - n0' pi exactly (pi as hi + lo), n0' the unadjusted half-turns of thw */
        split_pi(s->thw, &n0, &g);
        th = dd_add(dd_f(s->thw), dd_neg(dd_tp((gs_real_t)n0, SE2_PI_HI)));
        th = dd_sub(th, dd_tp((gs_real_t)n0, SE2_PI_LO));
        dd_sincos(th, &br.sr, &br.cr);
        br.var_q = (p0 > 0.5f) ? 1 : 0;
        v = br.var_q ? dd_f(em1(z)) : dd_f(p0);
    } else {
        br.osc = 1;
        th = dd_f(s->thw);
        dd_sincos(th, &sr, &cr);
        br.s2 = dd_mul(sr, sr);
        br.c2 = dd_mul(cr, cr);
        br.sgn = (o->r >= 0.0f) ? 1.0f : -1.0f;
        br.var_q = (p0 > 0.5f) ? 1 : 0;
        v = br.var_q ? dd_f(em1(z)) : dd_f(p0);
    }
    if (!(v.h > 0.0f)) { return; } /* GCOVR_EXCL_BR_LINE COV-14 */
    /* chord Newton: slope from a relative step 1e-3 at the float root, then fixed */
    if (dd_res(&br, v, &g0) != GS_OK) { return; } /* GCOVR_EXCL_BR_LINE COV-14 */
    v2 = dd_mulf(v, 1.001f);
    if (!(v2.h < 1.0f) || dd_res(&br, v2, &g1) != GS_OK) { return; } /* GCOVR_EXCL_BR_LINE COV-14 */
    slope = (g1 - g0) / (v2.h - v.h);
    if (!(gs_fabs(slope) > 0.0f) || !gs_isfinite(slope)) { return; }
    g = g0;
    for (i = 0; i < SE2_DD_NEWTON; ++i) {
        dv = -g / slope;
        if (!(gs_fabs(dv) <= 1.0e-3f * v.h)) { return; }   /* not the float root's neighbourhood */
        v = dd_add(v, dd_f(dv));
        if (dd_res(&br, v, &g) != GS_OK) { return; } /* GCOVR_EXCL_BR_LINE COV-14 */
    }
    if (!(gs_fabs(g) <= gs_fabs(g0)) && !(gs_fabs(g) <= 1.0e-9f)) { return; }
    dd_params(&br, v, &mp, &m, &sr, &cr, &omc);
    if (dd_fd(br.n, mp, m, sr, cr, &D, &F) != GS_OK) { return; } /* GCOVR_EXCL_BR_LINE COV-14 */
    if (br.osc == 0) {
        dn = dd_sqrt(dd_add(dd_mul(cr, cr), dd_mul(mp, dd_mul(sr, sr))));
        sc = dd_div(dd_mul(br.X, dd_add(dd_f(1.0f), dn)), dd_mul(m, dd_mul(sr, sr)));
        c = dd_mul(m, dd_mul(sc, sc));
        H = dd_mulf(dd_mul(dd_mul(F, F), c), 0.5f);
        M = dd_mul(dd_mulf(H, 2.0f), m);
    } else {
        sc = dd_div(br.X, dd_mul(dd_sqrt(m), omc));
        c = dd_mul(sc, sc);
        M = dd_mul(c, dd_mul(F, F));
        H = dd_mulf(dd_mul(m, M), 0.5f);
        t.r = br.sgn * gs_atan2(gs_fabs(sr.h), cr.h);
    }
    t.mp = mp.h;
    t.scale = sc.h;
    t.c = c.h;
    t.H = H.h;
    t.M = M.h;
    t.cost = t.H;
    if (b <= GS_SE2_BRANCH_MAX) { t.r = (gs_real_t)th.h; }
    if (sol_ok(&t) == GS_OK && gs_fabs(t.H - o->H) <= 1.0e-3f * o->H) { *o = t; }
}
#endif

/* Build a solution from a root z of branch b; 0 on success. */
static int search_make_sol(const gs_se2_search_t *s, int32_t b, gs_real_t z, gs_se2_sol_t *o)
{
    fe_ctx_t f;
    gs_real_t ratio, r, mp, sr, cr, F, D, dn, sc, omc;
    int32_t n;
    if (branch_eval(s, b, z, &ratio, &n, &r, &mp, &f) != GS_OK) { return 1; } /* GCOVR_EXCL_BR_LINE COV-11 */
    if (fe_eval(&f, n, r, &F, &D) != GS_OK) { return 1; } /* GCOVR_EXCL_BR_LINE COV-11 */
    gs_sincos(r, &sr, &cr);
    memset(o, 0, sizeof *o);
    o->mp = mp; o->nhalf = n; o->r = r; o->sv = s->sv; o->sr = s->sr;
    if (b <= GS_SE2_BRANCH_MAX) {
        dn = gs_sqrt(cr * cr + mp * sr * sr);
        sc = s->Xr * (GS_R(1.0) + dn) / (f.m * sr * sr);
        o->regime = GS_SE2_CIRCULATING;
        o->branch = b;
        o->scale = sc;
        o->c = f.m * sc * sc;
        o->H = GS_R(0.5) * F * F * o->c;
        o->M = GS_R(2.0) * o->H * f.m;
    } else {
        omc = ((n & 1) == 0) ? sr * sr / (GS_R(1.0) + cr) : GS_R(1.0) + cr;
        sc = s->Xr / (gs_sqrt(f.m) * omc);
        o->regime = GS_SE2_OSCILLATING;
        o->branch = b - (GS_SE2_BRANCH_MAX + 1);
        o->scale = sc;
        o->c = sc * sc;
        o->M = o->c * F * F;
        o->H = GS_R(0.5) * f.m * o->M;
    }
    o->cost = o->H;
    if (sol_ok(o) != GS_OK) { return 1; }
#ifndef GS_REAL_DOUBLE
    dd_polish(s, b, z, o);
#endif
    return 0;
}

static void search_add(gs_se2_search_t *s, const gs_se2_sol_t *o)
{
    uint32_t i, pos;
    s->found += 1u;
    pos = s->nsol;
    for (i = 0u; i < s->nsol; ++i) {
        if (o->cost < s->sol[i].cost) { pos = i; break; }
    }
    if (pos >= (uint32_t)GS_SE2_SOL_MAX) { return; }
    i = (s->nsol < (uint32_t)GS_SE2_SOL_MAX) ? s->nsol : (uint32_t)GS_SE2_SOL_MAX - 1u;
    for (; i > pos; --i) { s->sol[i] = s->sol[i - 1u]; }
    s->sol[pos] = *o;
    if (s->nsol < (uint32_t)GS_SE2_SOL_MAX) { s->nsol += 1u; }
}

static gs_status_t search_g(const gs_se2_search_t *s, int32_t b, gs_real_t z, gs_real_t *g)
{
    fe_ctx_t f;
    gs_real_t ratio, r, mp;
    int32_t n;
    gs_status_t st = branch_eval(s, b, z, &ratio, &n, &r, &mp, &f);
    if (st != GS_OK) { return st; }
    *g = ratio / s->R - GS_R(1.0);
    return GS_OK;
}

static void start_refine(gs_se2_search_t *s, int32_t b, gs_real_t za, gs_real_t ga, gs_real_t zb, gs_real_t gb)
{
    s->rf_active = 1; s->rf_iter = 0; s->rf_branch = b;
    s->rf_a = za; s->rf_ga = ga; s->rf_b = zb; s->rf_gb = gb;
}

#define SE2_GOLD GS_R(0.6180339887498949)

/* One unit of search work (one ratio evaluation). */
static void search_step(gs_se2_search_t *s)
{
    gs_real_t z, g, tolz, lo, hi;
    gs_status_t st;
    gs_se2_sol_t o;
    if (s->done != 0) { return; }
    if (s->rf_active != 0) {
        /* secant (Illinois): rf_ga and rf_gb have opposite signs (every start_refine brackets
         * a sign change, the update below keeps it by comparing signs; halving rf_ga may
         * underflow it to 0) and rf_gb is not 0 (a zero residual ends the refinement), so
         * |rf_gb - rf_ga| >= |rf_gb| > 0 */
        z = s->rf_b - s->rf_gb * (s->rf_b - s->rf_a) / (s->rf_gb - s->rf_ga);
        if (!(z > gs_min(s->rf_a, s->rf_b)) || !(z < gs_max(s->rf_a, s->rf_b)) || (s->rf_iter % 4) == 3) {
            /* bisection: guaranteed progress; geometric while the bracket spans more than a
             * factor 8 (a root at z ~ 1e-7 in the first cell, a fold of the oscillating
             * branches where the ratio goes as sqrt z) */
            lo = gs_min(s->rf_a, s->rf_b);
            hi = gs_max(s->rf_a, s->rf_b);
            z = (hi > GS_R(8.0) * lo) ? gs_sqrt(lo) * gs_sqrt(hi) : GS_R(0.5) * (lo + hi);   /* lo >= GS_SE2_Z_MIN */
        }
        s->rf_iter += 1;
        if (search_g(s, s->rf_branch, z, &g) != GS_OK) { s->rf_active = 0; } else {   /* inside a bracket of evaluated ends: not seen failing */
            if ((g < GS_R(0.0)) != (s->rf_gb < GS_R(0.0))) {   /* signs, not the product (which may underflow) */
                s->rf_a = s->rf_b; s->rf_ga = s->rf_gb;
            } else {
                s->rf_ga *= GS_R(0.5);
            }
            s->rf_b = z; s->rf_gb = g;
            /* relative in z: the solution's amplitude goes as sqrt z near z = 0 */
            tolz = GS_R(4.0) * SE2_EPS * gs_max((gs_real_t)GS_SE2_Z_MIN, z);
            if (g == GS_R(0.0) || gs_fabs(s->rf_b - s->rf_a) <= tolz || gs_fabs(g) <= GS_R(2.0) * SE2_EPS
                || s->rf_iter >= GS_SE2_REFINE_MAX) {
                s->rf_active = 0;
                if (search_make_sol(s, s->rf_branch, z, &o) == 0) { search_add(s, &o); }
            }
        }
        if (s->rf_active == 0 && s->q_n > 0) {
            s->q_n = 0;
            start_refine(s, s->rf_branch, s->q_a, s->q_ga, s->q_b, s->q_gb);
        }
        return;
    }
    if (s->gs_active != 0) {
        /* golden section for the minimum of sgn g on [gs_a, gs_b]: probe c first, then d,
         * then whichever the last shrink left unevaluated (gs_next 0 = c, 1 = d) */
        int32_t at_c = (s->gs_iter == 0) ? 1 : ((s->gs_iter == 1) ? 0 : (s->gs_next == 0));
        z = at_c ? s->gs_c : s->gs_d;
        if (search_g(s, s->branch, z, &g) != GS_OK) { s->gs_active = 0; return; }
        if (at_c != 0) { s->gs_fc = s->gs_sgn * g; } else { s->gs_fd = s->gs_sgn * g; }
        s->gs_iter += 1;
        if (s->gs_sgn * g < GS_R(0.0)) {
            /* the other sign: two roots, on either side of z */
            s->gs_active = 0;
            start_refine(s, s->branch, s->gs_za, s->gs_ga, z, g);
            s->q_n = 1;
            s->q_a = z; s->q_ga = g; s->q_b = s->gs_zb; s->q_gb = s->gs_gb;
            return;
        }
        if (s->gs_iter >= 2) {
            if (s->gs_fc < s->gs_fd) {
                s->gs_b = s->gs_d; s->gs_d = s->gs_c; s->gs_fd = s->gs_fc;
                s->gs_c = s->gs_b - SE2_GOLD * (s->gs_b - s->gs_a);
                s->gs_next = 0;
            } else {
                s->gs_a = s->gs_c; s->gs_c = s->gs_d; s->gs_fc = s->gs_fd;
                s->gs_d = s->gs_a + SE2_GOLD * (s->gs_b - s->gs_a);
                s->gs_next = 1;
            }
        }
        if (s->gs_iter >= GS_SE2_FOLD_MAX || (s->gs_b - s->gs_a) <= GS_R(8.0) * SE2_EPS * gs_max(GS_R(1.0), s->gs_b)) {
            s->gs_active = 0;
        }
        return;
    }
    if (s->branch >= SE2_NB) { s->done = 1; return; }
    z = cell_z(s->cell);
    st = search_g(s, s->branch, z, &g);
    if (st == GS_ERR_CONFIG) {   /* branch absent for this target: skip it */
        s->cell = 0;
        s->branch += 1;
        s->g_prev = SE2_BIG;
        s->g_prev2 = SE2_BIG;
        return;
    }
    if (st != GS_OK) {
        g = SE2_BIG;          /* gap: no bracket across it */
    } else if (s->cell > 0 && s->g_prev != SE2_BIG) {
        if (g == GS_R(0.0)) {
            if (search_make_sol(s, s->branch, z, &o) == 0) { search_add(s, &o); }
        } else if (g * s->g_prev < GS_R(0.0)) {
            start_refine(s, s->branch, s->z_prev, s->g_prev, z, g);
        } else if (s->cell > 1 && s->g_prev2 != SE2_BIG && g * s->g_prev2 > GS_R(0.0)
                   && (s->g_prev - s->g_prev2) * (g - s->g_prev) < GS_R(0.0)
                   && gs_fabs(s->g_prev) < gs_fabs(g) && gs_fabs(s->g_prev) < gs_fabs(s->g_prev2)) {
            /* |g| has a local minimum near the previous cell: a fold may hide two roots */
            s->gs_active = 1; s->gs_iter = 0;
            s->gs_sgn = g > GS_R(0.0) ? GS_R(1.0) : GS_R(-1.0);
            s->gs_a = s->z_prev2; s->gs_b = z;
            s->gs_za = s->z_prev2; s->gs_ga = s->g_prev2; s->gs_zb = z; s->gs_gb = g;
            s->gs_c = s->gs_b - SE2_GOLD * (s->gs_b - s->gs_a);
            s->gs_d = s->gs_a + SE2_GOLD * (s->gs_b - s->gs_a);
        } else {
            /* no sign change and no fold: nothing to refine in this cell */
        }
    } else {
        /* the branch's first cell, or the cell after a gap: no bracket yet */
    }
    s->z_prev2 = s->z_prev; s->g_prev2 = s->g_prev;
    s->z_prev = z; s->g_prev = g;
    s->cell += 1;
    if (s->cell > GS_SE2_SCAN_CELLS) {
        s->cell = 0;
        s->branch += 1;
        s->g_prev = SE2_BIG;
        s->g_prev2 = SE2_BIG;
    }
}

/* ------------------------------------------------------------------ planner */
/* Pose composition: world = p0 + R(th0) local. */
static void pose_apply(const gs_real_t p0[3], gs_real_t x, gs_real_t y, gs_real_t *X, gs_real_t *Y)
{
    gs_real_t s, c;
    gs_sincos(p0[2], &s, &c);
    *X = p0[0] + c * x - s * y;
    *Y = p0[1] + s * x + c * y;
}

/* Least distance to an obstacle surface (negative inside); *which = that obstacle. */
static gs_real_t clearance_at(const gs_se2_plan_req_t *q, gs_real_t X, gs_real_t Y, uint32_t *which)
{
    uint32_t i;
    gs_real_t best = SE2_BIG, dx, dy, d;
    for (i = 0u; i < q->n_obst; ++i) {
        dx = X - q->obst[i].x;
        dy = Y - q->obst[i].y;
        d = gs_sqrt(dx * dx + dy * dy) - q->obst[i].r;
        if (d < best) { best = d; if (which != 0) { *which = i; } }
    }
    return best;
}

/* Largest scaled speed of a solution (sup |v| over the extremal). */
static gs_real_t sol_vmax(const gs_se2_sol_t *o)
{
    return o->regime == GS_SE2_CIRCULATING ? gs_sqrt(o->M) : gs_sqrt(GS_R(2.0) * o->H);
}


static gs_status_t req_check(const gs_se2_plan_req_t *q)
{
    uint32_t i;
    gs_real_t d;
    if (!gs_isfinite(q->X) || !gs_isfinite(q->Y) || !gs_isfinite(q->theta) || !gs_isfinite(q->T)) { return GS_ERR_NONFINITE; }
    if (gs_fabs(q->X) > GS_SE2_POS_MAX || gs_fabs(q->Y) > GS_SE2_POS_MAX || gs_fabs(q->theta) > GS_R(1.0e3)) { return GS_ERR_RANGE; }
    if (!(q->T > GS_R(0.0)) || q->T > GS_SE2_T_MAX) { return GS_ERR_RANGE; }
    if (q->n_obst > (uint32_t)GS_SE2_OBST_MAX) { return GS_ERR_RANGE; }
    if (!gs_isfinite(q->c)) { return GS_ERR_NONFINITE; }
    if (q->c != GS_R(0.0) && (!(q->c >= GS_SE2_C_MIN) || q->c > GS_SE2_C_MAX)) { return GS_ERR_RANGE; }
    for (i = 0u; i < q->n_obst; ++i) {
        if (!gs_isfinite(q->obst[i].x) || !gs_isfinite(q->obst[i].y) || !gs_isfinite(q->obst[i].r)) { return GS_ERR_NONFINITE; }
        if (gs_fabs(q->obst[i].x) > GS_SE2_POS_MAX || gs_fabs(q->obst[i].y) > GS_SE2_POS_MAX
            || !(q->obst[i].r > GS_R(0.0)) || q->obst[i].r > GS_SE2_POS_MAX) { return GS_ERR_RANGE; }
    }
    d = clearance_at(q, GS_R(0.0), GS_R(0.0), 0);
    if (!(d > GS_R(0.0))) { return GS_ERR_RANGE; }
    d = clearance_at(q, q->X, q->Y, 0);
    if (!(d > GS_R(0.0))) { return GS_ERR_RANGE; }
    return GS_OK;
}

static void fixed_seed(gs_se2_planner_t *p);

gs_status_t gs_se2_planner_begin(gs_se2_planner_t *p, const gs_se2_plan_req_t *req)
{
    gs_status_t st;
    if (p == 0 || req == 0) { return GS_ERR_NULL; }
    st = req_check(req);
    if (st != GS_OK) { return st; }
    memset(p, 0, sizeof *p);
    p->req = *req;
    p->status = (int32_t)GS_PENDING;
    p->stage = GS_SE2_STAGE_SCAN;
    p->work_cap = req->n_obst > 0u ? GS_SE2_CAP_OBST : GS_SE2_CAP_FREE;
    if (req->c != GS_R(0.0)) { p->work_cap = GS_SE2_CAP_FIXED + (req->n_obst > 0u ? 40000u : 0u); }
    search_init(&p->s, req->X, req->Y, wrap_pi(req->theta));
    p->s.theta = req->theta;
    p->clr = SE2_BIG;
    if (req->c != GS_R(0.0)) { fixed_seed(p); }
    p->begun = 1;
    return GS_OK;
}

/* Check of solution o of the current search, in frame p0 (segment time Tseg): one sample per
 * call (or just the endpoint without obstacles). Returns 1 when the check of o is complete;
 * then *ok_end and *free tell the outcome, *clr the clearance (minus the sampling margin). */
static int check_step(gs_se2_planner_t *p, const gs_se2_sol_t *o, const gs_real_t p0[3], gs_real_t Tseg,
                      const gs_real_t tgt[3], int *ok_end, int *is_free, gs_real_t *clr_out)
{
    gs_se2_state_t x;
    gs_real_t X, Y, tau, d, tol, margin, e;
    uint32_t w = 0u;
    uint32_t nsamp = p->req.n_obst > 0u ? (uint32_t)GS_SE2_CHECK_SAMPLES : 0u;
    if (p->ck == 0u) {
        if (gs_se2_motion_from_sol(&p->mo, o, Tseg) != GS_OK) { *ok_end = 0; *is_free = 0; return 1; }
        p->clr = SE2_BIG;
    }
    if (p->ck < nsamp) {
        tau = Tseg * ((gs_real_t)p->ck / (gs_real_t)nsamp);
        if (gs_se2_motion_eval(&p->mo, tau, &x) != GS_OK) { *ok_end = 0; *is_free = 0; p->ck = 0u; return 1; }
        pose_apply(p0, x.X, x.Y, &X, &Y);
        d = clearance_at(&p->req, X, Y, &w);
        if (d < p->clr) { p->clr = d; p->clr_obst = w; }
        p->ck += 1u;
        return 0;
    }
    /* endpoint: the forward model at T against the target (in the segment frame) */
    p->ck = 0u;
    if (gs_se2_motion_eval(&p->mo, Tseg, &x) != GS_OK) { *ok_end = 0; *is_free = 0; return 1; }
    tol = GS_SE2_END_TOL * gs_max(GS_R(1.0), gs_max(gs_fabs(tgt[0]), gs_fabs(tgt[1])));
    e = gs_max(gs_fabs(x.X - tgt[0]), gs_fabs(x.Y - tgt[1]));
    e = gs_max(e, gs_fabs(wrap_pi(x.theta - tgt[2])));
    *ok_end = (e <= tol) ? 1 : 0;
    if (nsamp > 0u) {
        pose_apply(p0, x.X, x.Y, &X, &Y);
        d = clearance_at(&p->req, X, Y, &w);
        if (d < p->clr) { p->clr = d; p->clr_obst = w; }
        /* between samples the robot moves at most vmax dt/2 (scaled speed, dt = 1/nsamp) */
        margin = GS_R(0.5) * sol_vmax(o) / (gs_real_t)nsamp;
        *clr_out = p->clr - margin;
        *is_free = (*clr_out > GS_R(0.0)) ? 1 : 0;
    } else {
        *clr_out = SE2_BIG;
        *is_free = 1;
    }
    p->chk_err = e;
    return 1;
}

static const gs_real_t se2_zero_pose[3] = { GS_R(0.0), GS_R(0.0), GS_R(0.0) };

/* Waypoint candidate i around the obstacle the least-cost path met (p->wp_obst): a point at
 * 1.35 r or 1.9 r from its centre in one of GS_SE2_WP_DIRS directions, heading towards the
 * target, halfway between the start->waypoint and waypoint->target directions, or halfway
 * between the latter and the final heading. 0 when valid (outside every obstacle). */
static int waypoint_pose(const gs_se2_planner_t *p, int32_t i, gs_real_t wp[3])
{
    const gs_se2_circle_t *ob = &p->req.obst[p->wp_obst];
    int32_t id = i / (GS_SE2_WP_RADII * GS_SE2_WP_HEADINGS);
    int32_t ir = (i / GS_SE2_WP_HEADINGS) % GS_SE2_WP_RADII;
    int32_t ih = i % GS_SE2_WP_HEADINGS;
    gs_real_t ang = GS_TWO_PI * (gs_real_t)id / (gs_real_t)GS_SE2_WP_DIRS;
    gs_real_t rad = ob->r * (ir == 0 ? GS_R(1.35) : GS_R(1.9));
    gs_real_t s, c, h1, h2;
    gs_sincos(ang, &s, &c);
    wp[0] = ob->x + rad * c;
    wp[1] = ob->y + rad * s;
    if (!(clearance_at(&p->req, wp[0], wp[1], 0) > GS_R(0.05) * ob->r)) { return 1; }
    if (gs_fabs(wp[0]) > GS_SE2_POS_MAX || gs_fabs(wp[1]) > GS_SE2_POS_MAX) { return 1; }
    h1 = gs_atan2(wp[1], wp[0]);
    h2 = gs_atan2(p->req.Y - wp[1], p->req.X - wp[0]);
    if (ih == 0) { wp[2] = h2; }
    else if (ih == 1) { wp[2] = h1 + GS_R(0.5) * wrap_pi(h2 - h1); }
    else { wp[2] = h2 + GS_R(0.5) * wrap_pi(p->req.theta - h2); }
    wp[2] = wrap_pi(wp[2]);
    return 0;
}

/* ------------------------------------------------------------------ fixed-c search */
/* Halton radical inverse of i in base b (i < 2^31: at most 31 digits). */
static gs_real_t halton(uint32_t i_in, uint32_t b)
{
    gs_real_t f = GS_R(1.0), r = GS_R(0.0);
    uint32_t i = i_in; /* working copy (MISRA 17.8) */
    int32_t k;
    for (k = 0; k < 32 && i > 0u; ++k) { /* GCOVR_EXCL_BR_LINE COV-16 */
        const uint32_t digit = i % b;
        f = f / (gs_real_t)b;
        r = r + f * (gs_real_t)digit;
        i = i / b;
    }
    return r;
}

static void fixed_seed(gs_se2_planner_t *p)
{
    static const uint32_t base[3] = { 2u, 3u, 5u };
    static const gs_real_t mult[3] = { GS_R(0.5), GS_R(2.0), GS_R(6.0) };
    gs_real_t sc = gs_max(GS_R(1.0), gs_sqrt(p->req.X * p->req.X + p->req.Y * p->req.Y));
    gs_real_t u, x, k = sc * mult[(uint32_t)p->fx_seed % 3u];
    int32_t i;
    for (i = 0; i < 3; ++i) {
        u = halton((uint32_t)p->fx_seed + 1u, base[i]);
        u = gs_clamp(u, GS_R(1.0e-3), GS_R(0.999));
        /* a heavy-tailed quantile (no log in the math layer): (u - 1/2)/sqrt(u(1 - u)) */
        x = GS_R(0.5) * (u - GS_R(0.5)) / gs_sqrt(u * (GS_R(1.0) - u));
        p->fx_l[i] = x * k * (i == 2 ? gs_sqrt(p->req.c) : GS_R(1.0));
    }
    p->fx_iter = 0;
    p->fx_phase = 0;
}

/* Endpoint residual of the extremal from costate l (scaled time, T = 1). */
static gs_status_t fixed_res(const gs_se2_planner_t *p, const gs_real_t l[3], gs_real_t r[3], gs_real_t *th_end)
{
    gs_se2_motion_t mo;
    gs_se2_state_t x;
    gs_status_t st = gs_se2_motion_init_costate(&mo, l, p->req.c, GS_R(1.0));
    if (st != GS_OK) { return st; }
    st = gs_se2_motion_eval(&mo, GS_R(1.0), &x);
    if (st != GS_OK) { return st; }
    r[0] = x.X - p->req.X;
    r[1] = x.Y - p->req.Y;
    r[2] = wrap_pi(x.theta - p->req.theta);
    *th_end = x.theta;
    return GS_OK;
}

/* Solve J d = -r (3x3, partial pivoting); 0 on success. */
static int solve3(const gs_real_t Jin[9], const gs_real_t r[3], gs_real_t d[3])
{
    gs_real_t A[3][4], t, f;
    int32_t i, j, k, piv;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) { A[i][j] = Jin[3 * i + j]; }
        A[i][3] = -r[i];
    }
    for (k = 0; k < 3; ++k) {
        piv = k;
        for (i = k + 1; i < 3; ++i) { if (gs_fabs(A[i][k]) > gs_fabs(A[piv][k])) { piv = i; } }
        if (!(gs_fabs(A[piv][k]) > GS_R(1.0e-30))) { return 1; }
        if (piv != k) { for (j = 0; j < 4; ++j) { t = A[k][j]; A[k][j] = A[piv][j]; A[piv][j] = t; } }
        for (i = k + 1; i < 3; ++i) {
            f = A[i][k] / A[k][k];
            for (j = k; j < 4; ++j) { A[i][j] -= f * A[k][j]; }
        }
    }
    for (i = 2; i >= 0; --i) {
        t = A[i][3];
        for (j = i + 1; j < 3; ++j) { t -= A[i][j] * d[j]; }
        d[i] = t / A[i][i];
    }
    return gs_all_finite(d, 3u) ? 0 : 1;
}

static void fixed_accept(gs_se2_planner_t *p, gs_real_t th_end)
{
    gs_se2_sol_t o;
    uint32_t i;
    gs_real_t l1 = p->fx_l[0], l2 = p->fx_l[1], l3 = p->fx_l[2], c = p->req.c, H, M;
    M = l1 * l1 + l2 * l2;
    H = GS_R(0.5) * (l1 * l1 + l3 * l3 / c);
    for (i = 0u; i < p->s.nsol; ++i) {
        if (gs_fabs(p->s.sol[i].H - H) <= SE2_DUP_REL * gs_max(GS_R(1.0), H)
            && gs_fabs(p->s.sol[i].l0[2] - l3) <= GS_R(1.0e-3) * gs_max(GS_R(1.0), gs_fabs(l3))) { return; }
    }
    memset(&o, 0, sizeof o);
    o.family = 1;
    o.l0[0] = l1; o.l0[1] = l2; o.l0[2] = l3;
    o.H = H; o.M = M; o.c = c; o.cost = H;
    o.regime = M < GS_R(2.0) * H ? GS_SE2_CIRCULATING : GS_SE2_OSCILLATING;
    {
        gs_real_t q = (th_end - wrap_pi(p->req.theta)) / GS_TWO_PI;
        o.branch = se2_trunc(q + (q >= GS_R(0.0) ? GS_R(0.5) : GS_R(-0.5)));
    }
    o.sv = 1; o.sr = 1; o.mp = GS_R(1.0);
    search_add(&p->s, &o);
}

/* One unit: one endpoint evaluation of the Newton shooting. */
static void fixed_step(gs_se2_planner_t *p)
{
    gs_real_t l[3], r[3], d[3], th, h, tol, big, lim;
    int32_t i, ph = p->fx_phase;
    if (p->fx_seed >= GS_SE2_FIXED_SEEDS) { p->s.done = 1; return; }
    if (ph == 0) {
        if (fixed_res(p, p->fx_l, p->fx_r, &th) != GS_OK) { p->fx_seed += 1; fixed_seed(p); return; }
#ifdef GS_REAL_DOUBLE
        tol = GS_R(0.05) * GS_SE2_END_TOL * gs_max(GS_R(1.0), gs_max(gs_fabs(p->req.X), gs_fabs(p->req.Y)));
#else
        tol = GS_R(0.25) * GS_SE2_END_TOL * gs_max(GS_R(1.0), gs_max(gs_fabs(p->req.X), gs_fabs(p->req.Y)));
#endif
        big = gs_max(gs_fabs(p->fx_r[0]), gs_max(gs_fabs(p->fx_r[1]), gs_fabs(p->fx_r[2])));
        if (big <= tol) {
            fixed_accept(p, th);
            p->fx_seed += 1; fixed_seed(p);
            return;
        }
        if (p->fx_iter >= GS_SE2_FIXED_ITER) { p->fx_seed += 1; fixed_seed(p); return; }
        p->fx_phase = 1;
        return;
    }
    /* phases 1..3: Jacobian column ph-1 by a forward difference */
    i = ph - 1;
#ifdef GS_REAL_DOUBLE
    h = GS_R(1.5e-8) * gs_max(GS_R(1.0), gs_fabs(p->fx_l[i]));
#else
    h = GS_R(1.0e-3) * gs_max(GS_R(1.0), gs_fabs(p->fx_l[i]));
#endif
    l[0] = p->fx_l[0]; l[1] = p->fx_l[1]; l[2] = p->fx_l[2];
    l[i] += h;
    if (fixed_res(p, l, r, &th) != GS_OK) { p->fx_seed += 1; fixed_seed(p); return; }
    p->fx_J[0 * 3 + i] = (r[0] - p->fx_r[0]) / h;
    p->fx_J[1 * 3 + i] = (r[1] - p->fx_r[1]) / h;
    p->fx_J[2 * 3 + i] = wrap_pi(r[2] - p->fx_r[2]) / h;
    if (ph < 3) { p->fx_phase = ph + 1; return; }
    if (solve3(p->fx_J, p->fx_r, d) != 0) { p->fx_seed += 1; fixed_seed(p); return; }
    /* damped: the step at most half the costate's size (and at least 1) */
    big = gs_max(gs_fabs(d[0]), gs_max(gs_fabs(d[1]), gs_fabs(d[2])));
    lim = GS_R(0.5) * gs_max(GS_R(1.0), gs_max(gs_fabs(p->fx_l[0]), gs_max(gs_fabs(p->fx_l[1]), gs_fabs(p->fx_l[2]))));
    if (big > lim) { d[0] *= lim / big; d[1] *= lim / big; d[2] *= lim / big; }
    p->fx_l[0] += d[0]; p->fx_l[1] += d[1]; p->fx_l[2] += d[2];
    p->fx_iter += 1;
    p->fx_phase = 0;
}

static gs_status_t finish(gs_se2_planner_t *p, gs_status_t st)
{
    p->status = (int32_t)st;
    p->stage = GS_SE2_STAGE_DONE;
    return st;
}

static void out_single(gs_se2_planner_t *p, const gs_se2_sol_t *o, gs_real_t clr)
{
    memset(&p->out, 0, sizeof p->out);
    p->out.n_found = p->n_found0;
    p->out.n_seg = 1;
    p->out.seg[0] = *o;
    p->out.cost = o->cost;
    p->out.collision_free = 1;
    p->out.clearance = clr;
    p->out.end_err = p->chk_err;
}

/* One unit of planner work; returns GS_PENDING or a final status. */
static gs_status_t planner_unit(gs_se2_planner_t *p)
{
    int ok_end = 0, is_free = 0;
    gs_real_t clr = SE2_BIG, tgt[3], dx, dy, s, c, cost;
    const int32_t ncand = GS_SE2_WP_DIRS * GS_SE2_WP_RADII * GS_SE2_WP_HEADINGS;
    tgt[0] = p->req.X; tgt[1] = p->req.Y; tgt[2] = p->req.theta;
    if (p->stage == GS_SE2_STAGE_SCAN) {
        if (p->req.c != GS_R(0.0)) { fixed_step(p); } else { search_step(&p->s); }
        if (p->s.done != 0) {
            p->n_found0 = p->s.found;
            if (p->s.nsol == 0u) { return finish(p, GS_ERR_NO_FEASIBLE_PLAN); }
            p->stage = GS_SE2_STAGE_CHECK;
            p->ci = 0u; p->ck = 0u;
            p->wp_any = 0;
        }
        return GS_PENDING;
    }
    if (p->stage == GS_SE2_STAGE_CHECK) {
        if (check_step(p, &p->s.sol[p->ci], se2_zero_pose, p->req.T, tgt, &ok_end, &is_free, &clr) == 0) {
            return GS_PENDING;
        }
        if (ok_end && is_free) {
            out_single(p, &p->s.sol[p->ci], clr);
            return finish(p, GS_OK);
        }
        if (ok_end && p->wp_any == 0) { p->wp_any = 1; p->wp_obst = (int32_t)p->clr_obst; }
        p->ci += 1u;
        if (p->ci >= p->s.nsol) {
            if (p->wp_any == 0) { return finish(p, GS_ERR_NO_CONVERGENCE); }
            if (p->req.c != GS_R(0.0)) { return finish(p, GS_ERR_NO_FEASIBLE_PLAN); }  /* no waypoint for fixed c */
            p->stage = GS_SE2_STAGE_WAYPOINT;
            p->wp_idx = 0; p->wp_part = 0;
            p->best_valid = 0;
        }
        return GS_PENDING;
    }
    if (p->stage == GS_SE2_STAGE_WAYPOINT) {
        if (p->wp_idx >= ncand) {
            if (p->best_valid != 0) {
                p->out = p->best;
                p->out.n_found = p->n_found0;
                return finish(p, GS_OK);
            }
            return finish(p, GS_ERR_NO_FEASIBLE_PLAN);
        }
        switch (p->wp_part) {
        case 0:   /* first segment: origin -> waypoint */
            if (waypoint_pose(p, p->wp_idx, p->wp_pose) != 0) { p->wp_idx += 1; return GS_PENDING; }
            search_init(&p->s, p->wp_pose[0], p->wp_pose[1], p->wp_pose[2]);
            p->wp_part = 1;
            return GS_PENDING;
        case 1:
            search_step(&p->s);
            if (p->s.done != 0) {
                if (p->s.nsol == 0u) { p->wp_idx += 1; p->wp_part = 0; }
                else { p->wp_part = 2; p->ci = 0u; p->ck = 0u; }
            }
            return GS_PENDING;
        case 2:
            if (p->best_valid && p->s.sol[p->ci].cost * GS_R(2.0) >= p->best.cost) {
                p->wp_idx += 1; p->wp_part = 0; return GS_PENDING;   /* cannot improve */
            }
            if (check_step(p, &p->s.sol[p->ci], se2_zero_pose, GS_R(0.5) * p->req.T, p->wp_pose,
                           &ok_end, &is_free, &clr) == 0) {
                return GS_PENDING;
            }
            if (ok_end && is_free) {
                p->wp_first = p->s.sol[p->ci];
                p->wp_err1 = p->chk_err;
                p->wp_clr1 = clr;
                p->wp_part = 3;
                return GS_PENDING;
            }
            p->ci += 1u;
            if (p->ci >= p->s.nsol) { p->wp_idx += 1; p->wp_part = 0; }
            return GS_PENDING;
        case 3:   /* second segment: waypoint -> target, in the waypoint frame */
            gs_sincos(p->wp_pose[2], &s, &c);
            dx = p->req.X - p->wp_pose[0];
            dy = p->req.Y - p->wp_pose[1];
            search_init(&p->s, c * dx + s * dy, -s * dx + c * dy, wrap_pi(p->req.theta - p->wp_pose[2]));
            p->wp_part = 4;
            return GS_PENDING;
        case 4:
            search_step(&p->s);
            if (p->s.done != 0) {
                if (p->s.nsol == 0u) { p->wp_idx += 1; p->wp_part = 0; }
                else { p->wp_part = 5; p->ci = 0u; p->ck = 0u; }
            }
            return GS_PENDING;
        default:
            cost = GS_R(2.0) * (p->wp_first.cost + p->s.sol[p->ci].cost);
            if (p->best_valid && cost >= p->best.cost) { p->wp_idx += 1; p->wp_part = 0; return GS_PENDING; }
            tgt[0] = p->s.X; tgt[1] = p->s.Y; tgt[2] = p->s.theta;
            if (check_step(p, &p->s.sol[p->ci], p->wp_pose, GS_R(0.5) * p->req.T, tgt, &ok_end, &is_free, &clr) == 0) {
                return GS_PENDING;
            }
            if (ok_end && is_free) {
                memset(&p->best, 0, sizeof p->best);
                p->best.n_seg = 2;
                p->best.seg[0] = p->wp_first;
                p->best.seg[1] = p->s.sol[p->ci];
                p->best.waypoint[0] = p->wp_pose[0];
                p->best.waypoint[1] = p->wp_pose[1];
                p->best.waypoint[2] = p->wp_pose[2];
                p->best.cost = cost;
                p->best.collision_free = 1;
                p->best.clearance = gs_min(clr, p->wp_clr1);
                p->best.end_err = gs_max(p->chk_err, p->wp_err1);
                p->best_valid = 1;
                p->wp_idx += 1; p->wp_part = 0;
                return GS_PENDING;
            }
            p->ci += 1u;
            if (p->ci >= p->s.nsol) { p->wp_idx += 1; p->wp_part = 0; }
            return GS_PENDING;
        }
    }
    return finish(p, GS_ERR_CONFIG);
}

gs_status_t gs_se2_planner_resume(gs_se2_planner_t *p, uint32_t budget)
{
    uint32_t used = 0u;
    gs_status_t st;
    if (p == 0) { return GS_ERR_NULL; }
    if (p->begun != 1) { return GS_ERR_NOT_INIT; }
    if (p->status != (int32_t)GS_PENDING) { return (gs_status_t)p->status; }
    if (budget == 0u) { return GS_ERR_RANGE; }
    while (used < budget) {
        if (p->work_used >= p->work_cap) { return finish(p, GS_ERR_WORK_CAP); }
        st = planner_unit(p);
        p->work_used += 1u;
        used += 1u;
        if (st != GS_PENDING) { return st; }
    }
    return GS_PENDING;
}

gs_status_t gs_se2_planner_progress(const gs_se2_planner_t *p, gs_se2_progress_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->begun != 1) { return GS_ERR_NOT_INIT; }
    out->work_used = p->work_used;
    out->work_cap = p->work_cap;
    out->stage = p->stage;
    out->roots = p->stage == GS_SE2_STAGE_SCAN ? p->s.found : p->n_found0;
    return GS_OK;
}

gs_status_t gs_se2_planner_result(const gs_se2_planner_t *p, gs_se2_plan_out_t *out)
{
    if (p == 0 || out == 0) { return GS_ERR_NULL; }
    if (p->begun != 1) { return GS_ERR_NOT_INIT; }
    if (p->status != (int32_t)GS_OK) { return (gs_status_t)p->status; }
    *out = p->out;
    return GS_OK;
}

gs_status_t gs_se2_plan(gs_se2_planner_t *p, const gs_se2_plan_req_t *req, gs_se2_plan_out_t *out)
{
    gs_status_t st;
    if (p == 0 || req == 0 || out == 0) { return GS_ERR_NULL; }
    st = gs_se2_planner_begin(p, req);
    if (st != GS_OK) { return st; }
    st = gs_se2_planner_resume(p, p->work_cap + 1u);
    if (st != GS_OK) { return st; }
    return gs_se2_planner_result(p, out);
}

/* ------------------------------------------------------------------ reachable set */
gs_status_t gs_se2_reach_ratio(gs_real_t theta, int32_t k, uint32_t n, gs_real_t *z_out, gs_real_t *ratio_out)
{
    gs_se2_search_t s;
    fe_ctx_t f;
    gs_real_t z, ratio, r, mp;
    int32_t nh;
    uint32_t i;
    gs_status_t st;
    if (z_out == 0 || ratio_out == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(theta)) { return GS_ERR_NONFINITE; }
    if (gs_fabs(theta) > GS_R(1.0e3) || k < 0 || k > GS_SE2_BRANCH_MAX || n < 2u || n > 1024u) { return GS_ERR_RANGE; }
    search_init(&s, GS_R(1.0), GS_R(1.0), wrap_pi(theta));
    for (i = 0u; i < n; ++i) {
        z = GS_SE2_Z_MIN + (GS_SE2_Z_MAX - GS_SE2_Z_MIN) * ((gs_real_t)i / ((gs_real_t)n - GS_R(1.0)));
        st = branch_eval(&s, k, z, &ratio, &nh, &r, &mp, &f);
        if (st != GS_OK) { return st; }   /* circulating branches are never absent */
        z_out[i] = z;
        ratio_out[i] = ratio;
    }
    return GS_OK;
}

/* ------------------------------------------------------------------ unit speed */
gs_status_t gs_se2_unit_eval(const gs_real_t l0[3], gs_real_t t, gs_se2_state_t *out)
{
    gs_ell_jacobi_t jc;
    fe_ctx_t f;
    gs_real_t l1, l2, l3, M, sM, beta, phi0, H, w0, k2, k, s0, c0, u0, u, scd[3], F, D, F0, D0, A, B, phi, om,
        sg, q, gr, sgm, cgm, a, a0, sn0, cn0, dn0, th, sn, cn;
    int32_t n, n0, j;
    gs_status_t st;
    if (l0 == 0 || out == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(l0, 3u) || !gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    l1 = l0[0]; l2 = l0[1]; l3 = l0[2];
    if (gs_fabs(l1) > SE2_LMAX || gs_fabs(l2) > SE2_LMAX || gs_fabs(l3) > SE2_LMAX) { return GS_ERR_RANGE; }
    if (!(t >= GS_R(0.0)) || t > SE2_UNIT_TMAX) { return GS_ERR_TIME; }
    M = l1 * l1 + l2 * l2;
    if (M == GS_R(0.0)) {   /* constant curvature */
        th = l3 * t;
        gs_sincos(GS_R(0.5) * th, &s0, &c0);
        out->X = t * gs_sinc(GS_R(0.5) * th) * c0;
        out->Y = t * gs_sinc(GS_R(0.5) * th) * s0;
        out->theta = th; out->v = GS_R(1.0); out->omega = l3;
        return GS_OK;
    }
    sM = gs_sqrt(M);
    beta = gs_atan2(l2, l1);
    phi0 = wrap_pi(-beta - GS_PI);
    H = GS_R(0.5) * l3 * l3 + l1;
    w0 = gs_sqrt(sM);
    k2 = (H + sM) / (GS_R(2.0) * sM);
    if (!(k2 > GS_R(0.0))) {
        /* at rest in the stable equilibrium (heading opposite the force): a straight line */
        out->X = t; out->Y = GS_R(0.0); out->theta = GS_R(0.0); out->v = GS_R(1.0); out->omega = GS_R(0.0);
        return GS_OK;
    }
    if (k2 < GS_R(1.0)) {
        /* oscillation: sin(phi/2) = k sn(u | k2), phase from phi0 and the sign of phi' */
        k = gs_sqrt(k2);
        gs_sincos(GS_R(0.5) * phi0, &s0, &c0);
        /* sn u0 = sin(phi0/2)/k, cn u0 = l3/(2 k M^1/4) (k^2 cn^2 = (H + sqrt(M) cos phi0)/(2 sqrt(M))
         * = l3^2/(4 sqrt(M)): exact at the turning point l3 = 0) */
        s0 = s0 / k;
        c0 = l3 / (GS_R(2.0) * k * w0);
        a0 = gs_atan2(s0, c0);
        st = fe_init_m(&f, GS_R(1.0) - k2, k2);   /* GS_ERR_RANGE for 1 - k2 < GS_SE2_MP_MIN; m = k^2 exactly */
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        split_pi(a0, &n0, &a);
        st = fe_eval(&f, n0, a, &F0, &D0);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        u0 = F0;
        u = w0 * t + u0;
        st = gs_ell_jacobi_init(&jc, f.mp);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
        st = gs_ell_jacobi(&jc, u, scd);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
        sn = scd[0]; cn = scd[1];
        /* am(u) for E(am u) */
        /* |q| <= GS_ELL_JACOBI_J_MAX: gs_ell_jacobi refused u otherwise (the same u / 2K: jc.K
         * and f.K are both gs_ell_jacobi_init's K of f.mp) */
        q = u / (GS_R(2.0) * f.K);
        j = (int32_t)(q + (q >= GS_R(0.0) ? GS_R(0.5) : GS_R(-0.5)));
        n = j;
        a = gs_atan2((j & 1) != 0 ? -sn : sn, (j & 1) != 0 ? -cn : cn);
        st = fe_eval(&f, n, a, &F, &D);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        /* int cos phi = (2 (E - E0) - (u - u0)) / w0 with E = F - D and F(am u) = u, F0 = u0:
         * t - 2 (D - D0) / w0, free of the cancellation of E against u (docs/derivations.md §10) */
        A = t - GS_R(2.0) * (D - D0) / w0;
        gs_sincos(a0, &sn0, &cn0);   /* am(u0) = a0: cn(u0) = cos a0 */
        B = GS_R(-2.0) * k * (cn - cn0) / w0;
        phi = GS_R(2.0) * asin_r(gs_clamp(k * sn, GS_R(-1.0), GS_R(1.0)));
        om = GS_R(2.0) * k * w0 * cn;
    } else {
        /* rotation: phi/2 = am(v | 1/k2) */
        k = gs_sqrt(k2);
        sg = l3 >= GS_R(0.0) ? GS_R(1.0) : GS_R(-1.0);
        st = fe_init_m(&f, (k2 - GS_R(1.0)) / k2, GS_R(1.0) / k2);   /* GS_ERR_RANGE on the separatrix k2 = 1; m = 1/k^2 without 1 - m' */
        if (st != GS_OK) { return st; }
        split_pi(sg * GS_R(0.5) * phi0, &n0, &a0);
        st = fe_eval(&f, n0, a0, &F0, &D0);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        u0 = F0;
        u = k * w0 * t + u0;
        st = gs_ell_jacobi_init(&jc, f.mp);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-10 */
        st = gs_ell_jacobi(&jc, u, scd);
        if (st != GS_OK) { return st; }
        /* |q| <= GS_ELL_JACOBI_J_MAX: gs_ell_jacobi refused u otherwise (the same u / 2K: jc.K
         * and f.K are both gs_ell_jacobi_init's K of f.mp) */
        q = u / (GS_R(2.0) * f.K);
        j = (int32_t)(q + (q >= GS_R(0.0) ? GS_R(0.5) : GS_R(-0.5)));
        n = j;
        a = gs_atan2((j & 1) != 0 ? -scd[0] : scd[0], (j & 1) != 0 ? -scd[1] : scd[1]);
        st = fe_eval(&f, n, a, &F, &D);
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-11 */
        /* int cos phi = ((1 - 2k^2)(u - u0) + 2k^2 (E - E0)) / (k w0) with E - E0 = (u - u0) - (D - D0)
         * (F(am u) = u, F0 = u0) and u - u0 = k w0 t: t - 2 k (D - D0) / w0. The two terms of the
         * first form are each k^2 times the result (k^2 up to 1e33): their rounding errors, not
         * the path, were left (docs/derivations.md §10) */
        A = t - GS_R(2.0) * k * (D - D0) / w0;
        gs_sincos(a0, &sn0, &cn0);
        dn0 = gs_sqrt(cn0 * cn0 + f.mp * sn0 * sn0);
        /* dn - dn0 = m (sn0^2 - sn^2) / (dn + dn0) (dn^2 = 1 - m sn^2, m = 1/k^2): the
         * difference of two numbers near 1 would leave its rounding times 2k / w0 */
        B = -sg * GS_R(2.0) * (k * f.m) * ((sn0 - scd[0]) * (sn0 + scd[0]) / (scd[2] + dn0)) / w0;
        phi = sg * GS_R(2.0) * ((gs_real_t)n * GS_PI + a);
        om = sg * GS_R(2.0) * k * w0 * scd[2];
    }
    gr = beta + GS_PI;
    gs_sincos(gr, &sgm, &cgm);
    (void)dn0;
    {
        /* checked before it is written: *out untouched on error */
        gs_se2_state_t o;
        o.X = cgm * A - sgm * B;
        o.Y = sgm * A + cgm * B;
        o.theta = phi - phi0;
        o.v = GS_R(1.0);
        o.omega = om;
        if (!gs_isfinite(o.X) || !gs_isfinite(o.Y)) { return GS_ERR_NONFINITE; } /* GCOVR_EXCL_BR_LINE COV-100 */
        if (!gs_isfinite(o.theta) || !gs_isfinite(o.omega)) { return GS_ERR_NONFINITE; } /* GCOVR_EXCL_BR_LINE COV-15 */
        *out = o;
    }
    return GS_OK;
}
