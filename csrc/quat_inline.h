/* Internal, unchecked quaternion kernels shared by the flight modules (not installed).
 * Public, checked versions are in include/geoslew/quat.h. */
#ifndef GEOSLEW_QUAT_INLINE_H
#define GEOSLEW_QUAT_INLINE_H

#include "geoslew/gsmath.h"

#include <string.h>

static inline void gsq_mul(const gs_real_t p[4], const gs_real_t q[4], gs_real_t o[4])
{
    const gs_real_t r0 = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
    const gs_real_t r1 = p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2];
    const gs_real_t r2 = p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1];
    const gs_real_t r3 = p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0];
    o[0] = r0; o[1] = r1; o[2] = r2; o[3] = r3;
}

/** p (x) q for unit p, q: the Q30 kernel under GS_FIXED_KERNELS (no float arithmetic),
 *  else gsq_mul. o may alias p or q. */
static inline void gsq_mul_unit(const gs_real_t p[4], const gs_real_t q[4], gs_real_t o[4])
{
#ifdef GS_FIXED_KERNELS
    gs_fx_qmul(p, q, o);
#else
    gsq_mul(p, q, o);
#endif
}

static inline void gsq_conj(const gs_real_t q[4], gs_real_t o[4])
{
    o[0] = q[0]; o[1] = -q[1]; o[2] = -q[2]; o[3] = -q[3];
}

static inline gs_real_t gsq_dot4(const gs_real_t a[4], const gs_real_t b[4])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

static inline gs_real_t gsv_dot(const gs_real_t a[3], const gs_real_t b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/** Nonzero when every component of a body rate is within GS_RATE_MAX (false for NaN). */
static inline int gsv_rates_ok(const gs_real_t w[3])
{
    return gs_abs_le(w[0], GS_RATE_MAX) && gs_abs_le(w[1], GS_RATE_MAX) && gs_abs_le(w[2], GS_RATE_MAX);
}

static inline gs_real_t gsv_norm(const gs_real_t a[3]) { return gs_sqrt(gsv_dot(a, a)); }

static inline void gsv_cross(const gs_real_t a[3], const gs_real_t b[3], gs_real_t o[3])
{
    const gs_real_t x = a[1] * b[2] - a[2] * b[1];
    const gs_real_t y = a[2] * b[0] - a[0] * b[2];
    const gs_real_t z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}

/** R(q) v for a unit q: v + 2 q0 (qv x v) + 2 qv x (qv x v). */
static inline void gsq_rotate(const gs_real_t q[4], const gs_real_t v[3], gs_real_t o[3])
{
    gs_real_t t[3], u[3];
    gsv_cross(&q[1], v, t);
    t[0] *= GS_R(2.0); t[1] *= GS_R(2.0); t[2] *= GS_R(2.0);
    gsv_cross(&q[1], t, u);
    o[0] = v[0] + q[0] * t[0] + u[0];
    o[1] = v[1] + q[0] * t[1] + u[1];
    o[2] = v[2] + q[0] * t[2] + u[2];
}

/** R(q) v for a unit q: the Q30 kernel under GS_FIXED_KERNELS, else gsq_rotate. */
static inline void gsq_rotate_unit(const gs_real_t q[4], const gs_real_t v[3], gs_real_t o[3])
{
#ifdef GS_FIXED_KERNELS
    gs_fx_qrotate(q, v, o);
#else
    gsq_rotate(q, v, o);
#endif
}

/** exp of a rotation vector, unchecked. */
static inline void gsq_exp(const gs_real_t v[3], gs_real_t o[4])
{
    const gs_real_t n = gsv_norm(v);
    gs_real_t s, c, k;
    gs_sincos(GS_R(0.5) * n, &s, &c);
    /* sin(n/2)/n, with its series below n = 1e-3 (relative error < 1e-13) */
    k = (n > GS_R(1.0e-3)) ? s / n : GS_R(0.5) * (GS_R(1.0) - n * n * GS_R(0.041666666666666667));
    o[0] = c; o[1] = k * v[0]; o[2] = k * v[1]; o[3] = k * v[2];
}

/** Validate and re-normalise a unit quaternion input: GS_OK, GS_ERR_NONFINITE or GS_ERR_NOT_UNIT. */
static inline gs_status_t gsq_check_unit(const gs_real_t q[4], gs_real_t o[4])
{
    gs_real_t n2, k;
    if (!gs_all_finite(q, 4u)) { return GS_ERR_NONFINITE; }
    n2 = gsq_dot4(q, q);
    /* |‖q‖ - 1| <= tol  <=>  (1 - tol)^2 <= ‖q‖^2 <= (1 + tol)^2, no square root needed */
    if (gs_lt(n2, (GS_R(1.0) - GS_QUAT_NORM_TOL) * (GS_R(1.0) - GS_QUAT_NORM_TOL)) ||
        gs_lt((GS_R(1.0) + GS_QUAT_NORM_TOL) * (GS_R(1.0) + GS_QUAT_NORM_TOL), n2)) {
        return GS_ERR_NOT_UNIT;   /* n2 is finite or +Inf here: the inputs were checked finite */
    }
    /* already unit to 1e-4 (the common case): one Newton step from 1 leaves a relative
     * error below 3.8e-9; otherwise the full rsqrt */
    k = gs_abs_lt(n2 - GS_R(1.0), GS_R(1.0e-4)) ? GS_R(1.5) - GS_R(0.5) * n2 : gs_rsqrt_near1(n2);
    o[0] = q[0] * k; o[1] = q[1] * k; o[2] = q[2] * k; o[3] = q[3] * k;
    return GS_OK;
}

static inline void gs_copy(const gs_real_t *src, gs_real_t *dst, uint32_t n)
{
    uint32_t i;
    for (i = 0u; i < n; ++i) { dst[i] = src[i]; }
}

/** The output check the public functions end with: GS_OK when all n results are finite,
 *  else GS_ERR_NONFINITE (an overflow, or an instance changed since its init). */
static inline gs_status_t gsq_finite(const gs_real_t *r, uint32_t n)
{
    return (gs_all_finite(r, n) != 0) ? GS_OK : GS_ERR_NONFINITE;
}

/** 1 when the n reals laid out one after another from base are all finite: a run of real
 *  members of a configuration struct, read through memcpy (the run spans several members;
 *  its layout is asserted where it is used). */
static inline int gsq_reals_finite_at(const void *base, uint32_t n)
{
    const unsigned char *b = (const unsigned char *)base;
    uint32_t i;
    for (i = 0u; i < n; ++i) {
        gs_real_t x;
        memcpy(&x, b + (size_t)i * sizeof x, sizeof x);
        if (!gs_isfinite(x)) { return 0; }
    }
    return 1;
}

/** Output check, then the copy: out gets the n results r only when all are finite (on
 *  GS_ERR_NONFINITE it is untouched). */
static inline gs_status_t gsq_put_finite(const gs_real_t *r, gs_real_t *out, uint32_t n)
{
    const gs_status_t st = gsq_finite(r, n);
    if (st == GS_OK) {
        uint32_t i;
        for (i = 0u; i < n; ++i) { out[i] = r[i]; }   /* gs_copy, written out (one call level less) */
    }
    return st;
}

#endif /* GEOSLEW_QUAT_INLINE_H */
