/* Shared helpers of the libFuzzer harnesses (fuzz/README.md): an input reader that turns
 * the fuzzer's bytes into geoslew arguments, and the invariant checks (abort on violation).
 *
 * Every harness is built in three configurations (float, soft = GS_SOFT_KERNELS, double =
 * GS_REAL_DOUBLE) with -fsanitize=fuzzer,address,undefined,float-cast-overflow
 * -fno-sanitize-recover=all, so undefined behaviour anywhere in the library aborts too. */
#ifndef GEOSLEW_FUZZ_COMMON_H
#define GEOSLEW_FUZZ_COMMON_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geoslew/types.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- invariant checks ------------------------------------------------------------- */

#define FZ_CHECK(cond, ...)                                                              \
    do {                                                                                 \
        if (!(cond)) {                                                                   \
            fprintf(stderr, "geoslew fuzz: INVARIANT VIOLATED %s:%d: %s: ", __FILE__,    \
                    __LINE__, #cond);                                                    \
            fprintf(stderr, __VA_ARGS__);                                                \
            fprintf(stderr, "\n");                                                       \
            abort();                                                                     \
        }                                                                                \
    } while (0)

/** Nonzero when st is a status the library documents (named by gs_status_str). Positive
 *  values are accepted only where the caller allows them (GS_PENDING of a resumable call). */
static inline int fz_status_known(gs_status_t st, int allow_positive)
{
    const char *unknown = gs_status_str((gs_status_t)-100000);
    const char *s = gs_status_str(st);
    if (s == 0) { return 0; }
    if ((int)st > 0 && !allow_positive) { return 0; }
    return strcmp(s, unknown) != 0;
}

#define FZ_STATUS(st) FZ_CHECK(fz_status_known((st), 0), "status %d", (int)(st))

static inline int fz_finite(gs_real_t x) { return isfinite((double)x) != 0; }

static inline int fz_all_finite(const gs_real_t *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!fz_finite(x[i])) { return 0; }
    }
    return 1;
}

#define FZ_FINITE(p, n) FZ_CHECK(fz_all_finite((p), (n)), "non-finite output %s", #p)

/** Relative precision of gs_real_t (float or double), for rounding allowances. */
#ifdef GS_REAL_DOUBLE
#define FZ_EPS DBL_EPSILON
#define FZ_REAL_MAX DBL_MAX
#define FZ_TINY 1e-300
#define FZ_DENORM 4.9406564584124654e-324
#else
#define FZ_EPS ((double)FLT_EPSILON)
#define FZ_REAL_MAX ((double)FLT_MAX)
/** Absolute rounding allowance where products of subnormals enter (float: ~ FLT_MIN / 10). */
#define FZ_TINY 1e-36
/** The smallest subnormal: the rounding step of results below the normal range. */
#define FZ_DENORM 1.401298464324817e-45
#endif

/** 2-norm in double, scaled by the largest component (no overflow for finite x). */
static inline double fz_norm(const gs_real_t *x, size_t n)
{
    double s = 0.0, m = 0.0;
    size_t i;
    for (i = 0; i < n; ++i) { m = fmax(m, fabs((double)x[i])); }
    if (!(m > 0.0) || !isfinite(m)) { return m; }
    for (i = 0; i < n; ++i) { const double y = (double)x[i] / m; s += y * y; }
    return m * sqrt(s);
}

/** A byte copy of an output buffer, to check "untouched on error". */
typedef struct {
    const void *p;
    size_t n;
    unsigned char copy[2048];
} fz_guard_t;

static inline void fz_guard(fz_guard_t *g, const void *p, size_t n)
{
    FZ_CHECK(n <= sizeof g->copy, "guard too small for %zu bytes", n);
    g->p = p;
    g->n = n;
    memcpy(g->copy, p, n);
}

static inline int fz_untouched(const fz_guard_t *g) { return memcmp(g->copy, g->p, g->n) == 0; }

#define FZ_UNTOUCHED(g, st) FZ_CHECK(fz_untouched(g), "output written on error status %d", (int)(st))

/* ---- input reader ----------------------------------------------------------------- */

typedef struct {
    const uint8_t *d;
    size_t n, i;
} fz_t;

static inline fz_t fz_init(const uint8_t *d, size_t n)
{
    fz_t f;
    f.d = d; f.n = n; f.i = 0;
    return f;
}

static inline int fz_more(const fz_t *f) { return f->i < f->n; }

static inline uint8_t fz_u8(fz_t *f) { return (f->i < f->n) ? f->d[f->i++] : 0u; }

static inline uint16_t fz_u16(fz_t *f)
{
    const uint16_t a = fz_u8(f);
    return (uint16_t)(a | (uint16_t)(fz_u8(f) << 8));
}

static inline uint32_t fz_u32(fz_t *f)
{
    const uint32_t a = fz_u16(f);
    return a | ((uint32_t)fz_u16(f) << 16);
}

static inline uint64_t fz_u64(fz_t *f)
{
    const uint64_t a = fz_u32(f);
    return a | ((uint64_t)fz_u32(f) << 32);
}

static inline int32_t fz_i32(fz_t *f) { return (int32_t)fz_u32(f); }

/** Values where contracts change: zeros, units, limits (GS_RATE_MAX, GS_PHASE_MAX), the
 *  ends of the float range, subnormals, NaN, infinities, and inputs the review used. */
static const double fz_specials[32] = {
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, NAN, INFINITY,
    -INFINITY, 3.4028234663852886e38, -3.4028234663852886e38, 1.1754943508222875e-38,
    1.401298464324817e-45, 1.0e-3, 1.0e-4, 10.0,
    10.000001, 3.14159265358979, 6.28318530717959, 1024.0,
    1.0e6, 1.0e10, 1.03e-40, 7.5e37,
    0.7071068, 1.0e-20, 0.0109, 0.05,
    100.0, 1.0e4, 1.0e-8, DBL_MAX,
};

/** One real: raw bits, a special value, or a moderate value m 2^k (|m| < 2^15, -40 <= k < 24). */
static inline gs_real_t fz_real(fz_t *f)
{
    const uint8_t sel = fz_u8(f);
    if (sel < 0x20u) {
#ifdef GS_REAL_DOUBLE
        const uint64_t b = fz_u64(f);
        double x;
        memcpy(&x, &b, sizeof x);
        return x;
#else
        const uint32_t b = fz_u32(f);
        float x;
        memcpy(&x, &b, sizeof x);
        return x;
#endif
    }
    if (sel < 0x40u) {
        const double v = fz_specials[sel & 31u];
        /* (float) of a double beyond the float range is undefined: give the infinity */
        if (isfinite(v) && fabs(v) > FZ_REAL_MAX) { return (gs_real_t)copysign((double)INFINITY, v); }
        return (gs_real_t)v;
    }
    {
        const int16_t m = (int16_t)fz_u16(f);
        const int k = (int)(sel & 0x3Fu) - 40;
        return (gs_real_t)ldexp((double)m, k);
    }
}

/* One argument: a selector byte below raw_below gives fz_real (raw bits, specials, moderate
 * values), below zero_below 0, else a 16-bit fraction on a log scale inside [lo, hi] (lo > 0;
 * zero_below == raw_below: never 0). */
static inline gs_real_t fz_real_log(fz_t *f, uint8_t raw_below, uint8_t zero_below, double lo, double hi)
{
    const uint8_t m = fz_u8(f);
    if (m < raw_below) { return fz_real(f); }
    if (m < zero_below) { return 0; }
    {
        const double u = (double)fz_u16(f) / 65535.0;
        double v = exp(log(lo) + u * (log(hi) - log(lo)));
        if (v > hi) { v = hi; }
        if (v < lo) { v = lo; }
        return (gs_real_t)v;
    }
}

/** A positive moderate real (for inertias, gains, limits): mostly positive, sometimes anything. */
static inline gs_real_t fz_pos(fz_t *f)
{
    const gs_real_t x = fz_real(f);
    return (fz_finite(x) && x < 0) ? -x : x;
}

static inline void fz_reals(fz_t *f, gs_real_t *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) { x[i] = fz_real(f); }
}

/** A quaternion: unit (normalised from four reals, optionally perturbed by up to twice the
 *  norm tolerance), raw, or one of a few fixed attitudes. */
static inline void fz_quat(fz_t *f, gs_real_t q[4])
{
    const uint8_t mode = fz_u8(f);
    size_t i;
    if (mode < 0xC0u) {
        double v[4], n = 0.0;
        for (i = 0; i < 4; ++i) { v[i] = (double)(int16_t)fz_u16(f); n += v[i] * v[i]; }
        if (n == 0.0) { v[0] = 1.0; n = 1.0; }
        n = sqrt(n);
        for (i = 0; i < 4; ++i) { q[i] = (gs_real_t)(v[i] / n); }
        if (mode >= 0xA0u) {       /* scale by 1 + s, |s| up to 2e-3 */
            const double s = (double)(int8_t)fz_u8(f) * (2.0e-3 / 127.0);
            for (i = 0; i < 4; ++i) { q[i] = (gs_real_t)((double)q[i] * (1.0 + s)); }
        }
    } else if (mode < 0xE0u) {
        fz_reals(f, q, 4);
    } else {
        static const double fixed[8][4] = {
            {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1},
            {0.7071068, 0.7071068, 0, 0}, {0.5, 0.5, 0.5, 0.5}, {-1, 0, 0, 0}, {0.7071068, 0, 0, -0.7071068},
        };
        for (i = 0; i < 4; ++i) { q[i] = (gs_real_t)fixed[mode & 7u][i]; }
    }
}

/** |‖q‖ - 1| <= tol. */
static inline int fz_unit(const gs_real_t q[4], double tol) { return fabs(fz_norm(q, 4) - 1.0) <= tol; }

#endif /* GEOSLEW_FUZZ_COMMON_H */
