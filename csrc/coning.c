/* Coning motion: evaluation, the stepper, grids (include/geoslew/coning.h); the set-up,
 * gs_coning_setup, is in coning_setup.c. */
#include "geoslew/coning.h"
#include "quat_inline.h"
#ifdef GS_FIXED_KERNELS
#include "fixed_inline.h"
#endif

/* q = (ca q_i + sa qa) (x) [cb, sb, 0, 0]; w from cos/sin of b t = (cb^2 - sb^2, 2 cb sb). */
static void coning_compose(const gs_coning_t *m, gs_real_t ca, gs_real_t sa, gs_real_t cb,
                           gs_real_t sb, gs_real_t q[4], gs_real_t w[3])
{
    if (q != 0) {
        const gs_real_t e0 = ca * m->q_i[0] + sa * m->qa[0];
        const gs_real_t e1 = ca * m->q_i[1] + sa * m->qa[1];
        const gs_real_t e2 = ca * m->q_i[2] + sa * m->qa[2];
        const gs_real_t e3 = ca * m->q_i[3] + sa * m->qa[3];
        q[0] = e0 * cb - e1 * sb;
        q[1] = e0 * sb + e1 * cb;
        q[2] = e2 * cb + e3 * sb;
        q[3] = e3 * cb - e2 * sb;
    }
    if (w != 0) {
        const gs_real_t c = cb * cb - sb * sb;
        const gs_real_t s = GS_R(2.0) * cb * sb;
        w[0] = m->a[0] + m->b;
        w[1] = m->a[1] * c + m->a[2] * s;
        w[2] = m->a[2] * c - m->a[1] * s;
    }
}

/* Nonzero when the n values are finite: the exponent fields tested in one pass without a
 * branch (an all-ones exponent plus one carries into the top bit), a few integer
 * instructions per value on the sampling hot path. */
static int coning_finite(const gs_real_t *r, uint32_t n)
{
    uint32_t i;
#ifdef GS_REAL_DOUBLE
    uint64_t b, acc = 0u;
    for (i = 0u; i < n; ++i) {
        memcpy(&b, &r[i], sizeof b);
        acc |= (b & UINT64_C(0x7FF0000000000000)) + UINT64_C(0x0010000000000000);
    }
    return ((acc >> 63) == 0u) ? 1 : 0;
#else
    uint32_t b, acc = 0u;
    for (i = 0u; i < n; ++i) {
        memcpy(&b, &r[i], sizeof b);
        acc |= (b & 0x7F800000u) + 0x00800000u;
    }
    return ((acc >> 31) == 0u) ? 1 : 0;
#endif
}

/* Output check of one sample r = [q, w] (the wanted parts: q or w may be NULL), then the
 * copy: nothing is written unless every wanted value is finite. */
static gs_status_t coning_put(const gs_real_t r[7], gs_real_t q[4], gs_real_t w[3])
{
    if (q != 0 && coning_finite(r, 4u) == 0) { return GS_ERR_NONFINITE; }
    if (w != 0 && coning_finite(&r[4], 3u) == 0) { return GS_ERR_NONFINITE; }
    if (q != 0) { gs_copy(r, q, 4u); }
    if (w != 0) { gs_copy(&r[4], w, 3u); }
    return GS_OK;
}

gs_status_t gs_coning_eval(const gs_coning_t *mot, gs_real_t t, gs_real_t q[4], gs_real_t w[3])
{
    gs_real_t ca, sa, cb, sb, r[7];
    if (mot == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    if (t < GS_R(0.0) || !(t <= mot->t_max)) { return GS_ERR_TIME; }
    gs_sincos(GS_R(0.5) * mot->amag * t, &sa, &ca);
    gs_sincos(GS_R(0.5) * mot->b * t, &sb, &cb);
    coning_compose(mot, ca, sa, cb, sb, (q != 0) ? r : 0, (w != 0) ? &r[4] : 0);
    /* finite for a mot from gs_coning_setup; GS_ERR_NONFINITE for one changed since */
    return coning_put(r, q, w);
}

/* The stepper's kernels, in one of two number formats with the same names: Q30 integers
 * under GS_FIXED_KERNELS (gs_coning_cs_t is gs_q30_t), gs_real_t otherwise. Anchor:
 * direct re-evaluation of one of the two rotations at the stepper's current time,
 * which = 0 for exp(t a) (ca, sa), 1 for exp(b t e_x) (cb, sb). Rotate: angle addition,
 * then one Newton step towards c^2 + s^2 = 1 (no sqrt). */
#ifdef GS_FIXED_KERNELS
static void stepper_anchor(gs_coning_stepper_t *st, uint32_t which)
{
    const gs_real_t t = st->t0 + (gs_real_t)st->k * st->dt;
    gs_real_t s, c;
    if (which == 0u) {
        gs_sincos(GS_R(0.5) * st->mot->amag * t, &s, &c);
        st->sa = gs_fx_from_real(s, 0); st->ca = gs_fx_from_real(c, 0);
    } else {
        gs_sincos(GS_R(0.5) * st->mot->b * t, &s, &c);
        st->sb = gs_fx_from_real(s, 0); st->cb = gs_fx_from_real(c, 0);
    }
}

static void stepper_prepare(gs_coning_stepper_t *st)
{
    const gs_coning_t *m = st->mot;
    const uint32_t b1 = gs_abs_bits(m->a[1]), b2 = gs_abs_bits(m->a[2]);
    const uint32_t bits = (b1 > b2) ? b1 : b2;
    gs_real_t s, c;
    uint32_t i;
    for (i = 0u; i < 4u; ++i) {
        st->qi[i] = gs_fx_from_real(m->q_i[i], 0);
        st->qa[i] = gs_fx_from_real(m->qa[i], 0);
    }
    st->w0 = m->a[0] + m->b;
    /* a_exp: smallest power of two above both |a1| and |a2| (their Q30 scale) */
    st->a_exp = (bits == 0u) ? 0 : (int32_t)(bits >> 23) - 126;
    st->a1 = gs_fx_from_real(m->a[1], st->a_exp);
    st->a2 = gs_fx_from_real(m->a[2], st->a_exp);
    gs_sincos(GS_R(0.5) * m->amag * st->dt, &s, &c);
    st->dsa = gs_fx_from_real(s, 0); st->dca = gs_fx_from_real(c, 0);
    gs_sincos(GS_R(0.5) * m->b * st->dt, &s, &c);
    st->dsb = gs_fx_from_real(s, 0); st->dcb = gs_fx_from_real(c, 0);
}

/* coning_compose in Q30 */
static void stepper_sample(const gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3])
{
    if (q != 0) {
        const int32_t e0 = gsx_mul2(st->ca, st->qi[0], st->sa, st->qa[0]);
        const int32_t e1 = gsx_mul2(st->ca, st->qi[1], st->sa, st->qa[1]);
        const int32_t e2 = gsx_mul2(st->ca, st->qi[2], st->sa, st->qa[2]);
        const int32_t e3 = gsx_mul2(st->ca, st->qi[3], st->sa, st->qa[3]);
        q[0] = gs_fx_to_real(gsx_mul2(e0, st->cb, -e1, st->sb), 0);
        q[1] = gs_fx_to_real(gsx_mul2(e0, st->sb, e1, st->cb), 0);
        q[2] = gs_fx_to_real(gsx_mul2(e2, st->cb, e3, st->sb), 0);
        q[3] = gs_fx_to_real(gsx_mul2(e3, st->cb, -e2, st->sb), 0);
    }
    if (w != 0) {
        const int32_t c = gsx_mul2(st->cb, st->cb, -st->sb, st->sb);
        const int32_t s = gsx_mul2(st->cb, st->sb, st->cb, st->sb);
        w[0] = st->w0;
        w[1] = gs_fx_to_real(gsx_mul2(st->a1, c, st->a2, s), st->a_exp);
        w[2] = gs_fx_to_real(gsx_mul2(st->a2, c, -st->a1, s), st->a_exp);
    }
}

static void stepper_rotate(int32_t *c, int32_t *s, int32_t dc, int32_t ds)
{
    const int32_t c1 = gsx_mul2(*c, dc, -*s, ds);
    const int32_t s1 = gsx_mul2(*s, dc, *c, ds);
    /* g = 1.5 - (c1^2 + s1^2)/2 in Q30; the sum of squares is about 2^30 (non-negative),
     * the subtraction in uint32 so that no state, however produced, can overflow int32 */
    const uint32_t n2 = (uint32_t)gsx_mul2(c1, c1, s1, s1);
    const uint32_t gu = (3u << 29) - (n2 >> 1);
    const int32_t g = (int32_t)gu;
    *c = gsx_mul(c1, g);
    *s = gsx_mul(s1, g);
}
#else
static void stepper_anchor(gs_coning_stepper_t *st, uint32_t which)
{
    const gs_real_t t = st->t0 + (gs_real_t)st->k * st->dt;
    if (which == 0u) {
        gs_sincos(GS_R(0.5) * st->mot->amag * t, &st->sa, &st->ca);
    } else {
        gs_sincos(GS_R(0.5) * st->mot->b * t, &st->sb, &st->cb);
    }
}

static void stepper_prepare(gs_coning_stepper_t *st)
{
    gs_sincos(GS_R(0.5) * st->mot->amag * st->dt, &st->dsa, &st->dca);
    gs_sincos(GS_R(0.5) * st->mot->b * st->dt, &st->dsb, &st->dcb);
}

static void stepper_sample(const gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3])
{
    coning_compose(st->mot, st->ca, st->sa, st->cb, st->sb, q, w);
}

static void stepper_rotate(gs_real_t *c, gs_real_t *s, gs_real_t dc, gs_real_t ds)
{
    const gs_real_t c1 = *c * dc - *s * ds;
    const gs_real_t s1 = *s * dc + *c * ds;
    const gs_real_t g = GS_R(1.5) - GS_R(0.5) * (c1 * c1 + s1 * s1);
    *c = c1 * g;
    *s = s1 * g;
}
#endif

/* The bounds under which every stepper sample is finite (checked once, at init, so that
 * the per-sample path stays check-free): finite fields, rates within GS_RATE_MAX (b, |a|
 * within twice that), components of q_i and qa within 1 + GS_QUAT_NORM_TOL, 0 <= t_max <=
 * GS_CONING_T_CAP. Every mot from gs_coning_setup meets them; a mot changed since may not
 * (GS_ERR_NONFINITE, GS_ERR_RANGE). */
static gs_status_t coning_mot_ok(const gs_coning_t *m)
{
    const gs_real_t qmax = GS_R(1.0) + GS_QUAT_NORM_TOL;
    gs_real_t f[14];
    uint32_t i;
    gs_copy(m->a, f, 3u);
    gs_copy(m->q_i, &f[3], 4u);
    gs_copy(m->qa, &f[7], 4u);
    f[11] = m->b; f[12] = m->amag; f[13] = m->t_max;
    if (gs_all_finite(f, 14u) == 0) { return GS_ERR_NONFINITE; }
    if (gs_fabs(m->a[0]) > GS_RATE_MAX || gs_fabs(m->a[1]) > GS_RATE_MAX || gs_fabs(m->a[2]) > GS_RATE_MAX ||
        gs_fabs(m->b) > GS_R(2.0) * GS_RATE_MAX || gs_fabs(m->amag) > GS_R(2.0) * GS_RATE_MAX ||
        m->t_max < GS_R(0.0) || m->t_max > GS_CONING_T_CAP) {
        return GS_ERR_RANGE;
    }
    for (i = 0u; i < 4u; ++i) {
        if (gs_fabs(m->q_i[i]) > qmax || gs_fabs(m->qa[i]) > qmax) { return GS_ERR_RANGE; }
    }
    return GS_OK;
}

gs_status_t gs_coning_stepper_init(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt,
                                   gs_coning_stepper_t *st)
{
    gs_real_t span;
    gs_status_t s;
    if (mot == 0 || st == 0) { return GS_ERR_NULL; }
    s = coning_mot_ok(mot);
    if (s != GS_OK) { return s; }
    if (!gs_isfinite(t0) || !gs_isfinite(dt)) { return GS_ERR_NONFINITE; }
    if (t0 < GS_R(0.0) || !(dt > GS_R(0.0)) || !(t0 <= mot->t_max) || !(dt <= mot->t_max)) { return GS_ERR_TIME; }
    st->mot = mot;
    st->t0 = t0;
    st->dt = dt;
    st->k = 0u;
    /* span in [0, +Inf] here; compared in float before the conversion (an infinite span,
     * from a subnormal dt, takes the cap) */
    span = (mot->t_max - t0) / dt;
    st->k_max = (span < GS_R(4.0e9)) ? (uint32_t)span : 4000000000u;
    stepper_prepare(st);
    stepper_anchor(st, 0u);
    stepper_anchor(st, 1u);
    return GS_OK;
}

gs_status_t gs_coning_stepper_next(gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3])
{
    uint32_t ph;
    if (st == 0 || st->mot == 0) { return GS_ERR_NULL; }
    if (st->k > st->k_max) { return GS_ERR_TIME; }
    /* finite by construction, so written directly (the hot path: no per-sample check):
     * stepper_init checked the motion's bounds (coning_mot_ok), t0 + k dt <= t_max keeps
     * every anchor argument finite, and the recurrence keeps c^2 + s^2 at 1 */
    stepper_sample(st, q, w);
    st->k += 1u;
    /* each rotation is re-anchored every GS_CONING_ANCHOR samples, the two half a period
     * apart so that no sample pays for both */
    ph = st->k % GS_CONING_ANCHOR;
    if (ph == 0u) { stepper_anchor(st, 0u); } else { stepper_rotate(&st->ca, &st->sa, st->dca, st->dsa); }
    if (ph == GS_CONING_ANCHOR / 2u) { stepper_anchor(st, 1u); } else { stepper_rotate(&st->cb, &st->sb, st->dcb, st->dsb); }
    return GS_OK;
}

gs_status_t gs_coning_sample_grid(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt, uint32_t n,
                                  gs_real_t *q_out, gs_real_t *w_out)
{
    gs_coning_stepper_t st;
    gs_status_t s;
    uint32_t k;
    if (mot == 0) { return GS_ERR_NULL; }
    if (n == 0u) { return GS_ERR_RANGE; }
    s = gs_coning_stepper_init(mot, t0, dt, &st);
    if (s != GS_OK) { return s; }
    if (n - 1u > st.k_max) { return GS_ERR_TIME; }
    /* the grid and the motion are validated: every sample is finite and within t_max, so
     * stepper_next cannot fail here and nothing is written on any error above */
    for (k = 0u; k < n; ++k) {
        (void)gs_coning_stepper_next(&st, (q_out != 0) ? &q_out[4u * k] : 0,
                                     (w_out != 0) ? &w_out[3u * k] : 0);
    }
    return GS_OK;
}
