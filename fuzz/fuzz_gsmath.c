/* gsmath.h: the math layer's inline helpers in every configuration, and the integer
 * kernels gs_fx_* (float32 builds; the ones Cortex-M3 runs under GS_FIXED_KERNELS, which
 * the soft configuration selects). Each checks its documented contract:
 *  - gs_isfinite, gs_same_bits, gs_lt, gs_abs_le, gs_abs_lt, gs_clamp_finite agree with the
 *    float operations they replace (non-NaN operands; -0 orders below +0 where documented);
 *  - gs_sinc is finite with |sinc x| <= 1 for finite x; gs_rsqrt_near1 within 1e-6 near 1;
 *  - gs_fx_from_real / gs_fx_to_real round exactly as documented, saturate / flush;
 *  - gs_fx_sqrt is bit-equal to the correctly rounded sqrtf;
 *  - gs_fx_sincos within 4e-8 (|x| < 7e4), 5e-7 (|x| < 2^22), bounded beyond, NaN for NaN/Inf;
 *  - gs_fx_qmul within 6e-8 for unit inputs, gs_fx_qrotate within 7e-8 |v| for unit q,
 *    gs_fx_atan2_unit within 1.2e-7 rad for finite y, x >= 0; no undefined behaviour for
 *    any input (the sanitizers). */
#include "fuzz_common.h"

#include "geoslew/gsmath.h"

/* The libm wrappers and the remaining inline helpers of gsmath.h on the reals check_helpers
 * drew (no bytes of their own, so the corpus decodes as before): gs_fabs exact; gs_sqrt
 * correctly rounded (sqrtf, sqrt, the soft build's gs_fx_sqrt); gs_atan2, gs_acos, gs_exp
 * within 4 ulps of the double function and in their ranges; gs_tanh in [-1, 1]; gs_sincos
 * and gs_sincos_fast NaN for non-finite x, bounded with s^2 + c^2 within 1e-6 of 1, within
 * 5e-7 of sin, cos for |x| <= 1e4 (the fast form's and the Q30 kernel's documented
 * accuracy); gs_atan2_unit within 1.2e-7 rad of atan2 for x >= 0; gs_reduce_2pi the same
 * sines (1e-5 float: k C2 rounds at |x| near 2e5) and |result| <= pi on (pi, 2e5), x
 * unchanged elsewhere; gs_all_finite the loop over n = 0, 1, 2; in the soft build the
 * compare keys gs_order_key (ordered as the floats, -0 below +0) and gs_abs_bits (|x|). */
static void check_wrappers(gs_real_t a, gs_real_t b)
{
    const double da = (double)a, db = (double)b, ulp4 = 4.0 * FZ_EPS;
    {
        const gs_real_t r = gs_fabs(a);
        FZ_CHECK(isnan(da) ? isnan((double)r) : ((double)r == fabs(da) && !signbit((double)r)), "gs_fabs(%a) = %a", da, (double)r);
    }
    {
        const gs_real_t r = gs_sqrt(a), ref = (gs_real_t)sqrt(da);
        FZ_CHECK((isnan(da) || da < 0) ? isnan((double)r) : memcmp(&r, &ref, sizeof r) == 0, "gs_sqrt(%a) = %a", da, (double)r);
    }
    if (fz_finite(a) && fz_finite(b)) {
        const double r = (double)gs_atan2(a, b), ref = atan2(da, db);
        FZ_CHECK(fabs(r - ref) <= ulp4 * fabs(ref) + FZ_DENORM && fabs(r) <= M_PI * (1.0 + ulp4), "gs_atan2(%a, %a) = %a", da, db, r);
        if (db > 0 || (db == 0 && !signbit(db))) {   /* x >= 0 (atan2(y, -0) is +-pi, the kernel's 0) */
            const double u = (double)gs_atan2_unit(a, b);
            FZ_CHECK(fabs(u - ref) <= 1.2e-7 + ulp4 * fabs(ref), "gs_atan2_unit(%a, %a) = %a (atan2 %a)", da, db, u, ref);
        }
    }
    if (fabs(da) <= 1.0) {
        const double r = (double)gs_acos(a), ref = acos(da);
        FZ_CHECK(fabs(r - ref) <= ulp4 * ref + FZ_DENORM && r >= 0 && r <= M_PI * (1.0 + ulp4), "gs_acos(%a) = %a", da, r);
    }
    if (fz_finite(a)) {
        const double r = (double)gs_exp(a), ref = exp(da);
        if (ref <= FZ_REAL_MAX * (1.0 - ulp4) && ref >= 1e3 * FZ_DENORM / FZ_EPS) {
            FZ_CHECK(fabs(r - ref) <= ulp4 * ref, "gs_exp(%a) = %a", da, r);
        }
        FZ_CHECK(r >= 0, "gs_exp(%a) = %a", da, r);
    }
    if (!isnan(da)) {
        const double r = (double)gs_tanh(a);
        FZ_CHECK(r >= -1.0 && r <= 1.0 && (fabs(r - tanh(da)) <= ulp4 * fabs(tanh(da)) + FZ_DENORM), "gs_tanh(%a) = %a", da, r);
    }
    {
        gs_real_t s, c, sf, cf;
        gs_sincos(a, &s, &c);
        gs_sincos_fast(a, &sf, &cf);
        if (!fz_finite(a)) {
            FZ_CHECK(isnan((double)s) && isnan((double)c) && isnan((double)sf) && isnan((double)cf), "gs_sincos(%a) not NaN", da);
        } else {
            FZ_CHECK(fabs((double)s * s + (double)c * c - 1.0) <= 1e-6 && fabs((double)sf * sf + (double)cf * cf - 1.0) <= 1e-6,
                     "gs_sincos(%a): s^2 + c^2", da);
            if (fabs(da) <= 1e4) {
                FZ_CHECK(fabs((double)s - sin(da)) <= 5e-7 && fabs((double)c - cos(da)) <= 5e-7, "gs_sincos(%a) = %a %a", da, (double)s, (double)c);
                FZ_CHECK(fabs((double)sf - sin(da)) <= 5e-7 && fabs((double)cf - cos(da)) <= 5e-7, "gs_sincos_fast(%a) = %a %a", da,
                         (double)sf, (double)cf);
            }
        }
    }
    {
        const gs_real_t r = gs_reduce_2pi(a);
        if (fabs(da) > M_PI && fabs(da) < 2.0e5 && (double)gs_fabs(a) > (double)GS_PI) {
#ifdef GS_REAL_DOUBLE
            const double tol = 1e-10;
#else
            const double tol = 1e-5;
#endif
            FZ_CHECK(fabs((double)r) <= M_PI * (1.0 + 1e-6) && fabs(sin((double)r) - sin(da)) <= tol && fabs(cos((double)r) - cos(da)) <= tol,
                     "gs_reduce_2pi(%a) = %a", da, (double)r);
        } else if (!(fabs(da) > M_PI) || !(fabs(da) < 2.0e5)) {
            FZ_CHECK(memcmp(&r, &a, sizeof r) == 0, "gs_reduce_2pi(%a) changed x outside (pi, 2e5): %a", da, (double)r);
        }
    }
#ifdef GS_FIXED_KERNELS
    /* the soft build's integer compare keys: ordered as the floats (-0 below +0), |x| bits */
    if (!isnan(da) && !isnan(db)) {
        const int lt = da < db || (da == 0 && db == 0 && signbit(da) && !signbit(db));
        FZ_CHECK((gs_order_key(a) < gs_order_key(b)) == lt, "gs_order_key(%a) vs (%a)", da, db);
    }
    {
        const float fa = fabsf(a);
        uint32_t ub;
        memcpy(&ub, &fa, sizeof ub);
        FZ_CHECK(gs_abs_bits(a) == (isnan(da) ? (gs_abs_bits(a) & 0x7FFFFFFFu) : ub), "gs_abs_bits(%a)", da);
    }
#endif
    {
        const gs_real_t v[2] = {a, b};
        FZ_CHECK(gs_all_finite(v, 0u) == 1 && (gs_all_finite(v, 1u) != 0) == (fz_finite(a) != 0) &&
                 (gs_all_finite(v, 2u) != 0) == (fz_finite(a) && fz_finite(b)), "gs_all_finite");
    }
}

static void check_helpers(fz_t *f)
{
    const gs_real_t a = fz_real(f), b = fz_real(f), c = fz_real(f);
    FZ_CHECK((gs_isfinite(a) != 0) == (isfinite((double)a) != 0), "gs_isfinite(%g)", (double)a);
    FZ_CHECK((gs_same_bits(a, b) != 0) == (memcmp(&a, &b, sizeof a) == 0), "gs_same_bits");
    if (!isnan((double)a) && !isnan((double)b)) {
        const int both_zero = (a == 0 && b == 0);
        if (!both_zero) { FZ_CHECK((gs_lt(a, b) != 0) == (a < b), "gs_lt(%g, %g)", (double)a, (double)b); }
        FZ_CHECK(gs_min(a, b) == (a < b ? a : b) && gs_max(a, b) == (a > b ? a : b), "gs_min/max");
    }
    if (!isnan((double)b) && b >= 0) {
        FZ_CHECK((gs_abs_le(a, b) != 0) == (fabs((double)a) <= (double)b), "gs_abs_le(%g, %g)", (double)a, (double)b);
        FZ_CHECK((gs_abs_lt(a, b) != 0) == (fabs((double)a) < (double)b), "gs_abs_lt(%g, %g)", (double)a, (double)b);
    }
    if (!isnan((double)a) && !isnan((double)b) && !isnan((double)c) && b <= c && !(b == 0 && c == 0) && a != 0) {
        const gs_real_t r = gs_clamp_finite(a, b, c);
        FZ_CHECK(r == gs_clamp(a, b, c), "gs_clamp_finite(%g, %g, %g) = %g", (double)a, (double)b, (double)c, (double)r);
    }
    if (fz_finite(a)) {
        const gs_real_t s = gs_sinc(a);
        FZ_CHECK(fz_finite(s) && fabs((double)s) <= 1.0 + 4.0 * FZ_EPS, "gs_sinc(%g) = %g", (double)a, (double)s);
    }
    {
        /* gs_rsqrt_near1 for x within 1 % of 1 */
        const double x = 1.0 + (double)(int16_t)fz_u16(f) * (1.0e-2 / 32768.0);
        const gs_real_t r = gs_rsqrt_near1((gs_real_t)x);
        FZ_CHECK(fabs((double)r * sqrt((double)(gs_real_t)x) - 1.0) <= 1.0e-6, "gs_rsqrt_near1(%.9g) = %.9g", x, (double)r);
    }
    check_wrappers(a, b);
}

#ifndef GS_REAL_DOUBLE
static uint32_t bits(float x) { uint32_t b; memcpy(&b, &x, sizeof b); return b; }

/* d rounded to 24 significant bits (no subnormal range), then flushed below 2^-126 and
 * overflowing to infinity: the documented result of gs_fx_to_real. */
static double round24_flush(double d)
{
    int ex;
    double m, r;
    if (d == 0.0) { return d; }
    m = frexp(d, &ex);                      /* d = m 2^ex, 0.5 <= |m| < 1 */
    m = nearbyint(ldexp(m, 24));            /* ties to even */
    r = ldexp(m, ex - 24);
    if (fabs(r) < ldexp(1.0, -126)) { return copysign(0.0, d); }
    if (fabs(r) > (double)FLT_MAX) { return copysign((double)INFINITY, d); }
    return r;
}

static void check_from_to(fz_t *f)
{
    const float x = (float)fz_real(f);
    const int32_t e = (fz_u8(f) & 1u) ? fz_i32(f) : (int32_t)(int8_t)fz_u8(f);
    const gs_q30_t v = gs_fx_from_real(x, e);
    const uint32_t E = (bits(x) >> 23) & 0xFFu;
    if (e <= 127 && E != 0u) {
        const double ax = fabs((double)x);
        if (isfinite(ax) && ax < ldexp(1.0, e + 1)) {
            const double want = floor(ldexp(ax, 30 - e) + 0.5);
            const double got = (signbit(x) ? -(double)v : (double)v);
            FZ_CHECK(got == want, "gs_fx_from_real(%a, %d) = %d, want %.0f", (double)x, (int)e, (int)v, want);
        } else {
            FZ_CHECK(v == INT32_MAX || v == -INT32_MAX, "gs_fx_from_real(%a, %d) = %d, want saturation", (double)x, (int)e, (int)v);
        }
    }
    if (E == 0u) { FZ_CHECK(v == 0, "gs_fx_from_real(subnormal %a) = %d", (double)x, (int)v); }
    {
        const gs_q30_t w = fz_i32(f);
        const int32_t e2 = (fz_u8(f) & 1u) ? fz_i32(f) : (int32_t)(int8_t)fz_u8(f);
        const float r = gs_fx_to_real(w, e2);
        const long long p = (long long)e2 - 30;
        double want;
        if (w == 0) { want = 0.0; }
        else if (p < -400) { want = copysign(0.0, (double)w); }
        else if (p > 400) { want = copysign((double)INFINITY, (double)w); }
        else { want = round24_flush(ldexp((double)w, (int)p)); }
        FZ_CHECK((double)r == want && signbit(r) == signbit(want),
                 "gs_fx_to_real(%d, %d) = %a, want %a", (int)w, (int)e2, (double)r, want);
    }
}

static void check_sqrt(fz_t *f)
{
    float y;
    if (fz_u8(f) & 1u) {
        y = (float)fz_real(f);
    } else {
        const uint32_t b = fz_u32(f);
        memcpy(&y, &b, sizeof y);
    }
    {
        const float r = gs_fx_sqrt(y), want = sqrtf(y);
        if (isnan(want)) { FZ_CHECK(isnan(r), "gs_fx_sqrt(%a) = %a, want NaN", (double)y, (double)r); }
        else { FZ_CHECK(bits(r) == bits(want), "gs_fx_sqrt(%a) = %a, want %a", (double)y, (double)r, (double)want); }
    }
}

static void check_sincos(fz_t *f)
{
    const float x = (float)fz_real(f);
    float s = 7.0f, c = 7.0f;
    gs_fx_sincos(x, &s, &c);
    if (!isfinite(x)) {
        FZ_CHECK(isnan(s) && isnan(c), "gs_fx_sincos(%a) = %a, %a, want NaN", (double)x, (double)s, (double)c);
        return;
    }
    FZ_CHECK(isfinite(s) && isfinite(c) && fabsf(s) <= 1.000001f && fabsf(c) <= 1.000001f,
             "gs_fx_sincos(%a) = %a, %a unbounded", (double)x, (double)s, (double)c);
    {
        const double ax = fabs((double)x);
        const double tol = (ax < 7.0e4) ? 4.0e-8 : ((ax < 4194304.0) ? 5.0e-7 : 3.0);
        const double es = fabs((double)s - sin((double)x)), ec = fabs((double)c - cos((double)x));
        FZ_CHECK(es <= tol && ec <= tol, "gs_fx_sincos(%a): errors %.3g %.3g > %.3g", (double)x, es, ec, tol);
    }
}

static void qmul_d(const float p[4], const float q[4], double o[4])
{
    const double p0 = p[0], p1 = p[1], p2 = p[2], p3 = p[3], q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
    o[0] = p0 * q0 - p1 * q1 - p2 * q2 - p3 * q3;
    o[1] = p0 * q1 + p1 * q0 + p2 * q3 - p3 * q2;
    o[2] = p0 * q2 - p1 * q3 + p2 * q0 + p3 * q1;
    o[3] = p0 * q3 + p1 * q2 - p2 * q1 + p3 * q0;
}

static void check_qmul(fz_t *f)
{
    float p[4], q[4], o[4], a[4];
    double want[4];
    int i, unit;
    fz_quat(f, p);
    fz_quat(f, q);
    unit = fz_unit(p, 1.0e-3) && fz_unit(q, 1.0e-3);
    gs_fx_qmul(p, q, o);
    if (unit) {
        qmul_d(p, q, want);
        for (i = 0; i < 4; ++i) {
            /* gsmath.h: 6e-8, and 6.6e-8 beyond 1 in magnitude (half the float spacing there is
             * 5.96e-8: fuzz_gsmath, soft, found -1 for -1.00000006) */
            const double tol = (fabs(want[i]) >= 1.0) ? 6.6e-8 : 6.0e-8;
            FZ_CHECK(fabs((double)o[i] - want[i]) <= tol, "gs_fx_qmul component %d: %.12g vs %.12g", i, (double)o[i], want[i]);
        }
    }
    /* o may alias p */
    memcpy(a, p, sizeof a);
    gs_fx_qmul(a, q, a);
    FZ_CHECK(memcmp(a, o, sizeof a) == 0, "gs_fx_qmul aliasing o = p changes the result");
}

static void check_qrotate(fz_t *f)
{
    float q[4], v[3], o[3], a[3];
    int i;
    fz_quat(f, q);
    fz_reals(f, v, 3);
    if (!fz_all_finite(v, 3)) { return; }     /* contract: finite v */
    gs_fx_qrotate(q, v, o);
    if (fz_unit(q, 1.0e-3)) {
        const double vn = fz_norm(v, 3);
        if (vn >= ldexp(1.0, -100) && vn < 1.0e38) {
            double t[3], u[3], r[3];
            const double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
            t[0] = 2.0 * (q2 * v[2] - q3 * v[1]);
            t[1] = 2.0 * (q3 * v[0] - q1 * v[2]);
            t[2] = 2.0 * (q1 * v[1] - q2 * v[0]);
            u[0] = q2 * t[2] - q3 * t[1];
            u[1] = q3 * t[0] - q1 * t[2];
            u[2] = q1 * t[1] - q2 * t[0];
            for (i = 0; i < 3; ++i) { r[i] = (double)v[i] + q0 * t[i] + u[i]; }
            for (i = 0; i < 3; ++i) {
                FZ_CHECK(fabs((double)o[i] - r[i]) <= 7.0e-8 * vn + ldexp(1.0, -124),
                         "gs_fx_qrotate component %d: %.9g vs %.9g (|v| %.3g)", i, (double)o[i], r[i], vn);
            }
        }
    }
    memcpy(a, v, sizeof a);
    gs_fx_qrotate(q, a, a);
    FZ_CHECK(memcmp(a, o, sizeof a) == 0, "gs_fx_qrotate aliasing o = v changes the result");
}

static void check_atan2(fz_t *f)
{
    const float y = (float)fz_real(f), x = (float)fz_real(f);
    float r;
    if (!isfinite(y) || !isfinite(x) || x < 0.0f) { return; }   /* contract */
    r = gs_fx_atan2_unit(y, x);
    if (y == 0.0f && x == 0.0f) { FZ_CHECK(r == 0.0f, "gs_fx_atan2_unit(0, 0) = %a, documented 0", (double)r); return; }
    FZ_CHECK(fabs((double)r - atan2((double)y, (double)x)) <= 1.2e-7, "gs_fx_atan2_unit(%a, %a) = %.9g", (double)y, (double)x, (double)r);
}

static void check_any(fz_t *f)
{
    /* any bits into every kernel: only the sanitizers judge (total functions) */
    float p[4], q[4], o[4], s, c;
    fz_reals(f, p, 4);
    fz_reals(f, q, 4);
    gs_fx_qmul(p, q, o);
    gs_fx_qrotate(p, q, o);
    gs_fx_sincos(p[0], &s, &c);
    (void)gs_fx_atan2_unit(p[1], p[2]);
    (void)gs_fx_sqrt(p[3]);
}
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    do {
        switch (fz_u8(&f) % 8u) {
#ifndef GS_REAL_DOUBLE
        case 1: check_from_to(&f); break;
        case 2: check_sqrt(&f); break;
        case 3: check_sincos(&f); break;
        case 4: check_qmul(&f); break;
        case 5: check_qrotate(&f); break;
        case 6: check_atan2(&f); break;
        case 7: check_any(&f); break;
#endif
        default: check_helpers(&f); break;
        }
    } while (fz_more(&f));
    return 0;
}
