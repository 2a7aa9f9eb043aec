/* Asymmetric free rigid body (asym.h): docs/derivations.md §9. */
#include "geoslew/asym.h"
#include "asym_internal.h"
#include "inertia.h"
#include "quat_inline.h"

/* ---- compensated (double-gs_real_t) helpers for the energy terms (init only) -------------
 * e_x, e_y, e_z are differences of products of four inputs; near the separatrix e_y is a
 * tiny difference of O(1) terms, so they are formed in twice the working precision by
 * Dekker's exact product (Veltkamp split) and Knuth's two-sum: no fma and no double type,
 * so float32 targets need no soft-double library. Exact-rounding arithmetic is required
 * (the builds use -std=c11, so no contraction into fused multiply-adds). */
typedef struct { gs_real_t hi, lo; } gsa_dd_t;

#ifdef GS_REAL_DOUBLE
#define GSA_SPLIT 134217729.0 /* 2^27 + 1 */
#else
#define GSA_SPLIT 4097.0f     /* 2^12 + 1 */
#endif

static gsa_dd_t dd_two_sum(gs_real_t a, gs_real_t b)
{
    gsa_dd_t r;
    gs_real_t s = a + b, bb = s - a;
    r.hi = s;
    r.lo = (a - (s - bb)) + (b - bb);
    return r;
}

static gsa_dd_t dd_prod(gs_real_t a, gs_real_t b)
{
    gsa_dd_t r;
    gs_real_t ca = GSA_SPLIT * a, cb = GSA_SPLIT * b;
    gs_real_t ah = ca - (ca - a), al = a - ah, bh = cb - (cb - b), bl = b - bh;
    r.hi = a * b;
    r.lo = ((ah * bh - r.hi) + ah * bl + al * bh) + al * bl;
    return r;
}

static gsa_dd_t dd_mul(gsa_dd_t a, gsa_dd_t b)
{
    gsa_dd_t p = dd_prod(a.hi, b.hi);
    p.lo += a.hi * b.lo + a.lo * b.hi;
    return dd_two_sum(p.hi, p.lo);
}

static gsa_dd_t dd_add(gsa_dd_t a, gsa_dd_t b)
{
    gsa_dd_t s = dd_two_sum(a.hi, b.hi);
    s.lo += a.lo + b.lo;
    return dd_two_sum(s.hi, s.lo);
}

/* J (Ja - Jb) w^2 in double working precision. */
static gsa_dd_t dd_term(gs_real_t J, gs_real_t Ja, gs_real_t Jb, gs_real_t w)
{
    gsa_dd_t d = dd_two_sum(Ja, -Jb);
    gsa_dd_t jd = dd_prod(J, d.hi);
    jd.lo += J * d.lo;
    return dd_mul(jd, dd_prod(w, w));
}

static gs_real_t dd_val(gsa_dd_t a) { return a.hi + a.lo; }

/* Unit quaternion q with R(q) = R (row-major, proper rotation), Shepperd's method. */
static void gsa_quat_from_dcm(const gs_real_t R[9], gs_real_t q[4])
{
    gs_real_t tr = R[0] + R[4] + R[8], s;
    if (tr > GS_R(0.0)) {
        s = GS_R(2.0) * gs_sqrt(tr + GS_R(1.0));
        q[0] = GS_R(0.25) * s; q[1] = (R[7] - R[5]) / s; q[2] = (R[2] - R[6]) / s; q[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        s = GS_R(2.0) * gs_sqrt(GS_R(1.0) + R[0] - R[4] - R[8]);
        q[0] = (R[7] - R[5]) / s; q[1] = GS_R(0.25) * s; q[2] = (R[1] + R[3]) / s; q[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        s = GS_R(2.0) * gs_sqrt(GS_R(1.0) + R[4] - R[0] - R[8]);
        q[0] = (R[2] - R[6]) / s; q[1] = (R[1] + R[3]) / s; q[2] = GS_R(0.25) * s; q[3] = (R[5] + R[7]) / s;
    } else {
        s = GS_R(2.0) * gs_sqrt(GS_R(1.0) + R[8] - R[0] - R[4]);
        q[0] = (R[3] - R[1]) / s; q[1] = (R[2] + R[6]) / s; q[2] = (R[5] + R[7]) / s; q[3] = GS_R(0.25) * s;
    }
}

/* Parity of the permutation (i0, i1, i2) of (0, 1, 2): +1 even, -1 odd. */
static gs_real_t perm_sign(int32_t i0, int32_t i1, int32_t i2)
{
    (void)i2;
    if ((i0 == 0 && i1 == 1) || (i0 == 1 && i1 == 2) || (i0 == 2 && i1 == 0)) { return GS_R(1.0); }
    return GS_R(-1.0);
}

/* Precession integral P(r) = r (1 - Pi/K) - (n/3) sn^3 RJ(cn^2, dn^2, 1, 1 + n sn^2);
 * sc = {sin, cos} of r pi/(2K) selects the Fourier path when a->n_four > 0. GS_OK with *out
 * set (a table or the linear term), or GS_PENDING with the RJ started in *rj (then
 * gsa_pint_end after it converged), or an error. */
static gs_status_t gsa_pint_start(const gs_asym_t *a, gs_real_t r, const gs_real_t scd[3], const gs_real_t *sc,
                                  gs_ell_rj_run_t *rj, gs_real_t *out)
{
    gs_real_t s2;
    gs_status_t st;
    if (a->n_four > 0 && sc != 0) { /* GCOVR_EXCL_BR_LINE COV-26 */
        /* Clenshaw: sum b_k sin(k th), th = pi r/K = 2x: sin th = 2 s c, cos th = c^2 - s^2 */
        gs_real_t c2 = GS_R(2.0) * (sc[1] * sc[1] - sc[0] * sc[0]), y1 = GS_R(0.0), y2 = GS_R(0.0), y0;
        int32_t k;
        for (k = a->n_four - 1; k >= 0; --k) {
            y0 = a->four_b[k] + c2 * y1 - y2;
            y2 = y1;
            y1 = y0;
        }
        *out = y1 * GS_R(2.0) * sc[0] * sc[1];
        return GS_OK;
    }
    if (a->n_herm > 0) {
        /* cubic Hermite on the table of G = P - r p_slope (odd: interpolate at |r|) */
        const gs_real_t ar = gs_fabs(r);
        gs_real_t x = ar * a->herm_inv_h, tt, g;
        int32_t k;
        if (!(x >= GS_R(0.0))) { x = GS_R(0.0); }                       /* NaN too */ /* GCOVR_EXCL_BR_LINE COV-26 */
        if (!(x <= (gs_real_t)a->n_herm)) { x = (gs_real_t)a->n_herm; }  /* |r| <= K + rounding */
        k = (int32_t)x;
        if (k >= a->n_herm) { k = a->n_herm - 1; }
        tt = x - (gs_real_t)k;
        {
            const gs_real_t t2 = tt * tt, t3 = t2 * tt;
            const gs_real_t h01 = GS_R(3.0) * t2 - GS_R(2.0) * t3;
            g = a->herm_g[k] + h01 * (a->herm_g[k + 1] - a->herm_g[k])
                + (t3 - GS_R(2.0) * t2 + tt) * a->herm_d[k] + (t3 - t2) * a->herm_d[k + 1];
        }
        *out = r * a->p_slope + ((r < GS_R(0.0)) ? -g : g);
        return GS_OK;
    }
    if (a->rj_c[1] == GS_R(0.0) || scd[0] == GS_R(0.0)) { *out = r * a->p_slope; return GS_OK; }
    s2 = scd[0] * scd[0];
    rj->state = 0;
    st = gs_ell_rj_start(rj, scd[1] * scd[1], scd[2] * scd[2], GS_R(1.0), GS_R(1.0) + a->rj_c[1] * s2,
                         a->rj_c[2] * s2 * s2 * s2);
    return (st == GS_OK) ? GS_PENDING : st;
}

/* P(r) from the converged RJ of gsa_pint_start (sn = sn r). */
static gs_status_t gsa_pint_end(const gs_asym_t *a, gs_real_t r, gs_real_t sn, const gs_ell_rj_run_t *rj,
                                gs_real_t *out)
{
    gs_real_t v, s2 = sn * sn;
    gs_status_t st = gs_ell_rj_end(rj, &v);
    if (st != GS_OK) { return st; }
    *out = r * a->p_slope - a->rj_c[0] * s2 * sn * v;
    return GS_OK;
}

/* u = lam t + u0 reduced: r = u - 2K j (split 2K), |r| <= K (+ rounding). */
static void gsa_reduce(const gs_asym_t *a, gs_real_t u, gs_real_t *r, int32_t *j)
{
    gs_real_t jr = u / (a->k2_hi + a->k2_lo);
    int32_t jj = (int32_t)(jr + ((jr >= GS_R(0.0)) ? GS_R(0.5) : GS_R(-0.5)));
    gs_real_t fj = (gs_real_t)jj;
    *r = (u - fj * a->k2_hi) - fj * a->k2_lo;
    *j = jj;
}

/* First piece of a sample at t (validated): the reduced phase, sn cn dn and the Landen
 * phase, then P by a table (GS_OK, e->stage 2) or its RJ started (GS_PENDING, e->stage 1). */
static gs_status_t gsa_ev_phase(const gs_asym_t *a, gs_asym_run_t *e, gs_real_t t)
{
    gs_status_t st;
    e->stage = 0;
    e->t = t;
    gsa_reduce(a, a->lam * t + a->u0, &e->r, &e->j);
    st = gs_ell_jacobi_phase(&a->jc, e->r, e->scd, e->sc);
    if (st != GS_OK) { return st; }
    st = gsa_pint_start(a, e->r, e->scd, e->sc, &e->rj, &e->pr);
    if (st == GS_PENDING) { e->stage = 1; }
    if (st == GS_OK) { e->stage = 2; }
    return st;
}

/* The attitude's first half from e (t, r, j, scd, sc, pr): the body rate, the momentum in
 * the triad, the nutation and precession half angles (into e). */
static void gsa_ev_tail1(const gs_asym_t *a, gs_asym_run_t *e)
{
    gs_real_t ww[3], ch, sh, er, ei, k;
    const gs_real_t *scd = e->scd;
    gs_real_t *nt = e->nt;
    const gs_real_t t = e->t, pr = e->pr;
    const int32_t j = e->j;
    int32_t i;
    k = ((j & 1) != 0) ? GS_R(-1.0) : GS_R(1.0);
    ww[0] = a->amp[0] * scd[1] * k;
    ww[1] = a->amp[1] * scd[0] * k;
    ww[2] = a->amp[2] * scd[2];
    for (i = 0; i < 3; ++i) {
        e->w[a->w_axis[i]] = a->w_sign[i] * ww[i];
        nt[i] = a->jn[i] * ww[a->t_axis[i]];
    }
    gs_sincos_fast(GS_R(0.5) * (a->omega * t + a->kappa * (pr - a->p0)), &sh, &ch); /* |.| <= GS_PHASE_MAX */
    if (a->pole == 0) {
        gs_real_t st_ = gs_sqrt(nt[0] * nt[0] + nt[1] * nt[1]);
        gs_real_t den = gs_sqrt(GS_R(2.0) * st_ * (st_ + nt[1]));
        er = (st_ + nt[1]) / den;
        ei = nt[0] / den;
    } else {
        /* e^{i pi/4} (-i)^j (c_a - i s_a) E_delta: the half angle of atan2(n_a, n_b) */
        gs_real_t sn = scd[0], cn = scd[1]; /* sn r, cn r */
        gs_real_t ca = gs_sqrt(GS_R(0.5) * (GS_R(1.0) + cn));
        gs_real_t sa = sn / (GS_R(2.0) * ca);
        gs_real_t wr = GS_R(1.0) + a->eps * (cn * cn - sn * sn);
        gs_real_t wi = a->eps * GS_R(2.0) * sn * cn;
        gs_real_t aw = gs_sqrt(wr * wr + wi * wi);
        gs_real_t den = gs_sqrt(GS_R(2.0) * aw * (aw + wr));
        gs_real_t dr = (aw + wr) / den, di = wi / den;
        gs_real_t zr = ca * dr + sa * di, zi = ca * di - sa * dr, tr;
        switch (j & 3) {
        case 1: tr = zr; zr = zi; zi = -tr; break;
        case 2: zr = -zr; zi = -zi; break;
        case 3: tr = zr; zr = -zi; zi = tr; break;
        default: break;
        }
        er = GS_R(0.70710678118654752) * (zr - zi);
        ei = GS_R(0.70710678118654752) * (zr + zi);
    }
    e->hz[0] = er; e->hz[1] = ei; e->hz[2] = sh; e->hz[3] = ch;
}

/* The attitude's second half: q_HB(t) from e's first half. */
static void gsa_ev_tail2(const gs_asym_t *a, const gs_asym_run_t *e, gs_real_t q_hb[4])
{
    gs_real_t cc, ss, c, qt[4];
    const gs_real_t *nt = e->nt;
    const gs_real_t er = e->hz[0], ei = e->hz[1], sh = e->hz[2], ch = e->hz[3];
    cc = ch * er - sh * ei;
    ss = ch * ei + sh * er;
    c = gs_sqrt(GS_R(0.5) * (GS_R(1.0) + nt[2]));
    qt[0] = cc * c;
    qt[1] = (cc * nt[1] + ss * nt[0]) / (GS_R(2.0) * c);
    qt[2] = (ss * nt[1] - cc * nt[0]) / (GS_R(2.0) * c);
    qt[3] = ss * c;
    gsq_mul(qt, a->q_e, q_hb);
}

/* Both halves: q_HB(t) and the body rate. */
static void gsa_ev_tail(const gs_asym_t *a, gs_asym_run_t *e, gs_real_t q_hb[4], gs_real_t w[3])
{
    gsa_ev_tail1(a, e);
    gsa_ev_tail2(a, e, q_hb);
    w[0] = e->w[0]; w[1] = e->w[1]; w[2] = e->w[2];
}

/* q_HB(t) and the body rate for the elliptic closed form at once; t validated. */
static gs_status_t gsa_eval_asym(const gs_asym_t *a, gs_real_t t, gs_real_t q_hb[4], gs_real_t w[3])
{
    gs_asym_run_t e;
    gs_status_t st = gsa_ev_phase(a, &e, t);
    if (st == GS_PENDING) {
        st = gs_ell_rj_next(&e.rj, GS_ELL_DUP_MAX);
        if (st == GS_OK) { st = gsa_pint_end(a, e.r, e.scd[0], &e.rj, &e.pr); }
    }
    if (st != GS_OK) { return st; }
    gsa_ev_tail(a, &e, q_hb, w);
    return GS_OK;
}

/* Staged set-up of the elliptic closed form (asym_internal.h gsa_init_begin/next). Each
 * stage is a bounded piece of the one-shot set-up, in its order, on values kept in *a, so
 * the result is the same bit for bit (gsa_init_begin: validation, momentum, energy, kind).
 * Every Carlson RJ is started by a stage, duplicated GSA_RJ_CHUNK steps a call by the RJ
 * stage, and taken by the stage in a->ini_next (docs/derivations.md §16):
 *   FIRST  the work frame and the energy term e_y (compensated)
 *   EZ     the energy term e_z
 *   EX     the energy term e_x, m and m', the checks
 *   LANDEN the Landen chain and K, the amplitudes; then (same call) POLE: pole, triad, n;
 *          Pi/K's RJ started
 *   ELL    the initial phase u0 (one RF), once that RJ converged
 *   POLE2  Pi/K, Omega, kappa, the frame; sn cn dn and the Landen phase at u0 (kept in a->ev)
 *   FSAMP  one sample of P for the sine transform (GS_ASYM_FOURIER_N - 1 of them, an RJ
 *          each, taken by FSAMP2: in the RJ's converging call, as HERM2 and P0B)
 *   FTAB   GSA_TAB_CHUNK entries of the sine table
 *   FCOEF  GSA_COEF_CHUNK Fourier coefficients, then the convergence verdict
 *   HERM   one Hermite node (float builds, when the Fourier path is not kept; its RJ taken by
 *          HERM2)
 *   P0     P at u0 (a table, or its RJ taken by P0B)
 *   FIN    q_HB(0) from the kept sample at u0, q_ih, the phase limit, the finite checks */
#define GSA_ST_DONE 0
#define GSA_ST_FIRST 1
#define GSA_ST_ELL 2
#define GSA_ST_FSAMP 4
#define GSA_ST_FTAB 5
#define GSA_ST_FCOEF 6
#define GSA_ST_HERM 7
#define GSA_ST_P0 8
#define GSA_ST_FIN 9
#define GSA_ST_EZ 10
#define GSA_ST_EX 11
#define GSA_ST_RJ 12
#define GSA_ST_POLE2 13
#define GSA_ST_FSAMP2 14
#define GSA_ST_HERM2 15
#define GSA_ST_P0B 16
#define GSA_ST_LANDEN 17
#define GSA_TAB_CHUNK 8
#define GSA_COEF_CHUNK 3

/* Work-frame inertias (scaled by js, a power of two) and rates of the motion. */
static void gsa_work_of(const gs_real_t J[3], const gs_real_t w0[3], gs_real_t js, const int32_t ax[3],
                        const gs_real_t sg[3], gs_real_t Jw[3], gs_real_t ww[3])
{
    int32_t i;
    for (i = 0; i < 3; ++i) {
        Jw[i] = js * J[ax[i]];
        ww[i] = sg[i] * w0[ax[i]];
    }
}

/* The same for the motion in set-up (w_axis / w_sign set by the first stage). */
static void gsa_work(const gs_asym_t *a, gs_real_t Jw[3], gs_real_t ww[3])
{
    gsa_work_of(a->cfg.J, a->cfg.w0, a->ini_js, a->w_axis, a->w_sign, Jw, ww);
}

/* The work frame (w_axis, w_sign) and e_y = Jx (Jx - Jy) wx^2 + Jz (Jz - Jy) wz^2 (the same
 * in either frame) of inertias J scaled by js. */
static gs_real_t gsa_frame(const gs_real_t J[3], const gs_real_t w0[3], gs_real_t js, int32_t ax[3], gs_real_t sg[3])
{
    gs_real_t g, dA, dB, dC;
    int32_t iA = 0, iB = 1, iC = 2, i;
    /* sort A < B < C (stable), as gsa_init_core */
    if (J[iB] < J[iA]) { i = iA; iA = iB; iB = i; }
    if (J[iC] < J[iB]) { i = iB; iB = iC; iC = i; }
    if (J[iB] < J[iA]) { i = iA; iA = iB; iB = i; }
    dA = js * J[iA]; dB = js * J[iB]; dC = js * J[iC];
    g = dd_val(dd_add(dd_term(dA, dA, dB, w0[iA]), dd_term(dC, dC, dB, w0[iC])));
    if (g > GS_R(0.0)) { ax[0] = iA; ax[1] = iB; ax[2] = iC; } else { ax[0] = iC; ax[1] = iB; ax[2] = iA; }
    sg[0] = GS_R(1.0); sg[1] = perm_sign(ax[0], ax[1], ax[2]); sg[2] = GS_R(1.0);
    return g;
}

/* e_z and e_x of the work frame (compensated). */
static gs_real_t gsa_term_ez(const gs_real_t Jw[3], const gs_real_t ww[3])
{
    return dd_val(dd_add(dd_term(Jw[0], Jw[2], Jw[0], ww[0]), dd_term(Jw[1], Jw[2], Jw[1], ww[1])));
}

static gs_real_t gsa_term_ex(const gs_real_t Jw[3], const gs_real_t ww[3])
{
    return dd_val(dd_add(dd_term(Jw[1], Jw[1], Jw[0], ww[1]), dd_term(Jw[2], Jw[2], Jw[0], ww[2])));
}

#ifdef GS_REAL_DOUBLE
#define GSA_LAM2_MIN 2.2250738585072014e-308   /* smallest normal double */
#else
#define GSA_LAM2_MIN 1.17549435e-38f           /* smallest normal float */
#endif

/* lambda^2 = (J_z - J_y) e_x / (J_x J_y J_z) of the work frame. */
static gs_real_t gsa_lam2(const gs_real_t Jw[3], gs_real_t ex)
{
    return (Jw[2] - Jw[1]) * ex / (Jw[0] * Jw[1] * Jw[2]);
}

/* m and m' from the energy terms; GS_ERR_RANGE for (J_z - J_y) e_x <= 0 (energy terms
 * underflowed), lambda^2 below the smallest normal number, m' <= 0 (the exact
 * separatrix) or m' < GS_ELL_ARG_MIN. */
static gs_status_t gsa_param(const gs_real_t Jw[3], gs_real_t ey, gs_real_t ez, gs_real_t ex, gs_real_t *m_out,
                             gs_real_t *mc_out)
{
    gs_real_t m, mc;
    if (!((Jw[2] - Jw[1]) * ex > GS_R(0.0))) { return GS_ERR_RANGE; }
    /* lambda^2 of LANDEN (the same expression) a normal number: below it lambda has lost
     * its digits, and at 0 kappa = k_lambda / lambda is not finite (bodies of large J with
     * rates near the floor, ~1e-17 rad/s at J ~ 1e5 in float) */
    if (!(gsa_lam2(Jw, ex) >= GSA_LAM2_MIN)) { return GS_ERR_RANGE; }
    m = (Jw[1] - Jw[0]) * ez / ((Jw[2] - Jw[1]) * ex);
    mc = (Jw[2] - Jw[0]) * ey / ((Jw[2] - Jw[1]) * ex);
    if (!(mc > GS_R(0.0))) { return GS_ERR_RANGE; } /* the exact separatrix */
    /* m' below the smallest Carlson argument: Pi/K's RJ(0, m', 1, 1 + n) (POLE, n > 0 for
     * such m') would refuse it; refused here, before any instance is written */
    if (mc < GS_ELL_ARG_MIN) { return GS_ERR_RANGE; }
    if (mc > GS_R(1.0)) { mc = GS_R(1.0); }
    if (m < GS_R(0.0)) { m = GS_R(0.0); } /* GCOVR_EXCL_BR_LINE COV-26 */
    *m_out = m;
    *mc_out = mc;
    return GS_OK;
}

/* Start an RJ of the set-up: GS_PENDING with the RJ stage next (then stage `next`). */
static gs_status_t gsa_rj_then(gs_asym_t *a, gs_status_t st, int32_t next)
{
    if (st != GS_PENDING) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    a->ini_next = next;
    a->ini_stage = GSA_ST_RJ;
    return GS_PENDING;
}

static gs_status_t gsa_stage_rj(gs_asym_t *a);

/* As gsa_rj_then, with the RJ's first GSA_RJ_CHUNK duplication steps in the same call (for
 * P0, light enough; not FSAMP or HERM: their Jacobi sample at r_j is not). */
static gs_status_t gsa_rj_then_now(gs_asym_t *a, gs_status_t st, int32_t next)
{
    if (st != GS_PENDING) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    a->ini_next = next;
    a->ini_stage = GSA_ST_RJ;
    return gsa_stage_rj(a);
}

/* RJ: GSA_RJ_CHUNK duplication steps of the set-up's RJ in a->ev.rj. */
static gs_status_t gsa_stage_fsamp2(gs_asym_t *a);
static gs_status_t gsa_stage_p0b(gs_asym_t *a);
#ifndef GS_REAL_DOUBLE
static gs_status_t gsa_stage_herm2(gs_asym_t *a);
#endif

static gs_status_t gsa_stage_rj(gs_asym_t *a)
{
    gs_status_t st = gs_ell_rj_next(&a->ev.rj, GSA_RJ_CHUNK);
    if (st != GS_OK) { return st; }
    a->ini_stage = a->ini_next;
    /* the light continuations (the RJ's value taken, a few operations) in the same call */
    if (a->ini_next == GSA_ST_FSAMP2) { return gsa_stage_fsamp2(a); }
    if (a->ini_next == GSA_ST_P0B) { return gsa_stage_p0b(a); }
#ifndef GS_REAL_DOUBLE
    if (a->ini_next == GSA_ST_HERM2) { return gsa_stage_herm2(a); }
#endif
    return GS_PENDING;
}

/* FIRST: the work frame and e_y. */
static gs_status_t gsa_stage_first(gs_asym_t *a)
{
    a->ini_g = gsa_frame(a->cfg.J, a->cfg.w0, a->ini_js, a->w_axis, a->w_sign);
    a->ini_stage = GSA_ST_EZ;
    return GS_PENDING;
}

/* EZ: e_z in the work frame. */
static gs_status_t gsa_stage_ez(gs_asym_t *a)
{
    gs_real_t Jw[3], ww[3];
    gsa_work(a, Jw, ww);
    a->ini_ez = gsa_term_ez(Jw, ww);
    a->ini_stage = GSA_ST_EX;
    return GS_PENDING;
}

/* EX: e_x, m and m'. */
static gs_status_t gsa_stage_ex(gs_asym_t *a)
{
    gs_real_t Jw[3], ww[3], ex, m = GS_R(0.0), mc = GS_R(0.0);
    gs_status_t st;
    gsa_work(a, Jw, ww);
    ex = gsa_term_ex(Jw, ww);
    st = gsa_param(Jw, a->ini_g, a->ini_ez, ex, &m, &mc);
    if (st != GS_OK) { return st; }
    a->ini_ex = ex; a->ini_m = m;
    a->mc = mc;     /* m' until the Landen chain (LANDEN; then the chain's, FIN) */
    a->ini_stage = GSA_ST_LANDEN;
    return GS_PENDING;
}

static gs_status_t gsa_stage_pole(gs_asym_t *a);

/* LANDEN: the Landen chain and K; the amplitudes and lambda; then POLE. */
static gs_status_t gsa_stage_landen(gs_asym_t *a)
{
    gs_real_t Jw[3], ww[3], ax, ay, az, lam2, lam, s, ex, ez;
    gs_status_t st;
    st = gs_ell_jacobi_init(&a->jc, a->mc);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-26 */
    if (!(a->jc.mc > GS_R(0.0))) { return GS_ERR_RANGE; } /* m' underflowed to 0 in gs_real_t */ /* GCOVR_EXCL_BR_LINE COV-26 */
    ex = a->ini_ex; ez = a->ini_ez;
    gsa_work(a, Jw, ww);
    ax = gs_sqrt(ez / (Jw[0] * (Jw[2] - Jw[0])));
    ay = gs_sqrt(ez / (Jw[1] * (Jw[2] - Jw[1])));
    az = gs_sqrt(ex / (Jw[2] * (Jw[2] - Jw[0])));
    lam2 = gsa_lam2(Jw, ex);
    lam = gs_sqrt(gs_fabs(lam2));
    if (Jw[2] < Jw[1]) { lam = -lam; }
    s = (ww[2] >= GS_R(0.0)) ? GS_R(1.0) : GS_R(-1.0);
    a->amp[0] = ax; a->amp[1] = s * ay; a->amp[2] = s * az;
    a->lam = lam;
    a->mc = GS_R(1.0);
    return gsa_stage_pole(a);   /* light enough for the same call */
}

/* ELL: the initial phase u0 from X = cn u0, Y = sn u0: F = |Y| RF(X^2, 1 - m Y^2, 1). */
static gs_status_t gsa_stage_ell(gs_asym_t *a)
{
    gs_real_t Jw[3], ww[3], ax, ay, s, X, Y, F, rf, K;
    gs_status_t st;
    K = a->jc.K;
    gsa_work(a, Jw, ww);
    s = (ww[2] >= GS_R(0.0)) ? GS_R(1.0) : GS_R(-1.0);
    ax = a->amp[0]; ay = s * a->amp[1];
    if (ax > GS_R(0.0) && ay > GS_R(0.0)) {
        X = gs_clamp(ww[0] / ax, GS_R(-1.0), GS_R(1.0));
        Y = gs_clamp(s * ww[1] / ay, GS_R(-1.0), GS_R(1.0));
    } else {
        X = GS_R(1.0); Y = GS_R(0.0);
    }
    st = gs_ell_rf(X * X, X * X + a->jc.mc * Y * Y, GS_R(1.0), &rf);
    F = (st == GS_OK) ? gs_fabs(Y) * rf : K; /* RF out of range only at X = 0: u0 = +-K */
    if (F > K) { F = K; }
    if (X >= GS_R(0.0)) { a->u0 = (Y >= GS_R(0.0)) ? F : -F; }
    else { a->u0 = (Y >= GS_R(0.0)) ? (GS_R(2.0) * K - F) : -(GS_R(2.0) * K - F); }
    a->k2_hi = GS_R(2.0) * K;
    a->k2_lo = GS_R(0.0); /* 2K = pi/agm is itself rounded once: nothing to carry */
    a->ini_stage = GSA_ST_POLE2;
    return GS_PENDING;
}

/* POLE: pole and triad, n; the RJ of Pi/K started. */
static gs_status_t gsa_stage_pole(gs_asym_t *a)
{
    gs_real_t Jw[3], ww[3], nx, nz, n, klam, M, s;
    const gs_real_t ex = a->ini_ex, ez = a->ini_ez, m = a->ini_m;
    gsa_work(a, Jw, ww);
    s = (ww[2] >= GS_R(0.0)) ? GS_R(1.0) : GS_R(-1.0);
    M = a->h * a->ini_js;   /* |J w| of the scaled inertias */
    nx = Jw[0] * ez / (Jw[2] * ex);
    nz = Jw[2] * (Jw[1] - Jw[0]) / (Jw[0] * (Jw[2] - Jw[1]));
    if (nx < GS_R(1.0)) {
        a->pole = 0; n = nx;
        a->t_axis[0] = 1; a->t_axis[1] = 2; a->t_axis[2] = 0;
        a->t_sign[0] = s; a->t_sign[1] = s; a->t_sign[2] = GS_R(1.0);
        klam = -M * (Jw[2] - Jw[0]) / (Jw[0] * Jw[2]);
    } else {
        a->pole = 2; n = nz;
        a->t_axis[0] = 0; a->t_axis[1] = 1; a->t_axis[2] = 2;
        a->t_sign[0] = GS_R(1.0); a->t_sign[1] = s; a->t_sign[2] = s;
        klam = M * (Jw[2] - Jw[0]) / (Jw[0] * Jw[2]);
    }
    if (n < GS_R(0.0)) { n = GS_R(0.0); } /* GCOVR_EXCL_BR_LINE COV-26 */
    a->rj_c[0] = n / GS_R(3.0);
    a->rj_c[1] = n;
    a->rj_c[2] = n * (GS_R(1.0) + n) * (n + m);
    a->kappa = klam / a->lam;
    a->ini_stage = GSA_ST_ELL;
    if (n > GS_R(0.0)) {
        gs_status_t st = gs_ell_rj_start(&a->ev.rj, GS_R(0.0), a->jc.mc, GS_R(1.0), GS_R(1.0) + n, a->rj_c[2]);
        return gsa_rj_then(a, (st == GS_OK) ? GS_PENDING : st, GSA_ST_ELL); /* GCOVR_EXCL_BR_LINE COV-81 */
    }
    return GS_PENDING;
}

/* POLE2: Pi/K, Omega, the frame, the phase at u0. */
static gs_status_t gsa_stage_pole2(gs_asym_t *a)
{
    gs_real_t Jw[3], ww[3], rj, pic, R[9], s, ax, ay, M;
    gs_status_t st;
    int32_t i;
    const gs_real_t K = a->jc.K;
    gsa_work(a, Jw, ww);
    s = (ww[2] >= GS_R(0.0)) ? GS_R(1.0) : GS_R(-1.0);
    ax = a->amp[0]; ay = s * a->amp[1];
    M = a->h * a->ini_js;
    if (a->rj_c[1] > GS_R(0.0)) {
        st = gs_ell_rj_end(&a->ev.rj, &rj);
        a->ev.rj.state = 0;
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
        pic = K - a->rj_c[0] * rj;
        a->p_slope = a->rj_c[0] * rj / K; /* = 1 - Pi/K without the cancellation */
    } else {
        pic = K;
        a->p_slope = GS_R(0.0);
    }
    /* Omega = M/J_p + kappa lambda Pi/K, rearranged without cancellation (the two terms
     * nearly cancel for bodies close to symmetric about the pole's partner axis):
     * pole x: (M/Jx)(1 - Pi/K) + (M/Jz) Pi/K; pole z: (M/Jz)(1 - Pi/K) + (M/Jx) Pi/K */
    a->omega = (a->pole == 0) ? (M / Jw[0]) * a->p_slope + (M / Jw[2]) * (pic / K)
                              : (M / Jw[2]) * a->p_slope + (M / Jw[0]) * (pic / K);
    for (i = 0; i < 3; ++i) {
        a->jn[i] = a->t_sign[i] * (Jw[a->t_axis[i]] / M);
    }
    a->eps = ((Jw[0] * ax) - (Jw[1] * ay)) / ((Jw[0] * ax) + (Jw[1] * ay));
    /* body -> triad: row k is triad axis k in body components */
    for (i = 0; i < 9; ++i) { R[i] = GS_R(0.0); }
    for (i = 0; i < 3; ++i) {
        int32_t wk = a->t_axis[i];
        R[3 * i + a->w_axis[wk]] = a->t_sign[i] * a->w_sign[wk];
    }
    gsa_quat_from_dcm(R, a->q_e);
    /* the sample at u0 (P0, FIN), kept in a->ev: the phase of t = 0 */
    a->ev.t = GS_R(0.0);
    gsa_reduce(a, a->u0, &a->ev.r, &a->ev.j);
    st = gs_ell_jacobi_phase(&a->jc, a->ev.r, a->ev.scd, a->ev.sc);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    a->n_four = 0;
    /* the tables: none without them or for n = 0 (P is the linear term only) */
    a->ini_k = 1;
    a->ini_stage = (a->ini_fourier != 0 && a->rj_c[1] != GS_R(0.0)) ? GSA_ST_FSAMP : GSA_ST_P0;
    return GS_PENDING;
}

/* FSAMP: P at r_j = j K/N for the sine transform (j = ini_k); its RJ taken by FSAMP2. */
static gs_status_t gsa_stage_fsamp(gs_asym_t *a)
{
    gs_real_t scd[3];
    gs_status_t st;
    const int32_t j = a->ini_k;
    const gs_real_t r = a->jc.K * (gs_real_t)j / (gs_real_t)GS_ASYM_FOURIER_N;
    if (j == 1) { a->ini_pj[0] = GS_R(0.0); }
    st = gs_ell_jacobi_reduced(&a->jc, r, scd);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    a->ini_tail = scd[0];   /* sn r_j until FSAMP2 */
    a->ev.rj.state = 0;
    st = gsa_pint_start(a, r, scd, 0, &a->ev.rj, &a->ini_pj[j]);
    if (st == GS_OK) { return gsa_stage_fsamp2(a); } /* GCOVR_EXCL_BR_LINE COV-80 */
    return gsa_rj_then(a, st, GSA_ST_FSAMP2);
}

/* FSAMP2: the sample's RJ taken (if it had one); the next sample or the sine table. */
static gs_status_t gsa_stage_fsamp2(gs_asym_t *a)
{
    gs_status_t st;
    const int32_t j = a->ini_k;
    const gs_real_t r = a->jc.K * (gs_real_t)j / (gs_real_t)GS_ASYM_FOURIER_N;
    if (a->ev.rj.state == 2) { /* GCOVR_EXCL_BR_LINE COV-80 */
        st = gsa_pint_end(a, r, a->ini_tail, &a->ev.rj, &a->ini_pj[j]);
        a->ev.rj.state = 0;
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    }
    a->ini_stage = GSA_ST_FSAMP;
    if (j + 1 < GS_ASYM_FOURIER_N) { a->ini_k = j + 1; } else { a->ini_k = 0; a->ini_stage = GSA_ST_FTAB; }
    return GS_PENDING;
}

/* FTAB: sin(pi j/N) for j = ini_k .. ini_k + GSA_TAB_CHUNK - 1 of the 2N entries. */
static gs_status_t gsa_stage_ftab(gs_asym_t *a)
{
    gs_real_t c;
    int32_t j, end = a->ini_k + GSA_TAB_CHUNK;
    if (end > 2 * GS_ASYM_FOURIER_N) { end = 2 * GS_ASYM_FOURIER_N; } /* GCOVR_EXCL_BR_LINE COV-23 */
    for (j = a->ini_k; j < end; ++j) {
        gs_sincos(GS_PI * (gs_real_t)j / (gs_real_t)GS_ASYM_FOURIER_N, &a->ini_sn[j], &c);
    }
    a->ini_k = end;
    if (end >= 2 * GS_ASYM_FOURIER_N) { a->ini_k = 1; a->ini_stage = GSA_ST_FCOEF; }
    return GS_PENDING;
}

/* FCOEF: b_k of P(r) = sum b_k sin(k pi r/K), k = ini_k .. + GSA_COEF_CHUNK - 1; after the
 * last, the Fourier path is kept (a->n_four > 0) only when the last coefficients show
 * convergence, else the Hermite table follows (float builds). */
static gs_status_t gsa_stage_fcoef(gs_asym_t *a)
{
    gs_real_t b;
    int32_t j, k, end;
    if (a->ini_k == 1) {
        /* the samples carry rounding of relative size eps (as the RJ path's P does): the
         * coefficients are resolved down to that floor, so the tolerance is the larger of
         * GS_ASYM_FOURIER_TOL and 16 eps |kappa| max|P| */
        gs_real_t pmax = GS_R(0.0);
#ifdef GS_REAL_DOUBLE
        const gs_real_t eps = 2.220446049250313e-16;
#else
        const gs_real_t eps = 1.1920929e-7f;
#endif
        for (j = 1; j < GS_ASYM_FOURIER_N; ++j) { pmax = gs_max(pmax, gs_fabs(a->ini_pj[j])); }
        a->ini_tol = gs_max(GS_ASYM_FOURIER_TOL, GS_R(16.0) * eps * gs_fabs(a->kappa) * pmax);
        a->ini_nt = 0;
        a->ini_tail = GS_R(0.0);
    }
    end = a->ini_k + GSA_COEF_CHUNK;
    if (end > GS_ASYM_FOURIER_N) { end = GS_ASYM_FOURIER_N; } /* GCOVR_EXCL_BR_LINE COV-23 */
    for (k = a->ini_k; k < end; ++k) {
        b = GS_R(0.0);
        for (j = 1; j < GS_ASYM_FOURIER_N; ++j) {
            b += a->ini_pj[j] * a->ini_sn[(k * j) % (2 * GS_ASYM_FOURIER_N)];
        }
        b *= GS_R(2.0) / (gs_real_t)GS_ASYM_FOURIER_N;
        a->four_b[k - 1] = b;
        if (gs_fabs(a->kappa * b) > GS_R(0.25) * a->ini_tol) { a->ini_nt = k; }
        if (k >= GS_ASYM_FOURIER_N - 2) { a->ini_tail += gs_fabs(a->kappa * b); }
    }
    a->ini_k = end;
    if (end < GS_ASYM_FOURIER_N) { return GS_PENDING; }
    if (a->ini_tail < a->ini_tol && a->ini_nt < GS_ASYM_FOURIER_N - 2) {
        a->n_four = (a->ini_nt > 0) ? a->ini_nt : 1;
    }
    a->ini_k = 0;
#ifdef GS_REAL_DOUBLE
    a->ini_stage = GSA_ST_P0;
#else
    a->ini_stage = (a->n_four == 0) ? GSA_ST_HERM : GSA_ST_P0;
#endif
    return GS_PENDING;
}

#ifndef GS_REAL_DOUBLE
/* HERM: the Hermite node k = ini_k of G(r) = P(r) - r p_slope at r_k = k K/N
 * (N = GS_ASYM_HERM_N; one RJ each here, taken by HERM2, none per sample; asym.h
 * GS_ASYM_HERM_N), for the float builds when the Fourier path is not taken. */
static gs_status_t gsa_stage_herm(gs_asym_t *a)
{
    const int32_t nn = (int32_t)GS_ASYM_HERM_N, k = a->ini_k;
    const gs_real_t h = a->jc.K / (gs_real_t)nn;
    const gs_real_t r = (k == nn) ? a->jc.K : h * (gs_real_t)k;
    gs_real_t scd[3];
    gs_status_t st;
    st = gs_ell_jacobi_reduced(&a->jc, r, scd);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    a->ini_tail = scd[0];   /* sn r_k until HERM2 */
    a->ev.rj.state = 0;
    st = gsa_pint_start(a, r, scd, 0, &a->ev.rj, &a->ev.pr);
    a->ini_stage = GSA_ST_HERM2;
    if (st == GS_OK) { return GS_PENDING; }
    return gsa_rj_then(a, st, GSA_ST_HERM2);
}

/* HERM2: the node's value and derivative; after the last, the table's checks. */
static gs_status_t gsa_stage_herm2(gs_asym_t *a)
{
    const int32_t nn = (int32_t)GS_ASYM_HERM_N, k = a->ini_k;
    const gs_real_t h = a->jc.K / (gs_real_t)nn;
    const gs_real_t r = (k == nn) ? a->jc.K : h * (gs_real_t)k;
    gs_real_t pr = a->ev.pr, s2;
    gs_status_t st;
    if (a->ev.rj.state == 2) {
        st = gsa_pint_end(a, r, a->ini_tail, &a->ev.rj, &pr);
        a->ev.rj.state = 0;
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    }
    s2 = a->ini_tail * a->ini_tail;
    a->herm_g[k] = pr - r * a->p_slope;
    a->herm_d[k] = -h * a->rj_c[1] * s2 / (GS_R(1.0) + a->rj_c[1] * s2);
    a->ini_k = k + 1;
    a->ini_stage = GSA_ST_HERM;
    if (k + 1 <= nn) { return GS_PENDING; }
    /* no finiteness check of the table: its entries are finite by construction (P from a
     * converged RJ that gs_ell_rj_end checked finite, or r p_slope; 0 <= r <= K), and every
     * sample interpolating it is checked by gsa_put_sample */
    a->herm_inv_h = (gs_real_t)nn / a->jc.K;
    a->n_herm = nn;
    a->ini_stage = GSA_ST_P0;
    return GS_PENDING;
}
#endif

/* P0: P at the initial phase (the tables, when built, are used; else its RJ, taken by P0B). */
static gs_status_t gsa_stage_p0(gs_asym_t *a)
{
    gs_status_t st;
    a->p0 = GS_R(0.0);
    a->ev.rj.state = 0;
    st = gsa_pint_start(a, a->ev.r, a->ev.scd, a->ev.sc, &a->ev.rj, &a->ev.pr);
    a->ini_stage = GSA_ST_P0B;
    if (st == GS_OK) { return GS_PENDING; }
    return gsa_rj_then_now(a, st, GSA_ST_P0B);
}

/* P0B: P at u0 kept (a->p0, a->ev.pr). */
static gs_status_t gsa_stage_p0b(gs_asym_t *a)
{
    gs_status_t st;
    if (a->ev.rj.state == 2) {
        st = gsa_pint_end(a, a->ev.r, a->ev.scd[0], &a->ev.rj, &a->ev.pr);
        a->ev.rj.state = 0;
        if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-81 */
    }
    a->p0 = a->ev.pr;
    a->ini_stage = GSA_ST_FIN;
    return GS_PENDING;
}

/* FIN: q_ih = q_i (x) q_HB(0)*, the phase limit, the finite checks. q_HB(0) is the sample
 * at u = lam 0 + u0: the kept phase of u0 and P(u0) = p0 when that is the same reduced
 * phase (always but for a signed zero), else sampled afresh (as gsa_eval_asym). */
static gs_status_t gsa_stage_fin(gs_asym_t *a)
{
    gs_real_t q_hb0[4], w_tmp[3], r;
    int32_t j;
    gs_status_t st = GS_OK;
    gsa_reduce(a, a->lam * GS_R(0.0) + a->u0, &r, &j);
    if (!(r == a->ev.r && j == a->ev.j && r != GS_R(0.0))) { /* GCOVR_EXCL_BR_LINE COV-71 */
        /* afresh, as gsa_eval_asym, on a->ev (no copy on the stack) */
        st = gsa_ev_phase(a, &a->ev, GS_R(0.0));
        if (st == GS_PENDING) { /* GCOVR_EXCL_BR_LINE COV-71 */
            st = gs_ell_rj_next(&a->ev.rj, GS_ELL_DUP_MAX); /* GCOVR_EXCL_LINE COV-71 */
            if (st == GS_OK) { st = gsa_pint_end(a, a->ev.r, a->ev.scd[0], &a->ev.rj, &a->ev.pr); } /* GCOVR_EXCL_LINE COV-71 */
        }
    }
    if (st == GS_OK) { /* GCOVR_EXCL_BR_LINE COV-71 */
        a->ev.t = GS_R(0.0);
        gsa_ev_tail(a, &a->ev, q_hb0, w_tmp);
    }
    a->ev.stage = 0;
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-71 */
    gsq_conj(q_hb0, q_hb0);
    gsq_mul(a->cfg.q_i, q_hb0, a->q_ih);
    a->mc = a->jc.mc;
    {
        gs_real_t rate = gs_max(gs_fabs(a->lam), gs_fabs(a->omega));
        a->t_max = GS_PHASE_MAX / gs_max(rate, GS_R(1.0e-12));
    }
    if (!gs_all_finite(a->q_ih, 4u) || !gs_isfinite(a->omega) || !gs_isfinite(a->kappa) || /* GCOVR_EXCL_BR_LINE COV-82 */
        !gs_isfinite(a->u0) || !gs_isfinite(a->p0)) { /* GCOVR_EXCL_BR_LINE COV-82 */
        return GS_ERR_NONFINITE; /* GCOVR_EXCL_LINE COV-82 */
    }
    a->ini_stage = GSA_ST_DONE;
    return GS_OK;
}

/* The request checked and classified without writing any instance (gsa_check): the
 * validated request, |J w|, the energy, the kind, the sorted axes and the J scale. */
typedef struct {
    gs_asym_cfg_t cfg;     /* q_i re-normalised */
    gs_real_t h, energy;
    gs_real_t js;          /* power of two: js max J <= GSA_J_TOP (elliptic set-up) */
    int32_t kind, isym;    /* isym: the symmetry axis of kind AXISYM */
} gsa_pre_t;

/* The elliptic set-up forms products of up to three inertias and two rates (lambda^2's
 * J_x J_y J_z, (J_z - J_y) e_x): it runs on J scaled by a power of two js (exact, so the
 * result is the same bit for bit as unscaled whenever neither overflows nor underflows)
 * with js max J <= GSA_J_TOP = 2^20, so those products stay below 2^60 GS_RATE_MAX^2
 * (docs/derivations.md §9, "Scaling of the inertias"). The momentum M of the set-up is
 * h js; everything else it derives is a ratio of homogeneous terms of equal degree in J. */
#define GSA_J_TOP GS_R(1048576.0)          /* 2^20 */
#define GSA_J_STEP GS_R(1.52587890625e-5)  /* 2^-16 */
#ifdef GS_REAL_DOUBLE
#define GSA_J_STEPS 64   /* 2^1024 2^(-16 64) <= 2^20 */
#else
#define GSA_J_STEPS 7    /* 2^128 2^(-16 7) <= 2^20 */
#endif

static gs_real_t gsa_j_scale(const gs_real_t J[3])
{
    gs_real_t x = gs_max(J[0], gs_max(J[1], J[2])), js = GS_R(1.0);
    int32_t i;
    for (i = 0; i < GSA_J_STEPS; ++i) {
        if (x > GSA_J_TOP) { x *= GSA_J_STEP; js *= GSA_J_STEP; }
    }
    return js;
}

/* The natural-frame request of the axisymmetric family about body axis isym (cyclic, so a
 * proper frame): its axes n_axis, the body -> natural frame q_e and the natural cfg. */
static void gsa_axisym_cfg(const gs_asym_cfg_t *cfg, int32_t isym, int32_t n_axis[3], gs_real_t q_e[4],
                           gs_natural_cfg_t *nc)
{
    gs_real_t R[9], qc[4];
    const int32_t o1 = (isym + 1) % 3, o2 = (isym + 2) % 3;
    int32_t i;
    n_axis[0] = isym; n_axis[1] = o1; n_axis[2] = o2;
    for (i = 0; i < 9; ++i) { R[i] = GS_R(0.0); }
    for (i = 0; i < 3; ++i) { R[3 * i + n_axis[i]] = GS_R(1.0); }
    gsa_quat_from_dcm(R, q_e);
    nc->J1 = cfg->J[isym];
    nc->Js = GS_R(0.5) * (cfg->J[o1] + cfg->J[o2]);
    nc->w0[0] = cfg->w0[isym]; nc->w0[1] = cfg->w0[o1]; nc->w0[2] = cfg->w0[o2];
    gsq_conj(q_e, qc);
    gsq_mul(cfg->q_i, qc, nc->q_i);
}

/* Validate and classify the request (every check of gs_asym_init's documented statuses
 * but the set-up's own, see gsa_check); nothing written but *p. */
static gs_status_t gsa_classify(const gs_asym_cfg_t *cfg_in, gsa_pre_t *p)
{
    const gs_asym_cfg_t *cfg = &p->cfg;
    gs_status_t st;
    int32_t iA, iB, iC, nz, i;
    p->cfg = *cfg_in;           /* cfg_in may lie inside the instance */
    if (!gs_all_finite(cfg->w0, 3u)) { return GS_ERR_NONFINITE; }
    st = gsi_check_principal(cfg->J);
    if (st != GS_OK) { return st; }
    if (!gsv_rates_ok(cfg->w0)) { return GS_ERR_RANGE; }
    st = gsq_check_unit(cfg_in->q_i, p->cfg.q_i);
    if (st != GS_OK) { return st; }
    {
        /* |J w| scaled by its largest component: the squares underflow for tiny momenta
         * (h = 0 or 6 % low in float for |J w| ~ 1e-23) */
        gs_real_t h2 = GS_R(0.0), e2 = GS_R(0.0), hw[3], hm = GS_R(0.0);
        for (i = 0; i < 3; ++i) {
            hw[i] = cfg->J[i] * cfg->w0[i];
            hm = gs_max(hm, gs_fabs(hw[i]));
            e2 += hw[i] * cfg->w0[i];
        }
        if (hm > GS_R(0.0) && gs_isfinite(hm)) {
            for (i = 0; i < 3; ++i) { h2 += (hw[i] / hm) * (hw[i] / hm); }
            p->h = hm * gs_sqrt(h2);
        } else {
            p->h = hm;
        }
        p->energy = GS_R(0.5) * e2;
    }
    if (!gs_isfinite(p->h) || !gs_isfinite(p->energy)) { return GS_ERR_NONFINITE; }
    p->js = GS_R(1.0);
    p->isym = 0;
    /* sort A < B < C (stable) */
    iA = 0; iB = 1; iC = 2;
    if (cfg->J[iB] < cfg->J[iA]) { i = iA; iA = iB; iB = i; }
    if (cfg->J[iC] < cfg->J[iB]) { i = iB; iB = iC; iC = i; }
    if (cfg->J[iB] < cfg->J[iA]) { i = iA; iA = iB; iB = i; }
    nz = 0;
    for (i = 0; i < 3; ++i) { if (cfg->w0[i] != GS_R(0.0)) { ++nz; } }
    if (nz <= 1) {
        p->kind = GS_ASYM_KIND_SPIN;
    } else if (cfg->J[iB] - cfg->J[iA] <= GS_ASYM_AXI_TOL * cfg->J[iB] ||
               cfg->J[iC] - cfg->J[iB] <= GS_ASYM_AXI_TOL * cfg->J[iB]) {
        p->kind = GS_ASYM_KIND_AXISYM;
        p->isym = (cfg->J[iC] - cfg->J[iB] <= GS_ASYM_AXI_TOL * cfg->J[iB]) ? iA : iC;
    } else {
        p->kind = GS_ASYM_KIND_ASYM;
        p->js = gsa_j_scale(cfg->J);
        /* energy terms of size (h js)^2 GS_ASYM_AXI_TOL would underflow below the floor */
        if (!(p->h * p->js >= GS_ASYM_H_MIN)) { return GS_ERR_RANGE; }
    }
    return GS_OK;
}

/* gsa_classify and, for the axisymmetric family and the elliptic form, the checks that their
 * set-up makes: the natural motion's init (on a local) and the energy terms and m' (stages
 * FIRST, EZ, EX on locals). GS_OK here means gsa_init_inplace gets to its elliptic kernels
 * with a valid request. Nothing written but *p. */
static gs_status_t gsa_check(const gs_asym_cfg_t *cfg, gsa_pre_t *p)
{
    gs_status_t st = gsa_classify(cfg, p);
    if (st != GS_OK) { return st; }
    if (p->kind == GS_ASYM_KIND_AXISYM) {
        gs_natural_cfg_t nc;
        gs_natural_t nat;
        int32_t n_axis[3];
        gs_real_t q_e[4];
        gsa_axisym_cfg(&p->cfg, p->isym, n_axis, q_e, &nc);
        st = gs_natural_init(&nat, &nc);
    } else if (p->kind == GS_ASYM_KIND_ASYM) {
        gs_real_t Jw[3], ww[3], sg[3], ey, ez, ex, m, mc;
        int32_t ax[3];
        ey = gsa_frame(p->cfg.J, p->cfg.w0, p->js, ax, sg);
        gsa_work_of(p->cfg.J, p->cfg.w0, p->js, ax, sg, Jw, ww);
        ez = gsa_term_ez(Jw, ww);
        ex = gsa_term_ex(Jw, ww);
        st = gsa_param(Jw, ey, ez, ex, &m, &mc);
    } else {
        st = GS_OK;
    }
    return st;
}

gs_status_t gs_asym_init(gs_asym_t *a, const gs_asym_cfg_t *cfg)
{
    return gsa_init_opt(a, cfg, 1);
}

/* Validate first (gsa_check: every status a request can cause), then set up in the caller's
 * instance: no gs_asym_t copy on the stack (Cortex-M3 stack, README issue 10). */
gs_status_t gsa_init_opt(gs_asym_t *a, const gs_asym_cfg_t *cfg, int32_t fourier)
{
    gsa_pre_t p;
    gs_status_t st;
    if (a == 0 || cfg == 0) { return GS_ERR_NULL; }
    st = gsa_check(cfg, &p);
    if (st != GS_OK) { return st; }
    return gsa_init_inplace(a, cfg, fourier);
}

static gs_status_t gsa_init_core(gs_asym_t *a, const gs_asym_cfg_t *cfg_in, int32_t fourier);

gs_status_t gsa_init_inplace(gs_asym_t *a, const gs_asym_cfg_t *cfg, int32_t fourier)
{
    gs_status_t st;
    uint32_t i;
    if (a == 0 || cfg == 0) { return GS_ERR_NULL; } /* GCOVR_EXCL_BR_LINE COV-24 */
    st = gsa_init_begin(a, cfg, fourier);
    for (i = 0u; st == GS_PENDING && i < GSA_INIT_STAGES_MAX; ++i) { st = gsa_init_next(a); } /* GCOVR_EXCL_BR_LINE COV-25 */
    if (st == GS_PENDING) { st = GS_ERR_NO_CONVERGENCE; a->kind = -1; a->t_max = GS_R(0.0); } /* not reached */ /* GCOVR_EXCL_BR_LINE COV-25 */
    return st;
}

gs_status_t gsa_init_begin(gs_asym_t *a, const gs_asym_cfg_t *cfg, int32_t fourier)
{
    gs_status_t st;
    if (a == 0 || cfg == 0) { return GS_ERR_NULL; } /* GCOVR_EXCL_BR_LINE COV-24 */
    st = gsa_init_core(a, cfg, fourier);
    if (st != GS_OK && st != GS_PENDING) { a->kind = -1; a->t_max = GS_R(0.0); a->ini_stage = GSA_ST_DONE; } /* not initialised: gs_asym_eval refuses it */
    return st;
}

gs_status_t gsa_init_next(gs_asym_t *a)
{
    gs_status_t st;
    if (a == 0) { return GS_ERR_NULL; } /* GCOVR_EXCL_BR_LINE COV-24 */
    switch (a->ini_stage) { /* GCOVR_EXCL_BR_LINE COV-24 */
    case GSA_ST_FIRST: st = gsa_stage_first(a); break;
    case GSA_ST_EZ: st = gsa_stage_ez(a); break;
    case GSA_ST_EX: st = gsa_stage_ex(a); break;
    case GSA_ST_LANDEN: st = gsa_stage_landen(a); break;
    case GSA_ST_ELL: st = gsa_stage_ell(a); break;
    case GSA_ST_POLE2: st = gsa_stage_pole2(a); break;
    case GSA_ST_RJ: st = gsa_stage_rj(a); break;
    case GSA_ST_FSAMP: st = gsa_stage_fsamp(a); break;
    case GSA_ST_FTAB: st = gsa_stage_ftab(a); break;
    case GSA_ST_FCOEF: st = gsa_stage_fcoef(a); break;
#ifndef GS_REAL_DOUBLE
    case GSA_ST_HERM: st = gsa_stage_herm(a); break;
    case GSA_ST_HERM2: st = gsa_stage_herm2(a); break;
#endif
    case GSA_ST_P0: st = gsa_stage_p0(a); break;
    case GSA_ST_P0B: st = gsa_stage_p0b(a); break;
    case GSA_ST_FIN: st = gsa_stage_fin(a); break;
    default: return (a->kind >= 0 && a->t_max > GS_R(0.0)) ? GS_OK : GS_ERR_NOT_INIT; /* GCOVR_EXCL_LINE COV-24 */
    }
    if (st != GS_OK && st != GS_PENDING) { a->kind = -1; a->t_max = GS_R(0.0); a->ini_stage = GSA_ST_DONE; }
    return st;
}

static gs_status_t gsa_init_core(gs_asym_t *a, const gs_asym_cfg_t *cfg_in, int32_t fourier)
{
    gsa_pre_t p;
    gs_status_t st;
    if (a == 0 || cfg_in == 0) { return GS_ERR_NULL; } /* GCOVR_EXCL_BR_LINE COV-24 */
    st = gsa_classify(cfg_in, &p);
    if (st != GS_OK) { return st; }
    memset(a, 0, sizeof *a);
    a->cfg = p.cfg;
    a->h = p.h;
    a->energy = p.energy;
    a->kind = p.kind;
    a->mc = GS_R(1.0);
    a->ini_js = p.js;
    if (p.kind == GS_ASYM_KIND_SPIN) {
        gs_real_t wn = gs_sqrt(gsv_dot(a->cfg.w0, a->cfg.w0));
        a->t_max = GS_PHASE_MAX / gs_max(wn, GS_R(1.0e-6));
    } else if (p.kind == GS_ASYM_KIND_AXISYM) {
        gs_natural_cfg_t nc;
        int32_t i;
        gsa_axisym_cfg(&a->cfg, p.isym, a->n_axis, a->q_e, &nc);
        for (i = 0; i < 3; ++i) { a->n_sign[i] = GS_R(1.0); }
        st = gs_natural_init(&a->nat, &nc);
        if (st != GS_OK) { return st; }
        a->t_max = a->nat.motion.t_max;
    } else {
        a->ini_fourier = fourier;
        a->ini_stage = GSA_ST_FIRST;   /* GS_PENDING: the stages follow */
        return GS_PENDING;
    }
    return GS_OK;
}

/* The checks of a sample request shared by gs_asym_eval and gsa_eval_begin: an initialised
 * motion (kind, h, t_max) and a finite t in [0, t_max]. */
static gs_status_t gsa_check_sample(const gs_asym_t *a, gs_real_t t)
{
    if (a->kind < GS_ASYM_KIND_ASYM || a->kind > GS_ASYM_KIND_AXISYM || a->h < GS_R(0.0) ||
        !(a->t_max > GS_R(0.0))) {
        return GS_ERR_NOT_INIT;
    }
    if (!gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    if (t < GS_R(0.0) || t > a->t_max) { return GS_ERR_TIME; }
    return GS_OK;
}

/* The output check shared by gs_asym_eval and gsa_eval_next: qo, wo finite, then copied to
 * q, w (either may be 0); on GS_ERR_NONFINITE q, w are untouched. */
static gs_status_t gsa_put_sample(const gs_real_t qo[4], const gs_real_t wo[3], gs_real_t q[4], gs_real_t w[3])
{
    if (!gs_all_finite(qo, 4u) || !gs_all_finite(wo, 3u)) { return GS_ERR_NONFINITE; }
    if (q != 0) { gs_copy(qo, q, 4u); }
    if (w != 0) { gs_copy(wo, w, 3u); }
    return GS_OK;
}

gs_status_t gs_asym_eval(const gs_asym_t *a, gs_real_t t, gs_real_t q[4], gs_real_t w[3])
{
    gs_real_t qo[4], wo[3], qh[4];
    gs_status_t st;
    int32_t i;
    if (a == 0) { return GS_ERR_NULL; }
    st = gsa_check_sample(a, t);
    if (st != GS_OK) { return st; }
    if (a->kind == GS_ASYM_KIND_SPIN) {
        gs_real_t v[3];
        for (i = 0; i < 3; ++i) { v[i] = a->cfg.w0[i] * t; wo[i] = a->cfg.w0[i]; }
        gsq_exp(v, qh);
        gsq_mul(a->cfg.q_i, qh, qo);
    } else if (a->kind == GS_ASYM_KIND_AXISYM) {
        gs_real_t wn[3];
        st = gs_natural_eval(&a->nat, t, qh, wn);
        if (st != GS_OK) { return st; }
        gsq_mul(qh, a->q_e, qo);
        for (i = 0; i < 3; ++i) { wo[a->n_axis[i]] = a->n_sign[i] * wn[i]; }
    } else {
        st = gsa_eval_asym(a, t, qh, wo);
        if (st != GS_OK) { return st; }
        gsq_mul(a->q_ih, qh, qo);
    }
    return gsa_put_sample(qo, wo, q, w);
}

/* Staged sample (asym_internal.h): the pieces of gs_asym_eval's elliptic path one a call. */
gs_status_t gsa_eval_begin(const gs_asym_t *a, gs_asym_run_t *e, gs_real_t t)
{
    gs_status_t st;
    if (a == 0 || e == 0) { return GS_ERR_NULL; } /* GCOVR_EXCL_BR_LINE COV-70 */
    e->stage = 0;
    st = gsa_check_sample(a, t);
    if (st != GS_OK) { return st; }
    if (a->kind != GS_ASYM_KIND_ASYM) {
        e->t = t;
        e->stage = 3;   /* the spin and axisymmetric samples are cheap: at once, next call */
        return GS_PENDING;
    }
    st = gsa_ev_phase(a, e, t);
    if (st == GS_OK) { st = GS_PENDING; }   /* the attitude next call */
    if (st != GS_PENDING) { e->stage = 0; }
    return st;
}

gs_status_t gsa_eval_next(const gs_asym_t *a, gs_asym_run_t *e, gs_real_t q[4], gs_real_t w[3])
{
    gs_real_t qh[4], wo[3], qo[4];
    gs_status_t st;
    if (a == 0 || e == 0) { return GS_ERR_NULL; } /* GCOVR_EXCL_BR_LINE COV-70 */
    if (e->stage == 3) {
        e->stage = 0;
        return gs_asym_eval(a, e->t, q, w);
    }
    if (e->stage == 1) {
        st = gs_ell_rj_next(&e->rj, GSA_RJ_CHUNK);
        if (st == GS_OK) { st = gsa_pint_end(a, e->r, e->scd[0], &e->rj, &e->pr); }
        if (st == GS_OK) { e->stage = 2; return GS_PENDING; }
        if (st != GS_PENDING) { e->stage = 0; }
        return st;
    }
    if (e->stage == 2) {
        gsa_ev_tail1(a, e);
        e->stage = 4;
        return GS_PENDING;
    }
    if (e->stage != 4) { return GS_ERR_NOT_INIT; }
    e->stage = 0;
    gsa_ev_tail2(a, e, qh);
    gs_copy(e->w, wo, 3u);
    gsq_mul(a->q_ih, qh, qo);
    return gsa_put_sample(qo, wo, q, w);
}
