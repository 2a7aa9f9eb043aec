#include "geoslew/natural.h"
#include "inertia.h"
#include "quat_inline.h"

gs_status_t gs_natural_init(gs_natural_t *nm, const gs_natural_cfg_t *cfg)
{
    gs_coning_t mot;
    gs_real_t c, w2, w3, J1, Js, h, energy;
    gs_status_t st;
    if (nm == 0 || cfg == 0) { return GS_ERR_NULL; }
    J1 = cfg->J1;
    Js = cfg->Js;
    if (!gs_all_finite(cfg->w0, 3u)) { return GS_ERR_NONFINITE; }
    st = gsi_check_axisym(J1, Js);
    if (st != GS_OK) { return st; }
    c = cfg->w0[0]; w2 = cfg->w0[1]; w3 = cfg->w0[2];
    if (gs_fabs(c) > GS_RATE_MAX || gs_fabs(w2) > GS_RATE_MAX || gs_fabs(w3) > GS_RATE_MAX) { return GS_ERR_RANGE; }
    /* inertia ratios first: no overflow for any finite inertia that passed the checks */
    mot.a[0] = (J1 / Js) * c;
    mot.a[1] = w2;
    mot.a[2] = w3;
    mot.b = c * ((Js - J1) / Js);
    gs_copy(cfg->q_i, mot.q_i, 4u);
    st = gs_coning_setup(&mot);
    if (st != GS_OK) { return st; }
    h = Js * mot.amag; /* |J w(0)| = Js |a| */
    energy = GS_R(0.5) * (J1 * c * c + Js * (w2 * w2 + w3 * w3));
    if (!gs_isfinite(h) || !gs_isfinite(energy)) { return GS_ERR_NONFINITE; }
    nm->cfg = *cfg;
    gs_copy(mot.q_i, nm->cfg.q_i, 4u);
    nm->motion = mot;
    nm->sigma1 = gs_sqrt(w2 * w2 + w3 * w3);
    nm->sigma2 = mot.b;
    nm->h = h;
    nm->energy = energy;
    return GS_OK;
}

gs_status_t gs_natural_eval(const gs_natural_t *nm, gs_real_t t, gs_real_t q[4], gs_real_t w[3])
{
    if (nm == 0) { return GS_ERR_NULL; }
    return gs_coning_eval(&nm->motion, t, q, w);
}

gs_status_t gs_natural_sample_grid(const gs_natural_t *nm, gs_real_t t0, gs_real_t dt, uint32_t n,
                                   gs_real_t *q_out, gs_real_t *w_out)
{
    if (nm == 0) { return GS_ERR_NULL; }
    return gs_coning_sample_grid(&nm->motion, t0, dt, n, q_out, w_out);
}
