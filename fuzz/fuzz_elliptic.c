/* elliptic.h: every kernel on fuzzed arguments (raw bits, specials, moderate values, and
 * values drawn inside each documented domain). Invariants: a known status; every output
 * untouched on error (byte copies); GS_OK outputs finite and mathematically consistent:
 *  - AGM(a, b) between min(a, b) and max(a, b) (rounding allowance);
 *  - K(m) >= pi/2 (K is increasing in m from K(0) = pi/2);
 *  - a GS_OK chain is ready with 0 <= steps <= GS_ELL_LANDEN_MAX, K = 0 only on m' = 0;
 *  - sn, cn, dn: |sn|, |cn| <= 1, 0 < dn <= 1 (allowance), sn^2 + cn^2 = 1 and
 *    dn^2 + m sn^2 = 1 (1e-4 float, 1e-10 double), the phase's sin^2 + cos^2 = 1, and the
 *    one-shot gs_ell_sncndn equals init + gs_ell_jacobi bit for bit;
 *  - Carlson RF, RD, RC, RJ > 0, RD(x, y, z) = RJ(x, y, z, z) (relative 1e-4 / 1e-10 where
 *    both are GS_OK), RC(x, y) = RF(x, y, y) likewise, rj_delta with the exact delta equals
 *    RJ likewise;
 *  - NULL outputs: GS_ERR_NULL. */
#include "fuzz_common.h"

#include "geoslew/elliptic.h"

#ifdef GS_REAL_DOUBLE
#define EL_TOL 1e-10
#else
#define EL_TOL 1e-4
#endif

static int rel_close(double a, double b, double tol)
{
    return fabs(a - b) <= tol * fmax(fabs(a), fabs(b)) + 1e-300;
}

/* one argument: anything (mode 0) or inside [lo, hi] (mode 1), from a 16-bit fraction on a
 * log scale when lo > 0 */
static gs_real_t arg_in(fz_t *f, double lo, double hi)
{
    const uint8_t m = fz_u8(f);
    if (m < 0x40u) { return fz_real(f); }
    {
        const double u = (double)fz_u16(f) / 65535.0;
        double v;
        if (lo > 0.0) { v = exp(log(lo) + u * (log(hi) - log(lo))); }
        else { v = lo + u * (hi - lo); }
        if (v > hi) { v = hi; }
        if (v < lo) { v = lo; }
        return (gs_real_t)v;
    }
}

static void check_sncndn(const gs_real_t o[3], double m)
{
    const double sn = (double)o[0], cn = (double)o[1], dn = (double)o[2];
    FZ_FINITE(o, 3);
    FZ_CHECK(fabs(sn) <= 1.0 + EL_TOL && fabs(cn) <= 1.0 + EL_TOL && dn >= -EL_TOL && dn <= 1.0 + EL_TOL,
             "sn %g cn %g dn %g", sn, cn, dn);
    FZ_CHECK(fabs(sn * sn + cn * cn - 1.0) <= EL_TOL, "sn^2 + cn^2 = %.12g", sn * sn + cn * cn);
    FZ_CHECK(fabs(dn * dn + m * sn * sn - 1.0) <= EL_TOL, "dn^2 + m sn^2 = %.12g (m %g)", dn * dn + m * sn * sn, m);
}

static void fuzz_jacobi(fz_t *f)
{
    gs_ell_jacobi_t jc, jc0;
    gs_real_t o[3], o2[3], sc[2];
    fz_guard_t g;
    gs_status_t s;
    const gs_real_t mc = arg_in(f, 0.0, 1.0);
    memset(&jc, (int)fz_u8(f), sizeof jc);
    jc0 = jc;
    s = gs_ell_jacobi_init(&jc, mc);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&jc, &jc0, sizeof jc) == 0, "jacobi_init wrote the chain on error %d", (int)s);
        /* a chain never initialised */
        fz_reals(f, o, 3);
        fz_guard(&g, o, sizeof o);
        s = gs_ell_jacobi(&jc, (gs_real_t)0.5, o);
        FZ_CHECK(s == GS_ERR_NOT_INIT || jc.ready == 1, "jacobi on an uninitialised chain: %d", (int)s);
        FZ_UNTOUCHED(&g, s);
        return;
    }
    FZ_CHECK(jc.ready == 1 && jc.steps >= 0 && jc.steps <= GS_ELL_LANDEN_MAX, "chain ready %d steps %d", (int)jc.ready, (int)jc.steps);
    FZ_CHECK(fz_finite(jc.K) && fz_finite(jc.agm) && jc.K >= 0, "chain K %g agm %g", (double)jc.K, (double)jc.agm);
    FZ_CHECK((jc.steps == 0) == (jc.K == 0), "K %g with %d steps (mc %a)", (double)jc.K, (int)jc.steps, (double)mc);
    while (fz_more(f)) {
        const uint8_t op = fz_u8(f) % 3u;
        gs_real_t u;
        if (fz_u8(f) & 1u) {
            /* a fraction of the documented range of that function */
            const double span = (jc.steps == 0) ? 40.0 : (op == 2u ? 2.0 * (double)jc.K * GS_ELL_JACOBI_J_MAX : 1.0625 * (double)jc.K);
            u = (gs_real_t)(span * ((double)(int16_t)fz_u16(f) / 32767.0));
        } else {
            u = fz_real(f);
        }
        fz_reals(f, o, 3);
        fz_reals(f, sc, 2);
        fz_guard(&g, o, sizeof o);
        if (op == 0u) {
            s = gs_ell_jacobi_reduced(&jc, u, o);
        } else if (op == 1u) {
            fz_guard_t g2;
            fz_guard(&g2, sc, sizeof sc);
            s = gs_ell_jacobi_phase(&jc, u, o, sc);
            FZ_STATUS(s);
            if (s == GS_OK) {
                FZ_FINITE(sc, 2);
                FZ_CHECK(fabs((double)sc[0] * sc[0] + (double)sc[1] * sc[1] - 1.0) <= EL_TOL, "phase sin^2 + cos^2");
            } else {
                FZ_UNTOUCHED(&g2, s);
            }
        } else {
            s = gs_ell_jacobi(&jc, u, o);
            FZ_STATUS(s);
            if (s == GS_OK) {
                /* the one-shot form gives the same bits */
                const gs_status_t s2 = gs_ell_sncndn(u, mc, o2);
                FZ_CHECK(s2 == GS_OK && memcmp(o, o2, sizeof o) == 0, "sncndn %d differs from init + jacobi", (int)s2);
            }
        }
        FZ_STATUS(s);
        if (s == GS_OK) {
            check_sncndn(o, (double)jc.m);
        } else {
            FZ_UNTOUCHED(&g, s);
        }
    }
    FZ_CHECK(gs_ell_jacobi(&jc, 0, 0) == GS_ERR_NULL, "jacobi NULL out");
    FZ_CHECK(gs_ell_jacobi(0, 0, o) == GS_ERR_NULL, "jacobi NULL chain");
    FZ_CHECK(gs_ell_jacobi_init(0, mc) == GS_ERR_NULL, "init NULL");
}

static void fuzz_carlson(fz_t *f)
{
    const double lo = (double)GS_ELL_ARG_MIN, hi = (double)GS_ELL_ARG_MAX;
    gs_real_t x = arg_in(f, lo, hi), y = arg_in(f, lo, hi), z = arg_in(f, lo, hi), p = arg_in(f, lo, hi);
    gs_real_t rf = 0, rd = 0, rc = 0, rj = 0, rj2 = 0, rfy = 0, rjz = 0, o;
    gs_status_t s_rf, s_rd, s_rc, s_rj, s;
    fz_guard_t g;
    const uint8_t zero = fz_u8(f);
    if (zero == 1u) { x = 0; }
    if (zero == 2u) { y = 0; }
#define CARLSON(call, res, st)                                          \
    do {                                                               \
        o = fz_real(f);                                                 \
        fz_guard(&g, &o, sizeof o);                                     \
        st = (call);                                                    \
        FZ_STATUS(st);                                                  \
        if (st == GS_OK) {                                              \
            FZ_CHECK(fz_finite(o) && o > 0, #call " = %g", (double)o);  \
            res = o;                                                    \
        } else {                                                        \
            FZ_UNTOUCHED(&g, st);                                       \
        }                                                               \
    } while (0)
    /* RD, RJ are within their documented accuracy only for arguments within a few decades of
     * each other (elliptic.h: "float RJ loses digits when p is far below x, y, z"; in double
     * too, RJ(1e-179, 1e-179, 1e77, 1e-280) is 3x off): the cross-checks of RD and RJ are
     * made inside a spread of 1e3, the statuses and finiteness everywhere */
    const double amax = fmax(fmax((double)x, (double)y), fmax((double)z, (double)p));
    const double amin = fmin(fmin(x > 0 ? (double)x : amax, y > 0 ? (double)y : amax), fmin((double)z, (double)p));
    const int narrow = amin >= 1e-3 * amax;
    CARLSON(gs_ell_rf(x, y, z, &o), rf, s_rf);
    CARLSON(gs_ell_rd(x, y, z, &o), rd, s_rd);
    CARLSON(gs_ell_rc(x, y, &o), rc, s_rc);
    CARLSON(gs_ell_rj(x, y, z, p, &o), rj, s_rj);
    {
        gs_status_t s_rfy, s_rjz, s_d;
        CARLSON(gs_ell_rf(x, y, y, &o), rfy, s_rfy);
        CARLSON(gs_ell_rj(x, y, z, z, &o), rjz, s_rjz);
        if (s_rc == GS_OK && s_rfy == GS_OK) { FZ_CHECK(rel_close((double)rc, (double)rfy, EL_TOL), "RC %.9g vs RF(x,y,y) %.9g", (double)rc, (double)rfy); }
        if (narrow && s_rd == GS_OK && s_rjz == GS_OK) { FZ_CHECK(rel_close((double)rd, (double)rjz, 4 * EL_TOL), "RD %.9g vs RJ(x,y,z,z) %.9g", (double)rd, (double)rjz); }
        {
            /* the exact delta (in long double) gives RJ back */
            const long double dl = ((long double)p - x) * ((long double)p - y) * ((long double)p - z);
            const gs_real_t delta = (fabsl(dl) < (long double)FZ_REAL_MAX) ? (gs_real_t)dl : fz_real(f);
            CARLSON(gs_ell_rj_delta(x, y, z, p, delta, &o), rj2, s_d);
            if (narrow && s_d == GS_OK && s_rj == GS_OK && fabsl(dl) < (long double)FZ_REAL_MAX) {
                FZ_CHECK(rel_close((double)rj, (double)rj2, 4 * EL_TOL), "RJ %.9g vs rj_delta %.9g (x %a y %a z %a p %a delta %a)", (double)rj, (double)rj2, (double)x, (double)y, (double)z, (double)p, (double)delta);
            }
        }
        (void)rf;
    }
    /* rj_delta with a fuzzed delta: any status, never UB, untouched on error */
    {
        const gs_real_t delta = fz_real(f);
        gs_status_t s_d;
        CARLSON(gs_ell_rj_delta(x, y, z, p, delta, &o), rj2, s_d);
    }
#undef CARLSON
    s = gs_ell_rf(x, y, z, 0); FZ_CHECK(s == GS_ERR_NULL || s == GS_ERR_NONFINITE || s == GS_ERR_RANGE, "rf NULL: %d", (int)s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    const uint8_t which = fz_u8(&f) % 4u;
    gs_real_t o;
    fz_guard_t g;
    gs_status_t s;
    if (which == 0u) {
        const gs_real_t a = arg_in(&f, 0.0, (double)GS_ELL_ARG_MAX), b = arg_in(&f, 0.0, (double)GS_ELL_ARG_MAX);
        o = fz_real(&f);
        fz_guard(&g, &o, sizeof o);
        s = gs_ell_agm(a, b, &o);
        FZ_STATUS(s);
        if (s == GS_OK) {
            const double lo = fmin((double)a, (double)b), hi = fmax((double)a, (double)b);
            FZ_CHECK(fz_finite(o) && (double)o >= lo * (1.0 - 8 * FZ_EPS) && (double)o <= hi * (1.0 + 8 * FZ_EPS),
                     "AGM(%a, %a) = %a", (double)a, (double)b, (double)o);
        } else {
            FZ_UNTOUCHED(&g, s);
        }
        FZ_CHECK(gs_ell_agm(a, b, 0) == GS_ERR_NULL, "agm NULL");
    } else if (which == 1u) {
        const gs_real_t mc = arg_in(&f, 1e-45, 1.0);
        o = fz_real(&f);
        fz_guard(&g, &o, sizeof o);
        s = gs_ell_kc(mc, &o);
        FZ_STATUS(s);
        if (s == GS_OK) {
            FZ_CHECK(fz_finite(o) && (double)o >= M_PI / 2 * (1.0 - 8 * FZ_EPS), "K(mc = %a) = %a", (double)mc, (double)o);
        } else {
            FZ_UNTOUCHED(&g, s);
        }
        FZ_CHECK(gs_ell_kc(mc, 0) == GS_ERR_NULL, "kc NULL");
    } else if (which == 2u) {
        fuzz_jacobi(&f);
    } else {
        fuzz_carlson(&f);
    }
    return 0;
}
