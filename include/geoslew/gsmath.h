/**
 * @file gsmath.h
 * @brief The one math layer: every transcendental call in geoslew goes through here.
 *
 * Replace this header (define GS_MATH_CUSTOM and provide the same inline functions)
 * to drop in a fast or fixed-point implementation.
 */
#ifndef GEOSLEW_GSMATH_H
#define GEOSLEW_GSMATH_H

#include "geoslew/config.h"

#include "geoslew/types.h"

/* GS_FIXED_KERNELS: integer (fixed-point) kernels for float32 builds on cores without an
 * FPU, where every float operation is a library call: this layer's sin/cos and square
 * root, and the coning stepper's state (coning.h). The choice is made when the library is
 * configured and recorded in geoslew/config.h (GS_CONFIG_FIXED_KERNELS), so that every
 * program compiled against these headers sees the library's struct layouts: CMake turns it
 * on for float32 ARM targets without __ARM_FP (Cortex-M3) and for -DGS_SOFT_KERNELS=ON in
 * any float32 build (the host's `SOFT` test binding); never in the double build. */

#ifndef GS_REAL_DOUBLE
/** Q30 fixed point: v represents v 2^-30 (times 2^e where a scale exponent e is given). */
typedef int32_t gs_q30_t;

/* The integer kernels are total: every input, in contract or not, gives a defined result
 * (stated for each below) and no undefined behaviour; no integer expression can overflow
 * (checked under UBSan by tests/test_totality.py). They cannot fail, so they return their
 * result rather than a status; the checked public functions validate before calling them. */

/**
 * @brief Real to Q30 with a scale exponent: round(x 2^(30-e)) (ties away from zero).
 * @param[in] x real value, |x| < 2^(e+1); larger |x|, NaN and Inf saturate to
 *              +-(2^31 - 1) (the sign of x, also for NaN); a subnormal x reads as 0.
 * @param[in] e scale exponent, any value.
 * @return the Q30 value, never INT32_MIN.
 */
gs_q30_t gs_fx_from_real(float x, int32_t e);
/**
 * @brief Q30 to real: v 2^(e-30), rounded to nearest even; results below 2^-126 flush to a
 *        signed zero, above FLT_MAX give +-Inf.
 * @param[in] v Q30 value, any.
 * @param[in] e scale exponent, any.
 * @return the real value.
 */
float gs_fx_to_real(gs_q30_t v, int32_t e);
/**
 * @brief sin x and cos x in integer arithmetic (reduction by pi/2 in Q40, Taylor
 *        polynomials in Q30): within 4e-8 absolute for |x| < 7e4 rad (as sinf/cosf), 5e-7
 *        below 2^22 rad, bounded (|s|, |c| <= 1, s^2 + c^2 within 1e-6 of 1) but not
 *        accurate beyond.
 * @param[in]  x angle [rad].
 * @param[out] s sin x (NaN for NaN or Inf x); must not alias c.
 * @param[out] c cos x (NaN for NaN or Inf x).
 */
void gs_fx_sincos(float x, float *s, float *c);
/**
 * @brief Quaternion product p (x) q in Q30 for unit p, q (norms within GS_QUAT_NORM_TOL of
 *        1): within 6e-8 per component of the exact product (6.6e-8 for a component beyond
 *        1 in magnitude, where floats are 1.2e-7 apart). Outside the kernel's range (a
 *        norm above 1.00195, a NaN or Inf component) every component of o is NaN.
 * @param[in]  p left factor, unit.
 * @param[in]  q right factor, unit.
 * @param[out] o the product; may alias p or q.
 */
void gs_fx_qmul(const float p[4], const float q[4], float o[4]);
/**
 * @brief R(q) v for a unit q and a finite v, in Q30 with v scaled by its largest
 *        component: within 7e-8 |v| per component of the exact rotation for |v| above
 *        2^-100 (components below 2^-126 count as zero). For a q of norm above 1.00195 or a
 *        non-finite q or v every component of o is NaN.
 * @param[in]  q unit quaternion.
 * @param[in]  v finite vector.
 * @param[out] o the rotated vector; may alias v.
 */
void gs_fx_qrotate(const float q[4], const float v[3], float o[3]);
/**
 * @brief atan2(y, x) by integer CORDIC on (|x|, y) scaled to the larger one, for any finite
 *        y, x (its flight use: the half angle of a quaternion from the norm of its vector
 *        part and its |scalar| part, x >= 0): within 1.2e-7 rad for x >= 0 (angles resolve to
 *        about 4e-9 rad), within 2.5e-7 rad for x < 0 (+-pi minus that angle, in Q29).
 * @param[in] y finite.
 * @param[in] x finite.
 * @return the angle [rad]; 0 for (0, 0) of either sign, NaN when y or x is NaN or infinite.
 */
float gs_fx_atan2_unit(float y, float x);
/**
 * @brief Correctly rounded square root in integer arithmetic (Newton on 1/sqrt in Q30,
 *        then an exact rounding check).
 * @param[in] x the operand.
 * @return sqrt(x); +-0 for +-0, +Inf for +Inf, NaN for NaN and x < 0 (also -Inf).
 */
float gs_fx_sqrt(float x);
#endif

#include <string.h>   /* memcpy: the bit-pattern helpers below, in every configuration */

#ifndef GS_MATH_CUSTOM
#include <math.h>

/* The inline helpers below are total as well: gs_sqrt, gs_atan2, gs_acos, gs_fabs and
 * gs_sincos are the C library's (or the integer kernels', see above) with their IEEE
 * results for NaN, Inf and out-of-domain arguments (NaN; gs_sincos of Inf is NaN); the
 * compare helpers are integer or float compares, defined for every bit pattern. */

#ifdef GS_REAL_DOUBLE
static inline gs_real_t gs_sqrt(gs_real_t x) { return sqrt(x); }
static inline gs_real_t gs_atan2(gs_real_t y, gs_real_t x) { return atan2(y, x); }
static inline gs_real_t gs_acos(gs_real_t x) { return acos(x); }
static inline gs_real_t gs_fabs(gs_real_t x) { return fabs(x); }
static inline void gs_sincos(gs_real_t x, gs_real_t *s, gs_real_t *c) { *s = sin(x); *c = cos(x); }
/** e^x (exp / expf). @param x argument @return e^x (+Inf on overflow, 0 on underflow, NaN for NaN) */
static inline gs_real_t gs_exp(gs_real_t x) { return exp(x); }
/** tanh x (tanh / tanhf). @param x argument @return tanh x in [-1, 1] (NaN for NaN) */
static inline gs_real_t gs_tanh(gs_real_t x) { return tanh(x); }
#elif defined(GS_FIXED_KERNELS)
static inline gs_real_t gs_sqrt(gs_real_t x) { return gs_fx_sqrt(x); }
static inline gs_real_t gs_atan2(gs_real_t y, gs_real_t x) { return atan2f(y, x); }
static inline gs_real_t gs_acos(gs_real_t x) { return acosf(x); }
static inline gs_real_t gs_fabs(gs_real_t x) { return fabsf(x); }
static inline void gs_sincos(gs_real_t x, gs_real_t *s, gs_real_t *c) { gs_fx_sincos(x, s, c); }
/** e^x (exp / expf). @param x argument @return e^x (+Inf on overflow, 0 on underflow, NaN for NaN) */
static inline gs_real_t gs_exp(gs_real_t x) { return expf(x); }
/** tanh x (tanh / tanhf). @param x argument @return tanh x in [-1, 1] (NaN for NaN) */
static inline gs_real_t gs_tanh(gs_real_t x) { return tanhf(x); }
#else
static inline gs_real_t gs_sqrt(gs_real_t x) { return sqrtf(x); }
static inline gs_real_t gs_atan2(gs_real_t y, gs_real_t x) { return atan2f(y, x); }
static inline gs_real_t gs_acos(gs_real_t x) { return acosf(x); }
static inline gs_real_t gs_fabs(gs_real_t x) { return fabsf(x); }
static inline void gs_sincos(gs_real_t x, gs_real_t *s, gs_real_t *c) { *s = sinf(x); *c = cosf(x); }
/** e^x (exp / expf). @param x argument @return e^x (+Inf on overflow, 0 on underflow, NaN for NaN) */
static inline gs_real_t gs_exp(gs_real_t x) { return expf(x); }
/** tanh x (tanh / tanhf). @param x argument @return tanh x in [-1, 1] (NaN for NaN) */
static inline gs_real_t gs_tanh(gs_real_t x) { return tanhf(x); }
#endif

/** sin x and cos x (NaN, Inf and |x| > 1e4 rad take gs_sincos): on float32 builds with an
 *  FPU, a quadrant reduction with a three-part pi/2 (Cody-Waite) and Taylor polynomials of
 *  degree 9/10 on [-pi/4, pi/4] (truncation < 2e-9; within 2e-7 of sinf/cosf over the
 *  range), a fraction of newlib's sinf + cosf on Cortex-M4F; elsewhere (double,
 *  GS_FIXED_KERNELS) it is gs_sincos. s and c must not alias.
 *  @param x angle [rad], any value
 *  @param s sin x (output; NaN for NaN or Inf x)
 *  @param c cos x (output; NaN for NaN or Inf x) */
static inline void gs_sincos_fast(gs_real_t x, gs_real_t *s, gs_real_t *c)
{
#if defined(GS_REAL_DOUBLE) || defined(GS_FIXED_KERNELS)
    gs_sincos(x, s, c);
#else
    if (!(x <= 1.0e4f && x >= -1.0e4f)) { gs_sincos(x, s, c); return; }
    const float k = (x >= 0.0f) ? x * 0.63661977236758134f + 0.5f : x * 0.63661977236758134f - 0.5f;
    const int32_t q = (int32_t)k;
    const float fq = (float)q;
    /* Cody-Waite: pi/2 = 1.5703125 (9 bits: q c1 exact for |q| < 2^15) + c2 + c3 */
    const float r = ((x - fq * 1.5703125f) - fq * 4.8382679233e-4f) - fq * 2.5632829e-12f;
    const float r2 = r * r;
    const float sp = r * (1.0f + r2 * (-1.6666667e-1f + r2 * (8.3333333e-3f + r2 * (-1.9841270e-4f + r2 * 2.7557319e-6f))));
    const float cp = 1.0f + r2 * (-0.5f + r2 * (4.1666667e-2f + r2 * (-1.3888889e-3f + r2 * (2.4801587e-5f + r2 * -2.7557319e-7f))));
    switch (q & 3) {
    case 0: *s = sp; *c = cp; break;
    case 1: *s = cp; *c = -sp; break;
    case 2: *s = -sp; *c = -cp; break;
    default: *s = -cp; *c = sp; break;
    }
#endif
}

/** Nonzero when x is neither NaN nor infinite: an exponent-bits test, which costs a few
 *  integer instructions where floating-point compares are software helpers (Cortex-M3). */
static inline int gs_isfinite(gs_real_t x)
{
#ifdef GS_REAL_DOUBLE
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return ((b >> 52) & 0x7FFu) != 0x7FFu;
#else
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    return ((b >> 23) & 0xFFu) != 0xFFu;
#endif
}

/** Nonzero when a and b have the same bit pattern (for finite values: a == b, except
 *  that -0 and +0 differ; NaNs compare by payload); integer work where float compares are
 *  software helpers. The patterns are compared as integers, not with memcmp on the floats
 *  (MISRA C:2012 rule 21.16). */
static inline int gs_same_bits(gs_real_t a, gs_real_t b)
{
#ifdef GS_REAL_DOUBLE
    uint64_t ba, bb;
#else
    uint32_t ba, bb;
#endif
    memcpy(&ba, &a, sizeof ba);
    memcpy(&bb, &b, sizeof bb);
    return (ba == bb) ? 1 : 0;
}

/** 1/sqrt(x) for x within 1% of 1 (re-normalising a nearly unit quaternion): the square
 *  root where it is cheap, else (GS_FIXED_KERNELS) three Newton steps from 1 (relative
 *  error < 1e-11, no square root). Any other x gives the IEEE result of the same
 *  arithmetic (finite but not 1/sqrt(x) far from 1 under GS_FIXED_KERNELS; NaN for NaN). */
static inline gs_real_t gs_rsqrt_near1(gs_real_t x)
{
#if defined(GS_FIXED_KERNELS)
    gs_real_t k = GS_R(1.5) - GS_R(0.5) * x;
    k = k * (GS_R(1.5) - GS_R(0.5) * x * k * k);
    return k * (GS_R(1.5) - GS_R(0.5) * x * k * k);
#else
    return GS_R(1.0) / gs_sqrt(x);
#endif
}
#endif /* GS_MATH_CUSTOM */

/** Keeps a helper out of line so its locals do not add to every caller's stack frame. */
#if defined(__GNUC__)
#define GS_NOINLINE __attribute__((noinline))
#else
#define GS_NOINLINE
#endif

/** pi in gs_real_t. */
#define GS_PI GS_R(3.14159265358979323846)
/** 2 pi in gs_real_t. */
#define GS_TWO_PI GS_R(6.28318530717958647692)

/* min, max, clamp: plain float compares, defined for NaN (a NaN operand may be returned). */
static inline gs_real_t gs_min(gs_real_t a, gs_real_t b) { return a < b ? a : b; }
static inline gs_real_t gs_max(gs_real_t a, gs_real_t b) { return a > b ? a : b; }
static inline gs_real_t gs_clamp(gs_real_t x, gs_real_t lo, gs_real_t hi) { return x < lo ? lo : (x > hi ? hi : x); }

/** sin(x)/x, accurate near 0 (series below |x| = 1e-2 in float, 1e-4 in double); NaN for
 *  NaN or Inf x. */
static inline gs_real_t gs_sinc(gs_real_t x)
{
    gs_real_t s, c;
#ifdef GS_REAL_DOUBLE
    if (gs_fabs(x) < 1.0e-4) { return 1.0 - x * x / 6.0; }
#else
    if (gs_fabs(x) < 1.0e-2f) { return 1.0f - x * x * (1.0f / 6.0f) * (1.0f - x * x * 0.05f); }
#endif
    gs_sincos(x, &s, &c);
    (void)c;
    return s / x;
}

/* Compares on the validated hot paths. Under GS_FIXED_KERNELS a float compare is a
 * 25-30-instruction library call, these are integer compares of the bit patterns; the
 * results are the float compares' for every non-NaN operand, except that -0 orders below
 * +0 in gs_lt and gs_clamp_finite. Elsewhere they are the plain float compares. */
#if defined(__GNUC__)
/** static inline, forced inline where the compiler allows it. */
#define GS_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
/** static inline (compilers without the always_inline attribute). */
#define GS_ALWAYS_INLINE static inline
#endif
#ifdef GS_FIXED_KERNELS
/** Unsigned key ordered as the floats are (non-NaN x): ~b for negative x, b | 2^31
 *  otherwise, without a branch (0 - sign is all ones for negative x). */
GS_ALWAYS_INLINE uint32_t gs_order_key(gs_real_t x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    return b ^ ((0u - (b >> 31)) | 0x80000000u);
}

GS_ALWAYS_INLINE uint32_t gs_abs_bits(gs_real_t x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    return b & 0x7FFFFFFFu;
}

/** a < b for non-NaN a, b. */
GS_ALWAYS_INLINE int gs_lt(gs_real_t a, gs_real_t b) { return gs_order_key(a) < gs_order_key(b); }
/** |x| <= c for c >= 0 (false for NaN x). */
GS_ALWAYS_INLINE int gs_abs_le(gs_real_t x, gs_real_t c) { return gs_abs_bits(x) <= gs_abs_bits(c); }
/** |x| < c for c >= 0 (false for NaN x). */
GS_ALWAYS_INLINE int gs_abs_lt(gs_real_t x, gs_real_t c) { return gs_abs_bits(x) < gs_abs_bits(c); }
/** atan2(y, x) for finite y, x >= 0: the CORDIC kernel. */
static inline gs_real_t gs_atan2_unit(gs_real_t y, gs_real_t x) { return gs_fx_atan2_unit(y, x); }
#else
static inline int gs_lt(gs_real_t a, gs_real_t b) { return a < b; }
static inline int gs_abs_le(gs_real_t x, gs_real_t c) { return gs_fabs(x) <= c; }
static inline int gs_abs_lt(gs_real_t x, gs_real_t c) { return gs_fabs(x) < c; }
static inline gs_real_t gs_atan2_unit(gs_real_t y, gs_real_t x) { return gs_atan2(y, x); }
#endif

/**
 * @brief gs_clamp for validated (non-NaN) inputs, through gs_lt.
 * @param[in] x  value.
 * @param[in] lo lower bound.
 * @param[in] hi upper bound, >= lo.
 * @return x limited to [lo, hi].
 */
GS_ALWAYS_INLINE gs_real_t gs_clamp_finite(gs_real_t x, gs_real_t lo, gs_real_t hi)
{
    return gs_lt(x, lo) ? lo : (gs_lt(hi, x) ? hi : x);
}

/** Nonzero when all n values are finite (1 for n = 0). */
static inline int gs_all_finite(const gs_real_t *x, uint32_t n)
{
    uint32_t i;
    for (i = 0u; i < n; ++i) {
        if (!gs_isfinite(x[i])) { return 0; }
    }
    return 1;
}

/** x - 2 pi k for the nearest integer k (Cody-Waite with 2 pi = 201/32 + C2, k 201/32 exact
 *  for |k| < 2^15), for |x| in (pi, 2e5); other x (NaN, Inf included) unchanged. Sines of the
 *  result equal those of x to ~1e-7 rad in float and cost what a small argument costs (the
 *  library sin/cos take a slow path for large arguments). Added by the planner (issue 10). */
static inline gs_real_t gs_reduce_2pi(gs_real_t x)
{
    gs_real_t kf;
    int32_t k;
    if (!(gs_fabs(x) > GS_PI) || !(gs_fabs(x) < GS_R(2.0e5))) { return x; }
    kf = x / GS_TWO_PI;
    k = (int32_t)(kf + ((kf >= GS_R(0.0)) ? GS_R(0.5) : -GS_R(0.5)));   /* |kf| < 3.2e4: checked above */
    kf = (gs_real_t)k;
    return (x - kf * GS_R(6.28125)) - kf * GS_R(1.9353071795864769e-3);
}

#endif /* GEOSLEW_GSMATH_H */
