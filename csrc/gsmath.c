/* Integer kernels of the math layer for float32 builds (see include/geoslew/gsmath.h).
 *
 * On a core without an FPU every float operation is a library call of 30 to 300
 * instructions; these kernels do their work in 32/64-bit integers and touch the float
 * format only to unpack their argument and pack their result. Like CMSIS-DSP's q31 code
 * they rely on >> of a negative signed integer being an arithmetic shift (as GCC, Clang,
 * IAR and Arm Compiler define it). */
#include "geoslew/gsmath.h"

#include <string.h>

#include "fixed_inline.h"

#ifndef GS_REAL_DOUBLE

static uint32_t fbits(float x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static float bitsf(uint32_t b)
{
    float x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/* Leading zeros of v != 0. */
static int32_t clz32(uint32_t v)
{
#if defined(__GNUC__)
    return (int32_t)__builtin_clz(v);
#else
    int32_t n = 0;
    uint32_t i, x = v;
    for (i = 0u; i < 31u && (x & 0x80000000u) == 0u; ++i) { x <<= 1; ++n; }
    return n;
#endif
}

/* (-1)^neg * mag * 2^e rounded to nearest even; results below the normal range flush to
 * a signed zero, above it give infinity. */
static float pack(uint32_t neg, uint32_t mag, int32_t e)
{
    uint32_t m, low, top;
    int32_t lz, E;
    if (mag == 0u) { return bitsf(neg << 31); }
    lz = clz32(mag);
    top = mag << lz;                      /* leading 1 at bit 31 */
    m = top >> 8;                         /* 24-bit mantissa */
    low = top & 0xFFu;
    if (low > 0x80u || (low == 0x80u && (m & 1u) != 0u)) {
        m += 1u;
        if (m == 0x1000000u) { m >>= 1; lz -= 1; }
    }
    E = e + 8 - lz + 150;                 /* value = m * 2^(8 - lz + e); callers keep |e| <= 300 */
    if (E <= 0) { return bitsf(neg << 31); }
    if (E >= 255) { return bitsf((neg << 31) | 0x7F800000u); }
    return bitsf((neg << 31) | ((uint32_t)E << 23) | (m & 0x7FFFFFu));
}

/* Scale exponents beyond +-FX_E_LIMIT give the same results as the limit itself (every
 * finite float saturates, or rounds to 0, or packs to 0 or infinity), so the kernels clamp
 * e there first and no exponent arithmetic can overflow. */
#define FX_E_LIMIT 300

static int32_t fx_clamp_e(int32_t e)
{
    return (e > FX_E_LIMIT) ? FX_E_LIMIT : ((e < -FX_E_LIMIT) ? -FX_E_LIMIT : e);
}

gs_q30_t gs_fx_from_real(float x, int32_t e)
{
    const uint32_t b = fbits(x);
    const uint32_t Eu = (b >> 23) & 0xFFu;
    const int32_t E = (int32_t)Eu;
    const uint32_t m = (b & 0x7FFFFFu) | 0x800000u;
    const int32_t sh = E - 120 - fx_clamp_e(e);   /* x 2^(30-e) = m 2^(E - 150 + 30 - e) */
    uint32_t r;
    if (E == 0) { return 0; }             /* zero, subnormal */
    if (sh >= 8) {
        r = 0x7FFFFFFFu;                  /* outside |x| < 2^(e+1): saturate (and NaN, Inf) */
    } else if (sh >= 0) {
        r = m << sh;
    } else if (sh > -25) {
        r = (m + (1u << (-sh - 1))) >> (-sh);
    } else {
        r = 0u;
    }
    return ((b >> 31) != 0u) ? -(gs_q30_t)r : (gs_q30_t)r;
}

float gs_fx_to_real(gs_q30_t v, int32_t e)
{
    const int32_t pe = fx_clamp_e(e) - 30;
    return (v < 0) ? pack(1u, 0u - (uint32_t)v, pe) : pack(0u, (uint32_t)v, pe);
}

/* Largest sum of squares of a quaternion's Q30 components that the Q30 product and
 * rotation take: (1 + 2^-8) 2^60, a norm below 1.00195 (the unit contract allows 1.001).
 * Below it no Q30 sum of those kernels leaves int32 (bounds at each kernel). */
#define FX_UNIT_N2_MAX ((UINT64_C(1) << 60) + (UINT64_C(1) << 52))

/* a = the Q30 components of x; nonzero when their squares sum to at most FX_UNIT_N2_MAX
 * (zero for NaN, Inf or |x_i| >= 2, which saturate; each square < 2^62, so the sum of
 * four fits uint64). */
static int fx_unit_q30(const float x[4], int32_t a[4])
{
    uint64_t n2 = 0u;
    uint32_t i;
    for (i = 0u; i < 4u; ++i) {
        a[i] = gs_fx_from_real(x[i], 0);
        const int64_t sq = (int64_t)a[i] * a[i];   /* < 2^62, non-negative */
        n2 += (uint64_t)sq;
    }
    return (n2 <= FX_UNIT_N2_MAX) ? 1 : 0;
}

/* Outside the Q30 kernels' range (never on the flight path, whose quaternions are
 * validated unit) the product and rotation write NaN: a defined, visible result that the
 * output checks downstream reject (and no float code on cores without an FPU). */
static void fx_nan(float *o, uint32_t n)
{
    uint32_t i;
    for (i = 0u; i < n; ++i) { o[i] = bitsf(0x7FC00000u); }
}

void gs_fx_qmul(const float p[4], const float q[4], float o[4])
{
    int32_t a[4], b[4];
    int64_t r[4];
    uint32_t i;
    const int ua = fx_unit_q30(p, a), ub = fx_unit_q30(q, b);
    if (ua == 0 || ub == 0) { fx_nan(o, 4u); return; }
    /* |r_i| <= |a| |b| <= (1 + 2^-8) 2^60: rounded to Q30 it fits int32 */
    r[0] = (int64_t)a[0] * b[0] - (int64_t)a[1] * b[1] - (int64_t)a[2] * b[2] - (int64_t)a[3] * b[3];
    r[1] = (int64_t)a[0] * b[1] + (int64_t)a[1] * b[0] + (int64_t)a[2] * b[3] - (int64_t)a[3] * b[2];
    r[2] = (int64_t)a[0] * b[2] - (int64_t)a[1] * b[3] + (int64_t)a[2] * b[0] + (int64_t)a[3] * b[1];
    r[3] = (int64_t)a[0] * b[3] + (int64_t)a[1] * b[2] - (int64_t)a[2] * b[1] + (int64_t)a[3] * b[0];
    for (i = 0u; i < 4u; ++i) { o[i] = gs_fx_to_real(gsx_round30(r[i]), 0); }
}

void gs_fx_qrotate(const float q[4], const float v[3], float o[3])
{
    int32_t a[4], V[3], t[3], u[3], e;
    uint32_t i, m = 0u, me;
    for (i = 0u; i < 3u; ++i) {                   /* largest |v_i|: finite magnitudes order as integers */
        const uint32_t b = fbits(v[i]) & 0x7FFFFFFFu;
        m = (b > m) ? b : m;
    }
    if (fx_unit_q30(q, a) == 0 || m >= 0x7F800000u) { fx_nan(o, 3u); return; }
    me = m >> 23;
    e = (m == 0u) ? 0 : (int32_t)me - 124;        /* |v_i| < 2^(e-2): V below 2^28 */
    for (i = 0u; i < 3u; ++i) { V[i] = gs_fx_from_real(v[i], e); }
    /* |q| <= 1.00195: |t| < 3.48 2^28, |u| < 3.49 2^28 and V + q0 t + u < 1.5 2^30 */
    /* t = 2 qv x V, u = qv x t, o = V + q0 t + u */
    t[0] = gsx_round30(2 * ((int64_t)a[2] * V[2] - (int64_t)a[3] * V[1]));
    t[1] = gsx_round30(2 * ((int64_t)a[3] * V[0] - (int64_t)a[1] * V[2]));
    t[2] = gsx_round30(2 * ((int64_t)a[1] * V[1] - (int64_t)a[2] * V[0]));
    u[0] = gsx_mul2(a[2], t[2], -a[3], t[1]);
    u[1] = gsx_mul2(a[3], t[0], -a[1], t[2]);
    u[2] = gsx_mul2(a[1], t[1], -a[2], t[0]);
    for (i = 0u; i < 3u; ++i) { o[i] = gs_fx_to_real(V[i] + gsx_mul(a[0], t[i]) + u[i], e); }
}

/* atan(2^-i) in Q30 [rad], the CORDIC rotation angles. */
static const int32_t cordic_atan[30] = {
    843314857, 497837829, 263043837, 133525159, 67021687, 33543516, 16775851, 8388437,
    4194283, 2097149, 1048576, 524288, 262144, 131072, 65536, 32768, 16384, 8192, 4096,
    2048, 1024, 512, 256, 128, 64, 32, 16, 8, 4, 2,
};

#define FX_PI_Q29 1686629713   /* pi 2^29 */

float gs_fx_atan2_unit(float y, float x)
{
    /* CORDIC vectoring on (|x|, y) with both scaled so that the larger lies in
     * [2^28, 2^29): the 1.65 gain then stays below 2^31 whatever the rotation directions,
     * and the relative resolution is 2^-28; a negative x is reflected at the end */
    const uint32_t sx = fbits(x) >> 31, sy = fbits(y) >> 31;
    float ax = bitsf(fbits(x) & 0x7FFFFFFFu), ys = y;
    uint32_t bx = fbits(ax), by = fbits(y) & 0x7FFFFFFFu, bm, be, i;
    int32_t X, Y, e, zh, z = 0;
    bm = (bx > by) ? bx : by;
    if (bm >= 0x7F800000u) { return bitsf(0x7FC00000u); }  /* NaN or infinite input: NaN */
    if (bm == 0u) { return GS_R(0.0); }                  /* atan2(0, 0) = 0 (either sign) */
    if ((bm >> 23) < 32u) {
        /* larger input below 2^-95: the smaller may be subnormal, which gs_fx_from_real
         * reads as 0; scale both by 2^64 first (exact; never on the flight path) */
        ax *= GS_R(18446744073709551616.0);
        ys *= GS_R(18446744073709551616.0);
        bx = fbits(ax);
        by = fbits(ys) & 0x7FFFFFFFu;
        bm = (bx > by) ? bx : by;
    }
    be = bm >> 23;
    e = (int32_t)be - 125;
    X = gs_fx_from_real(ax, e);
    Y = gs_fx_from_real(ys, e);
    for (i = 0u; i < 30u; ++i) {
        const int32_t xs = X >> i, yv = Y >> i;
        if (Y > 0) { X += yv; Y -= xs; z += cordic_atan[i]; }
        else { X -= yv; Y += xs; z -= cordic_atan[i]; }
    }
    /* the last rotations may end a few units past 0 when y ~ 0: keep the sign of y (an
     * angle from a norm, y >= 0, is never negative) */
    if ((sy == 0u && z < 0) || (sy != 0u && z > 0)) { z = 0; }
    if (sx == 0u) { return gs_fx_to_real(z, 0); }       /* atan2(y, x), in [-pi/2, pi/2] */
    /* x < 0: +-pi - atan2(y, |x|), in Q29 (pi 2^30 exceeds int32) */
    zh = z >> 1;
    return gs_fx_to_real((sy != 0u) ? (-FX_PI_Q29 - zh) : (FX_PI_Q29 - zh), 1);
}

#define FX_PIO2_Q40 INT64_C(1727108826179)   /* pi/2 2^40 */
#define FX_2OPI_Q32 UINT64_C(2734261102)     /* 2/pi 2^32 */

void gs_fx_sincos(float x, float *s, float *c)
{
    const uint32_t b = fbits(x);
    const uint32_t ax = b & 0x7FFFFFFFu;
    const uint32_t Eu = ax >> 23;
    const int32_t E = (int32_t)Eu;
    uint32_t rm, rneg = 0u, n = 0u, sm;
    int32_t re, t, S, C;
    float sr, cr;
    if (E == 0xFF) { *s = x - x; *c = x - x; return; }      /* NaN in, NaN out */
    if (E < 115) { *s = x; *c = GS_R(1.0); return; }         /* |x| < 2^-12: x and 1 are exact floats of sin, cos */
    if (ax <= 0x3F490FDAu) {                                 /* |x| <= pi/4: no reduction */
        rm = (ax & 0x7FFFFFu) | 0x800000u;
        re = E - 150;
    } else {
        /* |x| in Q40 (exact below 2^22 rad; beyond, bounded but inaccurate), minus n pi/2 */
        const int32_t sh = (E > 148 ? 148 : E) - 110;
        const uint32_t mx = (ax & 0x7FFFFFu) | 0x800000u;
        const uint64_t X = (uint64_t)mx << sh;
        int64_t r;
        uint64_t mag;
        n = (uint32_t)((((X >> 32) * FX_2OPI_Q32) + (UINT64_C(1) << 39)) >> 40);
        r = (int64_t)X - (int64_t)n * FX_PIO2_Q40;
        /* n never exceeds round(X / (pi/2)) (both constants and X >> 32 are truncated,
         * and FX_PIO2_Q40 < pi/2 2^40), so r >= -FX_PIO2_Q40 / 2 already; n may be one
         * short, which this corrects */
        if (r > FX_PIO2_Q40 / 2) { r -= FX_PIO2_Q40; n += 1u; }
        rneg = (r < 0) ? 1u : 0u;
        mag = (uint64_t)(rneg != 0u ? -r : r);               /* < 2^40 */
        if ((mag >> 32) != 0u) {
            const int32_t k = 32 - clz32((uint32_t)(mag >> 32));
            rm = (uint32_t)(mag >> k);
            re = k - 40;
        } else {
            rm = (uint32_t)mag;
            re = -40;
        }
    }
    /* t = r^2 in Q30 from r = rm 2^re (rm < 2^32) */
    {
        const int32_t lz = clz32(rm | 1u);
        const uint32_t top = rm << lz;                       /* r = top 2^(re - lz) */
        /* r^2 2^30 = top^2 2^sh; |r| <= pi/4 < 1 with top >= 2^31 gives re - lz < -31, so
         * sh < -32: the shift -sh is positive, and below 64 unless r^2 2^30 rounds to 0 */
        const int32_t sh = 2 * (re - lz) + 30;
        const uint64_t sq = (uint64_t)top * top;             /* < 2^64 */
        t = (sh > -64) ? (int32_t)(sq >> (-sh)) : 0;
        rm = top >> 1;                                       /* keep 31 bits for the product below */
        re = re - lz + 1;
    }
    /* sin r = r S(t), cos r = C(t): Taylor to t^4 and t^5 on |r| <= pi/4 (truncation
     * below 2.3e-9 relative), Horner in Q30 */
    S = 2959;
    S = -213044 + gsx_mul(S, t);
    S = 8947849 + gsx_mul(S, t);
    S = -178956971 + gsx_mul(S, t);
    S = 1073741824 + gsx_mul(S, t);
    C = -296;
    C = 26631 + gsx_mul(C, t);
    C = -1491308 + gsx_mul(C, t);
    C = 44739243 + gsx_mul(C, t);
    C = -536870912 + gsx_mul(C, t);
    C = 1073741824 + gsx_mul(C, t);
    sm = (uint32_t)(((uint64_t)rm * (uint32_t)S) >> 30);
    sr = pack(rneg, sm, re);
    cr = pack(0u, (uint32_t)C, -30);
    switch (n & 3u) {
    case 0u: *s = sr; *c = cr; break;
    case 1u: *s = cr; *c = -sr; break;
    case 2u: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
    if ((b >> 31) != 0u) { *s = -*s; }
}

/* 1/sqrt(u) at the midpoints of the 12 quarter-intervals of u in [1, 4), Q30: the Newton
 * start below (within 5.9 %). */
static const uint32_t rsqrt_seed[12] = {
    1012333500u, 915690104u, 842312387u, 784150157u, 736580814u, 696735698u,
    662727842u, 633258380u, 607400100u, 584471019u, 563956835u, 545461392u,
};

float gs_fx_sqrt(float x)
{
    const uint32_t b = fbits(x);
    const uint32_t Eu = (b >> 23) & 0xFFu;
    int32_t E = (int32_t)Eu;
    uint32_t m = b & 0x7FFFFFu, u, y, r;
    uint64_t N4, d;
    uint32_t i;
    if ((b & 0x7FFFFFFFu) == 0u) { return x; }              /* +-0 */
    if ((b >> 31) != 0u) { return bitsf(0x7FC00000u); }     /* negative, -Inf, -NaN */
    if (E == 0xFF) { return x; }                             /* +Inf, NaN */
    if (E == 0) {                                            /* subnormal: normalise */
        const int32_t lz = clz32(m) - 8;
        m <<= lz;
        E = 1 - lz;
    }
    m = (m & 0x7FFFFFu) | 0x800000u;                         /* x = m 2^(E - 150) */
    E -= 127;
    if ((E & 1) != 0) { m <<= 1; E -= 1; }                   /* x = m 2^-23 2^E, E even, u = m 2^-23 in [1, 4) */
    u = m << 6;                                              /* u in Q29 */
    y = rsqrt_seed[(m >> 21) - 4u];                          /* 1/sqrt(u), Q30 */
    for (i = 0u; i < 3u; ++i) {                              /* y (3 - u y^2) / 2: error 5.9e-2, 5.3e-3, 4.2e-5, 2.7e-9 */
        const uint32_t y2 = (uint32_t)(((uint64_t)y * y) >> 30);          /* Q30 */
        const uint32_t uy2 = (uint32_t)(((uint64_t)u * y2) >> 29);        /* Q30, about 1 */
        y = (uint32_t)(((uint64_t)y * (0xC0000000u - uy2)) >> 31);
    }
    r = (uint32_t)((((uint64_t)u * y) + (UINT64_C(1) << 35)) >> 36);  /* sqrt(u) 2^23, within one unit */
    /* round to nearest: r = sqrt(N) rounded, N = m 2^23; (2r - 1)^2 <= 4N < (2r + 1)^2 */
    N4 = (uint64_t)m << 25;
    d = 2u * (uint64_t)r + 1u;
    if (d * d <= N4) { r += 1u; }
    d = 2u * (uint64_t)r - 1u;
    if (d * d > N4) { r -= 1u; }
    {
        const int32_t Eo = E / 2 + 127;                      /* in [52, 190] */
        return bitsf(((uint32_t)Eo << 23) | (r & 0x7FFFFFu));
    }
}

#else
typedef int gs_math_double_build_has_no_integer_kernels;
#endif /* GS_REAL_DOUBLE */
