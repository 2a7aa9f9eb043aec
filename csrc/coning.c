#include "geoslew/coning.h"
#include "quat_inline.h"

gs_status_t gs_coning_setup(gs_coning_t *mot)
{
    gs_real_t qi[4], ahat[4], amag, rmax;
    gs_status_t st;
    if (mot == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(mot->a, 3u) || !gs_isfinite(mot->b)) { return GS_ERR_NONFINITE; }
    st = gsq_check_unit(mot->q_i, qi);
    if (st != GS_OK) { return st; }
    if (gs_fabs(mot->a[0]) > GS_RATE_MAX || gs_fabs(mot->a[1]) > GS_RATE_MAX ||
        gs_fabs(mot->a[2]) > GS_RATE_MAX || gs_fabs(mot->b) > GS_R(2.0) * GS_RATE_MAX) {
        return GS_ERR_RANGE;
    }
    amag = gsv_norm(mot->a);
    ahat[0] = GS_R(0.0);
    if (amag > GS_R(0.0)) {
        ahat[1] = mot->a[0] / amag; ahat[2] = mot->a[1] / amag; ahat[3] = mot->a[2] / amag;
    } else {
        ahat[1] = GS_R(1.0); ahat[2] = GS_R(0.0); ahat[3] = GS_R(0.0);
    }
    gs_copy(qi, mot->q_i, 4u);
    gsq_mul(qi, ahat, mot->qa);
    mot->amag = amag;
    rmax = gs_max(amag, gs_fabs(mot->b));
    /* both half-phases |a| t/2, |b| t/2 stay under GS_PHASE_MAX */
    mot->t_max = (rmax > GS_R(0.0)) ? GS_R(2.0) * GS_PHASE_MAX / rmax : GS_R(3.0e38);
    return GS_OK;
}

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

gs_status_t gs_coning_eval(const gs_coning_t *mot, gs_real_t t, gs_real_t q[4], gs_real_t w[3])
{
    gs_real_t ca, sa, cb, sb;
    if (mot == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    if (t < GS_R(0.0) || t > mot->t_max) { return GS_ERR_TIME; }
    gs_sincos(GS_R(0.5) * mot->amag * t, &sa, &ca);
    gs_sincos(GS_R(0.5) * mot->b * t, &sb, &cb);
    coning_compose(mot, ca, sa, cb, sb, q, w);
    return GS_OK;
}

static void stepper_anchor(gs_coning_stepper_t *st)
{
    const gs_real_t t = st->t0 + (gs_real_t)st->k * st->dt;
    gs_sincos(GS_R(0.5) * st->mot->amag * t, &st->sa, &st->ca);
    gs_sincos(GS_R(0.5) * st->mot->b * t, &st->sb, &st->cb);
}

gs_status_t gs_coning_stepper_init(const gs_coning_t *mot, gs_real_t t0, gs_real_t dt,
                                   gs_coning_stepper_t *st)
{
    if (mot == 0 || st == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(t0) || !gs_isfinite(dt)) { return GS_ERR_NONFINITE; }
    if (t0 < GS_R(0.0) || !(dt > GS_R(0.0)) || t0 > mot->t_max || dt > mot->t_max) { return GS_ERR_TIME; }
    st->mot = mot;
    st->t0 = t0;
    st->dt = dt;
    st->k = 0u;
    gs_sincos(GS_R(0.5) * mot->amag * dt, &st->dsa, &st->dca);
    gs_sincos(GS_R(0.5) * mot->b * dt, &st->dsb, &st->dcb);
    stepper_anchor(st);
    return GS_OK;
}

gs_status_t gs_coning_stepper_next(gs_coning_stepper_t *st, gs_real_t q[4], gs_real_t w[3])
{
    gs_real_t c, s, g;
    if (st == 0 || st->mot == 0) { return GS_ERR_NULL; }
    if (st->t0 + (gs_real_t)st->k * st->dt > st->mot->t_max || st->k == UINT32_MAX) { return GS_ERR_TIME; }
    coning_compose(st->mot, st->ca, st->sa, st->cb, st->sb, q, w);
    st->k += 1u;
    if (st->k % GS_CONING_ANCHOR == 0u) {
        stepper_anchor(st);
        return GS_OK;
    }
    /* angle addition, then one Newton step towards c^2 + s^2 = 1 (no sqrt) */
    c = st->ca * st->dca - st->sa * st->dsa;
    s = st->sa * st->dca + st->ca * st->dsa;
    g = GS_R(1.5) - GS_R(0.5) * (c * c + s * s);
    st->ca = c * g; st->sa = s * g;
    c = st->cb * st->dcb - st->sb * st->dsb;
    s = st->sb * st->dcb + st->cb * st->dsb;
    g = GS_R(1.5) - GS_R(0.5) * (c * c + s * s);
    st->cb = c * g; st->sb = s * g;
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
    if (t0 + (gs_real_t)(n - 1u) * dt > mot->t_max) { return GS_ERR_TIME; }
    for (k = 0u; k < n; ++k) {
        s = gs_coning_stepper_next(&st, (q_out != 0) ? &q_out[4u * k] : 0,
                                   (w_out != 0) ? &w_out[3u * k] : 0);
        if (s != GS_OK) { return s; }
    }
    return GS_OK;
}
