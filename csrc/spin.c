#include "geoslew/spin.h"
#include "inertia.h"
#include "quat_inline.h"
#include "spin_internal.h"

#define GS_BETA_MAX (GS_R(64.0) * GS_PI)

gs_status_t gs_spin_init(gs_spin_t *sp, const gs_spin_cfg_t *cfg)
{
    gs_coning_t mot;
    gs_real_t sb, cb;
    gs_status_t st;
    if (sp == 0 || cfg == 0) { return GS_ERR_NULL; }
    if (!gs_isfinite(cfg->v) || !gs_isfinite(cfg->zeta) || !gs_isfinite(cfg->psi) || !gs_isfinite(cfg->beta)) {
        return GS_ERR_NONFINITE;
    }
    if (gs_fabs(cfg->v) > GS_RATE_MAX || gs_fabs(cfg->zeta) > GS_RATE_MAX || gs_fabs(cfg->psi) > GS_RATE_MAX ||
        gs_fabs(cfg->beta) > GS_BETA_MAX) {
        return GS_ERR_RANGE;
    }
    gs_sincos(cfg->beta, &sb, &cb);
    mot.a[0] = -cfg->psi;
    mot.a[1] = cfg->zeta * sb;
    mot.a[2] = cfg->zeta * cb;
    mot.b = cfg->v + cfg->psi;
    gs_copy(cfg->q_i, mot.q_i, 4u);
    st = gs_coning_setup(&mot);
    if (st != GS_OK) { return st; }
    sp->cfg = *cfg;
    gs_copy(mot.q_i, sp->cfg.q_i, 4u);
    sp->motion = mot;
    sp->alpha = mot.b;
    return GS_OK;
}

gs_status_t gs_spin_eval(const gs_spin_t *sp, gs_real_t t, gs_real_t q[4], gs_real_t w[3])
{
    if (sp == 0) { return GS_ERR_NULL; }
    return gs_coning_eval(&sp->motion, t, q, w);
}

gs_status_t gs_spin_sample_grid(const gs_spin_t *sp, gs_real_t t0, gs_real_t dt, uint32_t n,
                                gs_real_t *q_out, gs_real_t *w_out)
{
    if (sp == 0) { return GS_ERR_NULL; }
    return gs_coning_sample_grid(&sp->motion, t0, dt, n, q_out, w_out);
}

gs_status_t gs_spin_torque(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t t, gs_real_t N[3])
{
    gs_real_t s, c, z, v, a, r[3];
    gs_status_t st;
    if (sp == 0 || J == 0 || N == 0) { return GS_ERR_NULL; }
    st = gsi_check_principal(J);
    if (st != GS_OK) { return st; }
    if (!gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    if (t < GS_R(0.0) || t > sp->motion.t_max) { return GS_ERR_TIME; }
    z = sp->cfg.zeta; v = sp->cfg.v; a = sp->alpha;
    gs_sincos(a * t + sp->cfg.beta, &s, &c);
    r[0] = (J[2] - J[1]) * z * z * s * c;
    r[1] = z * c * (J[1] * a + (J[0] - J[2]) * v);
    r[2] = -z * s * (J[2] * a + (J[0] - J[1]) * v);
    return gsq_put_finite(r, N, 3u);   /* GS_ERR_NONFINITE on overflow (huge J) */
}

/* sin(x)/x with sin taken at xr = gs_reduce_2pi(x). */
static gs_real_t sinc_reduced(gs_real_t x, gs_real_t xr)
{
    gs_real_t s, c;
    if (xr == x) { return gs_sinc(x); }
    gs_sincos(xr, &s, &c);
    (void)c;
    return s / x;
}

gs_real_t gsp_f2(const gs_real_t J[3], gs_real_t v, gs_real_t z, gs_real_t a, gs_real_t beta, gs_real_t T)
{
    gs_real_t x, xr, x2r, c1, c2, s1, s2, sx, t1, t2, t3, d1, g2, g3;
    x = T * a;
    /* the sines take arguments reduced by 2 pi k (library sin/cos are slow for large ones) */
    xr = gs_reduce_2pi(x);
    x2r = gs_reduce_2pi(GS_R(2.0) * x);
    /* sin A - sin B = 2 cos((A+B)/2) sin((A-B)/2) removes the 1/alpha of eq 5.44 exactly */
    gs_sincos(GS_R(4.0) * beta + x2r, &s1, &c1);
    gs_sincos(GS_R(2.0) * beta + xr, &s2, &c2);
    (void)s1; (void)s2;
    sx = sinc_reduced(x, xr);
    t1 = GS_R(4.0) * T * (GS_R(1.0) - c1 * sinc_reduced(GS_R(2.0) * x, x2r));
    t2 = GS_R(2.0) * T * (GS_R(1.0) + c2 * sx);
    t3 = GS_R(2.0) * T * (GS_R(1.0) - c2 * sx);
    d1 = J[1] - J[2];                  /* J1 delta1 */
    g2 = J[1] * a + (J[0] - J[2]) * v; /* J2 (alpha - v delta2) */
    g3 = J[2] * a + (J[0] - J[1]) * v; /* J3 (alpha + v delta3) */
    return z * z * GS_R(0.03125) * (z * z * d1 * d1 * t1 + GS_R(8.0) * g2 * g2 * t2 + GS_R(8.0) * g3 * g3 * t3);
}

gs_status_t gs_spin_f2(const gs_spin_t *sp, const gs_real_t J[3], gs_real_t T, gs_real_t *F2)
{
    gs_real_t r;
    gs_status_t st;
    if (sp == 0 || J == 0 || F2 == 0) { return GS_ERR_NULL; }
    st = gsi_check_principal(J);
    if (st != GS_OK) { return st; }
    if (!gs_isfinite(T)) { return GS_ERR_NONFINITE; }
    if (T < GS_R(0.0) || T > sp->motion.t_max) { return GS_ERR_TIME; }
    r = gsp_f2(J, sp->cfg.v, sp->cfg.zeta, sp->alpha, sp->cfg.beta, T);
    return gsq_put_finite(&r, F2, 1u);   /* GS_ERR_NONFINITE on overflow (huge J or T) */
}

gs_status_t gs_spin_from_natural(gs_real_t J1, gs_real_t Js, const gs_real_t w0[3],
                                 const gs_real_t q_i[4], gs_spin_cfg_t *out)
{
    gs_real_t qi[4], r[4];
    gs_status_t st;
    if (w0 == 0 || q_i == 0 || out == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(w0, 3u)) { return GS_ERR_NONFINITE; }
    st = gsi_check_axisym(J1, Js);
    if (st != GS_OK) { return st; }
    if (!gsv_rates_ok(w0)) { return GS_ERR_RANGE; }
    st = gsq_check_unit(q_i, qi);
    if (st != GS_OK) { return st; }
    r[0] = w0[0];
    r[1] = gs_sqrt(w0[1] * w0[1] + w0[2] * w0[2]);
    r[2] = -(J1 / Js) * w0[0];     /* |J1/Js| <= 2 */
    r[3] = gs_atan2(w0[1], w0[2]);
    st = gsq_finite(r, 4u);           /* output check: cannot fail for validated w0, J1/Js <= 2 */
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-2 */
    out->v = r[0];
    out->zeta = r[1];
    out->psi = r[2];
    out->beta = r[3];
    gs_copy(qi, out->q_i, 4u);
    return GS_OK;
}

gs_status_t gs_purespin_eval(const gs_real_t w[3], const gs_real_t q0[4], gs_real_t t, gs_real_t q[4])
{
    gs_real_t qi[4], v[3], e[4], r[4];
    gs_status_t st;
    if (w == 0 || q0 == 0 || q == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(w, 3u) || !gs_isfinite(t)) { return GS_ERR_NONFINITE; }
    st = gsq_check_unit(q0, qi);
    if (st != GS_OK) { return st; }
    if (!gsv_rates_ok(w)) { return GS_ERR_RANGE; }
    if (t < GS_R(0.0) || gsv_norm(w) * t > GS_R(2.0) * GS_PHASE_MAX) { return GS_ERR_TIME; }
    v[0] = w[0] * t; v[1] = w[1] * t; v[2] = w[2] * t;
    gsq_exp(v, e);
    gsq_mul(qi, e, r);
    return gsq_put_finite(r, q, 4u);
}
