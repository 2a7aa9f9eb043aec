/* Elliptic kernels of the math layer (elliptic.h): AGM, K from m', Jacobi sn/cn/dn by
 * descending Landen (Numerical Recipes' sncndn scheme, with the chain precomputed and a
 * tiny-argument guard), Carlson RF/RD/RC/RJ by duplication (Carlson 1995). */
#include "geoslew/elliptic.h"
#include "geoslew/gsmath.h"

#ifdef GS_REAL_DOUBLE
#define GS_ELL_AGM_TOL 1.0e-8
/* Carlson tolerance r = 1e-16: Q factors (3r)^(-1/6), (r/4)^(-1/6), (3r)^(-1/8) */
#define GS_ELL_QF_RF 4.0548e2
#define GS_ELL_QF_RJ 7.9370e2
#define GS_ELL_QF_RC 8.9795e1
/* |e| below which RC(1, 1+e) is its series to e^5 (error < e^6/13 < 1e-19) */
#define GS_ELL_RC_SERIES 1.0e-3
#else
#define GS_ELL_AGM_TOL 3.0e-4f
/* r = 1e-8 */
#define GS_ELL_QF_RF 1.7818e1f
#define GS_ELL_QF_RJ 2.5119e1f
#define GS_ELL_QF_RC 8.7358e0f
#define GS_ELL_RC_SERIES 2.0e-2f /* float: series to e^5, error < e^6/13 < 5e-12 */
#endif

static int ell_arg_ok(gs_real_t x)
{
    return x >= GS_R(0.0) && x <= GS_ELL_ARG_MAX;
}

gs_status_t gs_ell_agm(gs_real_t a, gs_real_t b, gs_real_t *out)
{
    gs_real_t aw = a, bw = b; /* working copies (MISRA 17.8) */
    int32_t i;
    gs_real_t c;
    if (out == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(aw) || !gs_isfinite(bw)) { return GS_ERR_NONFINITE; }
    if (!ell_arg_ok(aw) || !ell_arg_ok(bw)) { return GS_ERR_RANGE; }
    if (aw == GS_R(0.0) || bw == GS_R(0.0)) { *out = GS_R(0.0); return GS_OK; }
    for (i = 0; i < GS_ELL_LANDEN_MAX; ++i) {
        c = GS_R(0.5) * (aw + bw);
        /* (or the means are adjacent numbers, as among subnormals: no step can move them) */
        if (gs_fabs(aw - bw) <= GS_ELL_AGM_TOL * gs_max(aw, bw) || c == aw || c == bw) {
            *out = c;
            return GS_OK;
        }
        bw = gs_sqrt(aw) * gs_sqrt(bw); /* not sqrt(a b): the product underflows for subnormal a, b */
        aw = c;
    }
    return GS_ERR_NO_CONVERGENCE;
}

gs_status_t gs_ell_jacobi_init(gs_ell_jacobi_t *jc, gs_real_t mc)
{
    gs_ell_jacobi_t t;
    int32_t i;
    gs_real_t a, b, b2, c;
    if (jc == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(mc)) { return GS_ERR_NONFINITE; }
    if (!(mc >= GS_R(0.0)) || mc > GS_R(1.0)) { return GS_ERR_RANGE; }
    memset(&t, 0, sizeof t);
    t.mc = mc;
    t.m = GS_R(1.0) - mc;
    t.ready = 1;
    if (mc == GS_R(0.0)) {
        *jc = t; /* separatrix: steps = 0, K = agm = 0 */
        return GS_OK;
    }
    a = GS_R(1.0);
    b2 = mc;
    for (i = 0; i < GS_ELL_LANDEN_MAX; ++i) { /* GCOVR_EXCL_BR_LINE COV-21 */
        b = gs_sqrt(b2);
        t.em[i] = a;
        t.en[i] = b;
        c = GS_R(0.5) * (a + b);
        if (gs_fabs(a - b) <= GS_ELL_AGM_TOL * a) {
            t.steps = i + 1;
            t.agm = c;
            t.K = GS_R(0.5) * GS_PI / c;
            if (!gs_isfinite(t.K)) { return GS_ERR_RANGE; } /* GCOVR_EXCL_BR_LINE COV-21 */
            *jc = t;
            return GS_OK;
        }
        b2 = a * b;
        a = c;
    }
    return GS_ERR_RANGE; /* not reached: the smallest m' converges within the cap */ /* GCOVR_EXCL_LINE COV-3 */
}

gs_status_t gs_ell_kc(gs_real_t mc, gs_real_t *out)
{
    gs_ell_jacobi_t jc;
    gs_status_t st;
    if (out == 0) { return GS_ERR_NULL; }
    st = gs_ell_jacobi_init(&jc, mc);
    if (st != GS_OK) { return st; }
    if (jc.steps == 0) { return GS_ERR_RANGE; }
    *out = jc.K;
    return GS_OK;
}

/* sn, cn, dn for a validated argument inside the documented reduced range; sc (may be 0)
 * gets sin, cos of the Landen phase r agm = r pi/(2K) (not on the separatrix). */
static void ell_jacobi_core(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3], gs_real_t *sc)
{
    gs_real_t u, s, co, a, c, dn, b, ar;
    int32_t i;
    ar = gs_fabs(r);
    if (jc->steps == 0) {
        /* separatrix m = 1: sn = tanh r, cn = dn = sech r = 2 e^-|r| / (1 + e^-2|r|) */
        gs_real_t e = gs_exp(-ar);
        out[0] = gs_tanh(r);
        out[1] = GS_R(2.0) * e / (GS_R(1.0) + e * e);
        out[2] = out[1];
        return;
    }
    if (ar < GS_ELL_TINY_U) {
        gs_real_t r2 = r * r;
        if (sc != 0) {
            u = r * jc->agm;
            sc[0] = u;
            sc[1] = GS_R(1.0) - GS_R(0.5) * u * u;
        }
        out[0] = r;
        out[1] = GS_R(1.0) - GS_R(0.5) * r2;
        out[2] = GS_R(1.0) - GS_R(0.5) * jc->m * r2;
        return;
    }
    u = r * jc->agm;
    gs_sincos_fast(u, &s, &co); /* |u| <= 1.0625 pi/2 */
    if (sc != 0) { sc[0] = s; sc[1] = co; }
    a = co / s;
    c = jc->agm * a;
    dn = GS_R(1.0);
    for (i = jc->steps - 1; i >= 0; --i) {
        b = jc->em[i];
        a *= c;
        c *= dn;
        dn = (jc->en[i] + a) / (b + a);
        a = c / b;
    }
    a = GS_R(1.0) / gs_sqrt(c * c + GS_R(1.0));
    out[0] = (s >= GS_R(0.0)) ? a : -a;
    out[1] = c * out[0];
    out[2] = dn;
}

static gs_status_t ell_jacobi_check(const gs_ell_jacobi_t *jc, gs_real_t u, const gs_real_t *out)
{
    if (jc == 0 || out == 0) { return GS_ERR_NULL; }
    if (jc->ready != 1) { return GS_ERR_NOT_INIT; }
    if (!gs_isfinite(u)) { return GS_ERR_NONFINITE; }
    return GS_OK;
}

gs_status_t gs_ell_jacobi_reduced(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3])
{
    gs_real_t o[3];
    gs_status_t st = ell_jacobi_check(jc, r, out);
    if (st != GS_OK) { return st; }
    if (jc->steps == 0) {
        if (gs_fabs(r) > GS_R(40.0)) { return GS_ERR_RANGE; }
    } else if (gs_fabs(r) > GS_R(1.0625) * jc->K) {
        return GS_ERR_RANGE;
    } else {
        /* inside the reduced range */
    }
    ell_jacobi_core(jc, r, o, 0);
    if (!gs_all_finite(o, 3u)) { return GS_ERR_NONFINITE; }
    out[0] = o[0]; out[1] = o[1]; out[2] = o[2];
    return GS_OK;
}

gs_status_t gs_ell_jacobi_phase(const gs_ell_jacobi_t *jc, gs_real_t r, gs_real_t out[3], gs_real_t sc[2])
{
    gs_real_t o[3], p[2];
    gs_status_t st = ell_jacobi_check(jc, r, out);
    if (st != GS_OK) { return st; }
    if (sc == 0) { return GS_ERR_NULL; }
    if (jc->steps == 0 || gs_fabs(r) > GS_R(1.0625) * jc->K) { return GS_ERR_RANGE; }
    ell_jacobi_core(jc, r, o, p);
    if (!gs_all_finite(o, 3u) || !gs_all_finite(p, 2u)) { return GS_ERR_NONFINITE; }
    out[0] = o[0]; out[1] = o[1]; out[2] = o[2];
    sc[0] = p[0]; sc[1] = p[1];
    return GS_OK;
}

gs_status_t gs_ell_jacobi(const gs_ell_jacobi_t *jc, gs_real_t u, gs_real_t out[3])
{
    gs_real_t o[3], two_k, jr, r;
    int32_t j;
    gs_status_t st = ell_jacobi_check(jc, u, out);
    if (st != GS_OK) { return st; }
    if (jc->steps == 0) { return gs_ell_jacobi_reduced(jc, u, out); }
    two_k = GS_R(2.0) * jc->K;
    jr = u / two_k;
    if (gs_fabs(jr) > (gs_real_t)GS_ELL_JACOBI_J_MAX) { return GS_ERR_RANGE; }
    j = (int32_t)(jr + ((jr >= GS_R(0.0)) ? GS_R(0.5) : GS_R(-0.5)));
    r = u - two_k * (gs_real_t)j;
    /* rounding may leave |r| a few ulp above K: inside the reduced range's margin */
    ell_jacobi_core(jc, r, o, 0);
    if (!gs_all_finite(o, 3u)) { return GS_ERR_NONFINITE; }
    if ((j & 1) != 0) { o[0] = -o[0]; o[1] = -o[1]; }
    out[0] = o[0]; out[1] = o[1]; out[2] = o[2];
    return GS_OK;
}

gs_status_t gs_ell_sncndn(gs_real_t u, gs_real_t mc, gs_real_t out[3])
{
    gs_ell_jacobi_t jc;
    gs_status_t st;
    if (out == 0) { return GS_ERR_NULL; }
    st = gs_ell_jacobi_init(&jc, mc);
    if (st != GS_OK) { return st; }
    return gs_ell_jacobi(&jc, u, out);
}

/* ---- Carlson integrals ---------------------------------------------------------------- */

static gs_real_t max3(gs_real_t a, gs_real_t b, gs_real_t c) { return gs_max(a, gs_max(b, c)); }

/* Shared checks for x, y, z of RF/RJ: finite, in [0, ARG_MAX], pairwise sums >= ARG_MIN. */
static gs_status_t carlson_xyz_check(gs_real_t x, gs_real_t y, gs_real_t z)
{
    if (!gs_isfinite(x) || !gs_isfinite(y) || !gs_isfinite(z)) { return GS_ERR_NONFINITE; }
    if (!ell_arg_ok(x) || !ell_arg_ok(y) || !ell_arg_ok(z)) { return GS_ERR_RANGE; }
    if (x + y < GS_ELL_ARG_MIN || x + z < GS_ELL_ARG_MIN || y + z < GS_ELL_ARG_MIN) { return GS_ERR_RANGE; }
    return GS_OK;
}

gs_status_t gs_ell_rf(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t *out)
{
    gs_real_t xw = x, yw = y, zw = z; /* working copies (MISRA 17.8) */
    gs_real_t a0, a, q, f, lam, sx, sy, sz, X, Y, Z, e2, e3, r;
    int32_t n;
    gs_status_t st;
    if (out == 0) { return GS_ERR_NULL; }
    st = carlson_xyz_check(xw, yw, zw);
    if (st != GS_OK) { return st; }
    a0 = (xw + yw + zw) / GS_R(3.0);
    q = GS_ELL_QF_RF * max3(gs_fabs(a0 - xw), gs_fabs(a0 - yw), gs_fabs(a0 - zw));
    X = a0 - xw; Y = a0 - yw;
    a = a0; f = GS_R(1.0);
    for (n = 0; n <= GS_ELL_DUP_MAX; ++n) { /* GCOVR_EXCL_BR_LINE COV-20 */
        if (f * q < gs_fabs(a)) { break; }
        if (n == GS_ELL_DUP_MAX) { return GS_ERR_NO_CONVERGENCE; } /* GCOVR_EXCL_BR_LINE COV-22 */
        sx = gs_sqrt(xw); sy = gs_sqrt(yw); sz = gs_sqrt(zw);
        lam = sx * sy + sx * sz + sy * sz;
        xw = GS_R(0.25) * (xw + lam); yw = GS_R(0.25) * (yw + lam); zw = GS_R(0.25) * (zw + lam);
        a = GS_R(0.25) * (a + lam);
        f *= GS_R(0.25);
    }
    X = X * f / a; Y = Y * f / a; Z = -(X + Y);
    e2 = X * Y - Z * Z;
    e3 = X * Y * Z;
    r = (GS_R(1.0) - e2 / GS_R(10.0) + e3 / GS_R(14.0) + e2 * e2 / GS_R(24.0)
         - GS_R(3.0) * e2 * e3 / GS_R(44.0)) / gs_sqrt(a);
    if (!gs_isfinite(r)) { return GS_ERR_NONFINITE; } /* GCOVR_EXCL_BR_LINE COV-22 */
    *out = r;
    return GS_OK;
}

/* RC(x, y) for validated x >= 0, y > 0 (duplication). */
static gs_status_t carlson_rc(gs_real_t x, gs_real_t y, gs_real_t *out)
{
    gs_real_t xw = x, yw = y; /* working copies (MISRA 17.8) */
    gs_real_t a0, a, q, f, lam, s, y0;
    int32_t n;
    a0 = (xw + GS_R(2.0) * yw) / GS_R(3.0);
    q = GS_ELL_QF_RC * gs_fabs(a0 - xw);
    y0 = yw;
    a = a0; f = GS_R(1.0);
    for (n = 0; n <= GS_ELL_DUP_MAX; ++n) { /* GCOVR_EXCL_BR_LINE COV-20 */
        if (f * q < gs_fabs(a)) { break; }
        if (n == GS_ELL_DUP_MAX) { return GS_ERR_NO_CONVERGENCE; }
        lam = GS_R(2.0) * gs_sqrt(xw) * gs_sqrt(yw) + yw;
        xw = GS_R(0.25) * (xw + lam); yw = GS_R(0.25) * (yw + lam);
        a = GS_R(0.25) * (a + lam);
        f *= GS_R(0.25);
    }
    s = (y0 - a0) * f / a;
    *out = (GS_R(1.0) + s * s * (GS_R(0.3) + s * (GS_R(1.0) / GS_R(7.0) + s * (GS_R(0.375)
            + s * (GS_R(9.0) / GS_R(22.0) + s * (GS_R(159.0) / GS_R(208.0) + s * GS_R(1.125)))))))
           / gs_sqrt(a);
    return GS_OK;
}

gs_status_t gs_ell_rc(gs_real_t x, gs_real_t y, gs_real_t *out)
{
    gs_real_t r;
    gs_status_t st;
    if (out == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(x) || !gs_isfinite(y)) { return GS_ERR_NONFINITE; }
    if (!ell_arg_ok(x) || !ell_arg_ok(y) || y < GS_ELL_ARG_MIN) { return GS_ERR_RANGE; }
    st = carlson_rc(x, y, &r);
    if (st != GS_OK) { return st; } /* GCOVR_EXCL_BR_LINE COV-22 */
    if (!gs_isfinite(r)) { return GS_ERR_NONFINITE; } /* GCOVR_EXCL_BR_LINE COV-22 */
    *out = r;
    return GS_OK;
}

gs_status_t gs_ell_rd(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t *out)
{
    gs_real_t xw = x, yw = y, zw = z; /* working copies (MISRA 17.8) */
    gs_real_t a0, a, q, f, lam, sx, sy, sz, sum, X, Y, Z, xy, z2, e2, e3, e4, e5, r;
    int32_t n;
    if (out == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(xw) || !gs_isfinite(yw) || !gs_isfinite(zw)) { return GS_ERR_NONFINITE; }
    if (!ell_arg_ok(xw) || !ell_arg_ok(yw) || !ell_arg_ok(zw)) { return GS_ERR_RANGE; }
    if (xw + yw < GS_ELL_ARG_MIN || zw < GS_ELL_ARG_MIN) { return GS_ERR_RANGE; }
    a0 = (xw + yw + GS_R(3.0) * zw) / GS_R(5.0);
    q = GS_ELL_QF_RJ * max3(gs_fabs(a0 - xw), gs_fabs(a0 - yw), gs_fabs(a0 - zw));
    X = a0 - xw; Y = a0 - yw;
    a = a0; f = GS_R(1.0); sum = GS_R(0.0);
    for (n = 0; n <= GS_ELL_DUP_MAX; ++n) { /* GCOVR_EXCL_BR_LINE COV-20 */
        if (f * q < gs_fabs(a)) { break; }
        if (n == GS_ELL_DUP_MAX) { return GS_ERR_NO_CONVERGENCE; } /* GCOVR_EXCL_BR_LINE COV-22 */
        sx = gs_sqrt(xw); sy = gs_sqrt(yw); sz = gs_sqrt(zw);
        lam = sx * sy + sx * sz + sy * sz;
        sum += f / (sz * (zw + lam));
        xw = GS_R(0.25) * (xw + lam); yw = GS_R(0.25) * (yw + lam); zw = GS_R(0.25) * (zw + lam);
        a = GS_R(0.25) * (a + lam);
        f *= GS_R(0.25);
    }
    X = X * f / a; Y = Y * f / a; Z = -(X + Y) / GS_R(3.0);
    xy = X * Y; z2 = Z * Z;
    e2 = xy - GS_R(6.0) * z2;
    e3 = (GS_R(3.0) * xy - GS_R(8.0) * z2) * Z;
    e4 = GS_R(3.0) * (xy - z2) * z2;
    e5 = xy * z2 * Z;
    r = f / (a * gs_sqrt(a)) * (GS_R(1.0) - GS_R(3.0) * e2 / GS_R(14.0) + e3 / GS_R(6.0)
        + GS_R(9.0) * e2 * e2 / GS_R(88.0) - GS_R(3.0) * e4 / GS_R(22.0)
        - GS_R(9.0) * e2 * e3 / GS_R(52.0) + GS_R(3.0) * e5 / GS_R(26.0)) + GS_R(3.0) * sum;
    if (!gs_isfinite(r)) { return GS_ERR_NONFINITE; }
    *out = r;
    return GS_OK;
}

/* RC(1, 1 + e): series for small |e|, else duplication. */
static gs_status_t carlson_rc1(gs_real_t e, gs_real_t *out)
{
    if (gs_fabs(e) < GS_ELL_RC_SERIES) {
        *out = GS_R(1.0) - e * (GS_R(1.0) / GS_R(3.0) - e * (GS_R(0.2) - e * (GS_R(1.0) / GS_R(7.0)
               - e * (GS_R(1.0) / GS_R(9.0) - e * (GS_R(1.0) / GS_R(11.0))))));
        return GS_OK;
    }
    if (!(GS_R(1.0) + e >= GS_ELL_ARG_MIN)) { return GS_ERR_RANGE; }
    return carlson_rc(GS_R(1.0), GS_R(1.0) + e, out);
}

gs_status_t gs_ell_rj_start(gs_ell_rj_run_t *s, gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p,
                            gs_real_t delta)
{
    gs_real_t a0;
    gs_status_t st;
    if (s == 0) { return GS_ERR_NULL; }
    st = carlson_xyz_check(x, y, z);
    if (st != GS_OK) { return st; }
    if (!gs_isfinite(p) || !gs_isfinite(delta)) { return GS_ERR_NONFINITE; }
    if (p < GS_ELL_ARG_MIN || p > GS_ELL_ARG_MAX) { return GS_ERR_RANGE; }
    a0 = (x + y + z + GS_R(2.0) * p) / GS_R(5.0);
    s->q = GS_ELL_QF_RJ * gs_max(max3(gs_fabs(a0 - x), gs_fabs(a0 - y), gs_fabs(a0 - z)), gs_fabs(a0 - p));
    s->X = a0 - x; s->Y = a0 - y; s->Z = a0 - z;
    s->x = x; s->y = y; s->z = z; s->p = p; s->delta = delta;
    s->a = a0; s->f = GS_R(1.0); s->sum = GS_R(0.0);
    s->n = 0;
    s->state = 1;
    return GS_OK;
}

gs_status_t gs_ell_rj_next(gs_ell_rj_run_t *s, int32_t steps)
{
    gs_real_t lam, sx, sy, sz, sp, gx, gy, gz, d, e, rc, f;
    int32_t i;
    gs_status_t st;
    if (s == 0) { return GS_ERR_NULL; }
    if (s->state == 2) { return GS_OK; }
    /* a run whose step count is outside [0, GS_ELL_DUP_MAX] was not set up by
     * gs_ell_rj_start (a copy of a corrupted instance): without this the loop below would
     * be bounded by steps only, and n++ could overflow */
    if (s->state != 1 || s->n < 0 || s->n > GS_ELL_DUP_MAX) { return GS_ERR_NOT_INIT; }
    if (steps < 1) { return GS_ERR_RANGE; }
    /* at most GS_ELL_DUP_MAX - n + 1 passes: each pass that does not return increments n,
     * and n == GS_ELL_DUP_MAX returns */
    for (i = 0; i <= steps; ++i) { /* GCOVR_EXCL_BR_LINE COV-101 */
        f = s->f;
        if (f * s->q < gs_fabs(s->a)) { s->state = 2; return GS_OK; }
        if (s->n == GS_ELL_DUP_MAX) { s->state = 0; return GS_ERR_NO_CONVERGENCE; }
        if (i == steps) { break; }
        sx = gs_sqrt(s->x); sy = gs_sqrt(s->y); sz = gs_sqrt(s->z); sp = gs_sqrt(s->p);
        lam = sx * sy + sx * sz + sy * sz;
        gx = sp + sx; gy = sp + sy; gz = sp + sz;
        d = gx * gy * gz;
        /* e = 4^-3n delta / d^2 as delta (f/gx^2)(f/gy^2)(f/gz^2): f^3 alone underflows
         * (float: f < 1e-15 from n = 25 on, reached when p is far above x, y, z) while e is
         * not small; each factor is at most 1 / max(p, x_i) of the start (gx^2 >= p_n, x_n
         * and p_n, x_n >= 4^-n of their start), so no partial product overflows:
         * |delta f/gx^2| <= |p - y| |p - z| (docs/derivations.md §16) */
        e = s->delta * (f / (gx * gx)) * (f / (gy * gy)) * (f / (gz * gz));
        st = carlson_rc1(e, &rc);
        if (st != GS_OK) { s->state = 0; return st; }
        s->sum += f * rc / d;
        s->x = GS_R(0.25) * (s->x + lam); s->y = GS_R(0.25) * (s->y + lam); s->z = GS_R(0.25) * (s->z + lam);
        s->p = GS_R(0.25) * (s->p + lam);
        s->a = GS_R(0.25) * (s->a + lam);
        s->f = GS_R(0.25) * f;
        s->n++;
    }
    return GS_PENDING;
}

gs_status_t gs_ell_rj_end(const gs_ell_rj_run_t *s, gs_real_t *out)
{
    gs_real_t X, Y, Z, P, p2, e2, e3, e4, e5, r, f, a;
    if (s == 0 || out == 0) { return GS_ERR_NULL; }
    if (s->state != 2) { return GS_ERR_NOT_INIT; }
    f = s->f; a = s->a;
    X = s->X * f / a; Y = s->Y * f / a; Z = s->Z * f / a;
    P = -(X + Y + Z) * GS_R(0.5);
    p2 = P * P;
    e2 = X * Y + X * Z + Y * Z - GS_R(3.0) * p2;
    e3 = X * Y * Z + GS_R(2.0) * e2 * P + GS_R(4.0) * p2 * P;
    e4 = (GS_R(2.0) * X * Y * Z + e2 * P + GS_R(3.0) * p2 * P) * P;
    e5 = X * Y * Z * p2;
    r = f / (a * gs_sqrt(a)) * (GS_R(1.0) - GS_R(3.0) * e2 / GS_R(14.0) + e3 / GS_R(6.0)
        + GS_R(9.0) * e2 * e2 / GS_R(88.0) - GS_R(3.0) * e4 / GS_R(22.0)
        - GS_R(9.0) * e2 * e3 / GS_R(52.0) + GS_R(3.0) * e5 / GS_R(26.0)) + GS_R(6.0) * s->sum;
    if (!gs_isfinite(r)) { return GS_ERR_NONFINITE; }
    *out = r;
    return GS_OK;
}

/* The one-shot RJ runs the resumable one to the end (the same operations, so the same bits). */
gs_status_t gs_ell_rj_delta(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p, gs_real_t delta,
                            gs_real_t *out)
{
    gs_ell_rj_run_t s;
    gs_status_t st;
    if (out == 0) { return GS_ERR_NULL; }
    st = gs_ell_rj_start(&s, x, y, z, p, delta);
    if (st == GS_OK) { st = gs_ell_rj_next(&s, GS_ELL_DUP_MAX); }
    if (st != GS_OK) { return st; }
    return gs_ell_rj_end(&s, out);
}

gs_status_t gs_ell_rj(gs_real_t x, gs_real_t y, gs_real_t z, gs_real_t p, gs_real_t *out)
{
    gs_real_t delta;
    if (out == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(x) || !gs_isfinite(y) || !gs_isfinite(z) || !gs_isfinite(p)) { return GS_ERR_NONFINITE; }
    if (!ell_arg_ok(x) || !ell_arg_ok(y) || !ell_arg_ok(z) || !ell_arg_ok(p)) { return GS_ERR_RANGE; }
    delta = (p - x) * (p - y) * (p - z);
    return gs_ell_rj_delta(x, y, z, p, delta, out);
}
