/* Flight module: optimal execution of natural motion (csrc/fsw_optimal.h, docs/derivations.md §15):
 * the natural motion for the full T, joined and left by feed-forward burns designed onboard
 * (include/geoslew/burn.h), the PD acting on the residual. */
#include "fsw_optimal.h"

#include "burn_internal.h"

/* Fraction of u_max and du_max the feed-forward burns may use (the PD keeps the rest). */
#define GS_FSW_BURN_FRAC GS_R(0.9)

int gsf_opt_active(const gs_fsw_t *fsw)
{
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_NATURAL &&
            fsw->cmd.execution == (int32_t)GS_FSW_EXEC_OPTIMAL) ? 1 : 0;
}

#if GS_FSW_OPTIMAL

/* Body-rate bounds of the coning motion q_i (x) exp(t a) (x) exp(b t e_x): w(t) = [a_x + b,
 * c a_y + s a_z, c a_z - s a_y] with (c, s) = (cos, sin)(b t), so |w_1| = |a_x + b| and
 * |(w_2, w_3)| = |(a_y, a_z)| (docs/derivations.md §15). */
gs_status_t gsf_opt_setup(gs_fsw_t *fsw, int32_t *ok)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_coning_t *mot = &fsw->ref;
    const gs_real_t T = fsw->T_a;
    gs_real_t w1, wt, Jt, H0, D0, s;
    gs_burn_t b;
    gs_status_t st;
    w1 = gs_fabs(mot->a[0] + mot->b);
    wt = gs_sqrt(mot->a[1] * mot->a[1] + mot->a[2] * mot->a[2]);
    Jt = gs_max(cfg->J[1], cfg->J[2]);
    H0 = gs_max(cfg->J[0] * w1, Jt * wt);
    D0 = Jt * wt * gs_fabs(mot->b);
    st = gs_burn_plan(H0, D0, T, GS_FSW_BURN_FRAC * cfg->u_max, GS_FSW_BURN_FRAC * cfg->du_max, &b, &s);
    if (st != GS_OK) { return st; }
    mot->a[0] *= s; mot->a[1] *= s; mot->a[2] *= s; mot->b *= s;   /* set up by gsf_opt_rescale */
    if (!(cfg->J[0] * w1 * s <= cfg->h_max) || !(cfg->J[1] * wt * s <= cfg->h_max) ||
        !(cfg->J[2] * wt * s <= cfg->h_max) || !((w1 + wt) * s <= GS_RATE_MAX)) {
        *ok = 0;
    }
    fsw->burn = b;
    fsw->T_a = T - b.t_b;
    fsw->t_switch = fsw->cmd.T;
    return GS_OK;
}

gs_status_t gsf_opt_rescale(gs_fsw_t *fsw)
{
    return gs_coning_setup(&fsw->ref);
}

gs_status_t gsf_opt_reference(gs_fsw_t *fsw, gs_real_t t_m, gs_real_t q_d[4], gs_real_t w_d[3],
                              gs_real_t u_ff[3], int32_t *coast)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    const gs_real_t Tm = fsw->T_a + fsw->burn.t_b, dt = cfg->dt;
    gs_real_t r0, r1, g, s0, s1, wn[3], k, d, c, sn, y;
    gs_status_t st = GS_OK;
    uint32_t i;
    /* the burn came from gs_burn_plan for this Tm (gsf_opt_setup), t_m is finite */
    gsb_warp_trusted(&fsw->burn, Tm, t_m, &r0, &g, &s0);
    u_ff[0] = GS_R(0.0); u_ff[1] = GS_R(0.0); u_ff[2] = GS_R(0.0);
    if (!(t_m < fsw->burn.t_b) && !(t_m + dt > Tm - fsw->burn.t_b)) {
        /* coast: the stepper on sigma = t_m - t_b / 2 (uniform in time) */
        *coast = 1;
        if (fsw->st_sync == 0) {
            st = gs_coning_stepper_init(&fsw->ref, s0, dt, &fsw->st);
            fsw->st_sync = (st == GS_OK) ? 1 : 0;
        }
        fsw->st.mot = &fsw->ref;
        if (st == GS_OK) { st = gs_coning_stepper_next(&fsw->st, q_d, w_d); }   /* GCOVR_EXCL_BR_LINE COV-43 */
        return st;
    }
    /* burn: direct evaluation, the stepper re-anchored when the coast starts */
    *coast = 0;
    fsw->st_sync = 0;
    st = gs_coning_eval(&fsw->ref, s0, q_d, wn);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-43 */
    for (i = 0u; i < 3u; ++i) { w_d[i] = r0 * wn[i]; }
    /* held torque delivering the momentum of the cycle: J N_w(sigma at mid-cycle) times
     * (r(t_m + dt) - r(t_m)) / dt, within the burn's bounds (mean value) */
    gsb_warp_trusted(&fsw->burn, Tm, t_m + GS_R(0.5) * dt, &r1, &g, &s1);
    gsb_warp_trusted(&fsw->burn, Tm, t_m + dt, &r1, &g, &y);
    /* N_w at mid-cycle: the transverse rate turned on by d = b (s1 - s0) (the body rate of
     * gsf_opt_setup's comment); |d| <= |b| dt / 2, a series below 0.1 rad (error at most d^6 / 720) */
    d = fsw->ref.b * (s1 - s0);
    if (gs_fabs(d) <= GS_R(0.1)) {
        const gs_real_t d2 = d * d;
        c = GS_R(1.0) - GS_R(0.5) * d2 * (GS_R(1.0) - d2 / GS_R(12.0));
        sn = d * (GS_R(1.0) - d2 / GS_R(6.0) * (GS_R(1.0) - d2 / GS_R(20.0)));
    } else {
        gs_sincos(d, &sn, &c);
    }
    y = c * wn[1] + sn * wn[2];
    wn[2] = c * wn[2] - sn * wn[1];
    wn[1] = y;
    k = (r1 - r0) / dt;
    for (i = 0u; i < 3u; ++i) { u_ff[i] = k * cfg->J[i] * wn[i]; }
    return GS_OK;
}

#else /* !GS_FSW_OPTIMAL: gs_fsw_command refuses GS_FSW_EXEC_OPTIMAL, these are never reached */

gs_status_t gsf_opt_setup(gs_fsw_t *fsw, int32_t *ok)
{
    (void)fsw;
    (void)ok;
    return GS_ERR_CONFIG;
}

gs_status_t gsf_opt_rescale(gs_fsw_t *fsw)
{
    (void)fsw;
    return GS_ERR_CONFIG;
}

gs_status_t gsf_opt_reference(gs_fsw_t *fsw, gs_real_t t_m, gs_real_t q_d[4], gs_real_t w_d[3],
                              gs_real_t u_ff[3], int32_t *coast)
{
    (void)fsw; (void)t_m; (void)q_d; (void)w_d; (void)u_ff; (void)coast;
    return GS_ERR_CONFIG;
}

#endif /* GS_FSW_OPTIMAL */
