/* Flight module: optimal execution of natural motion (csrc/fsw_optimal.h, docs/derivations.md §15):
 * the natural motion for the full T, joined and left by feed-forward burns designed onboard
 * (include/geoslew/burn.h), the PD acting on the residual; the sail family's (§24). The reference
 * of the control step; the burns' set-up is csrc/fsw_optimal_setup.c. */
#include "fsw_optimal.h"

#include "burn_internal.h"
#include "fsw_desat.h"

int gsf_opt_active(const gs_fsw_t *fsw)
{
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_NATURAL &&
            fsw->cmd.execution == (int32_t)GS_FSW_EXEC_OPTIMAL) ? 1 : 0;
}

#if GS_FSW_OPTIMAL

/* J dw_d/dt of a set-point whose axes turn at ph about body x while its rate is constant in
 * them: J (w_d x ph e_x) = [0, J_2 w_3 ph, -J_3 w_2 ph] (docs/derivations.md §23, §24); u[1], u[2]. */
static void spin_turn(const gs_fsw_cfg_t *cfg, const gs_real_t w_d[3], gs_real_t ph, gs_real_t u[3])
{
    /* u[0] is zero (gsf_opt_reference) */
    u[1] = cfg->J[1] * w_d[2] * ph;
    u[2] = -cfg->J[2] * w_d[1] * ph;
}

int gsf_opt_spin(const gs_fsw_t *fsw)
{
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_SPIN && fsw->cmd.execution == (int32_t)GS_FSW_EXEC_OPTIMAL &&
            fsw->burn.t_b > GS_R(0.0)) ? 1 : 0;
}

void gsf_opt_spin_ff(const gs_fsw_cfg_t *cfg, const gs_real_t w_d[3], const gs_real_t w_off[3], gs_real_t u_ff[3])
{
    gs_real_t f[3];
    uint32_t i;
    gsf_frame_feedforward(cfg, w_d, w_off, GS_R(0.0), f);
    for (i = 0u; i < 3u; ++i) { u_ff[i] += f[i]; }
}

/* The warp at the next nominal step, t_prev_ms + dt_ms, its motion time formed by fsw_control's
 * float operations (so that the next step finds it: key wc_ms, gsf_opt_reference), kept for that
 * step; returns r there (the Cortex-M3 budget of a burn step: one warp a step). */
static gs_real_t spin_next(gs_fsw_t *fsw)
{
    const uint32_t ms = fsw->t_prev_ms + fsw->dt_ms;
    const gs_real_t t = gs_max((gs_real_t)(uint32_t)(ms - fsw->t0_ms) * GS_R(0.001) - fsw->t_ref, GS_R(0.0));
    gs_real_t g;
    gsb_warp_trusted(&fsw->burn, fsw->T_a + fsw->burn.t_b, t, &fsw->wc_r, &g, &fsw->wc_s);
    fsw->wc_ms = ms;
    fsw->wc_ok = 1;
    return fsw->wc_r;
}

/* The sail family's reference in a burn (docs/derivations.md §24), evaluated directly at
 * sigma = s0, r = r0: the representative p(sigma) = q_i (x) exp(sigma a') of its spin orbit
 * (the free phase turns it to the body's phase, so exp(b' sigma e_x) is not needed: one sine and
 * cosine; c q_i + s qa with qa = q_i (x) [0, a'/|a'|] from gs_coning_setup, unit up to rounding)
 * and its rate in the same axes, w = [v, r0 a'_y, r0 a'_z]; u_ff = J dw/dt in those axes: the
 * burn term, the cycle's mean J (r(t + dt) - r0) / dt a'_perp (r(t + dt) at the next nominal
 * step, spin_next, kept for it) turned to mid-cycle by
 * d = phi(t + dt/2) - phi(t) = v dt / 2 - a'_x (sigma(t + dt/2) - s0), the increment of sigma
 * by the quadrature dt (3 r0 + r(t + dt)) / 8 (error O(dg/dt dt^3)), plus the turning term at
 * phi' = b' + (1 - r0) a'_x (spin_turn). |d| <= (|v| + |a'_x|) dt / 2 (1e-3 rad on the sails):
 * to first order below 0.01 rad, else gs_sincos. 1 / dt is fsw->inv_dt (spin_design: no division
 * a step, the Cortex-M3 budget), |a'| / 2, v dt / 2 and a'_x dt / 8 are fsw->burn_c
 * (gsf_opt_rescale: fewer software float operations a step). Inputs as gsf_opt_reference's (s0 in [0, T_c], the
 * motion set up), so everything is finite. */
/* The sail family's set-point at sigma = s0, time rate r (docs/derivations.md §24): the
 * representative q_i (x) exp(sigma a') of its spin orbit (c q_i + s qa, qa = q_i (x) [0, a'/|a'|]
 * from gs_coning_setup, unit up to rounding; the free phase turns it to the body's phase) and
 * its rate in the same axes, w = [v, r a'_y, r a'_z]. */
static void spin_point(const gs_fsw_t *fsw, gs_real_t r, gs_real_t s0, gs_real_t q_d[4], gs_real_t w_d[3])
{
    const gs_coning_t *m = &fsw->ref;
    gs_real_t c, sn;
    uint32_t i;
    gs_sincos(fsw->burn_c[0] * s0, &sn, &c);   /* burn_c: gsf_opt_rescale */
    for (i = 0u; i < 4u; ++i) { q_d[i] = c * m->q_i[i] + sn * m->qa[i]; }
    w_d[0] = m->a[0] + m->b; w_d[1] = r * m->a[1]; w_d[2] = r * m->a[2];
}

static void spin_burn(gs_fsw_t *fsw, gs_real_t r0, gs_real_t s0, gs_real_t q_d[4], gs_real_t w_d[3],
                      gs_real_t u_ff[3])
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    const gs_coning_t *m = &fsw->ref;
    const gs_real_t v = m->a[0] + m->b;
    gs_real_t c, sn, r1, y, d, k, ph;
    spin_point(fsw, r0, s0, q_d, w_d);
    r1 = spin_next(fsw);
    d = fsw->burn_c[1] - fsw->burn_c[2] * (GS_R(3.0) * r0 + r1);   /* (v - a'_x (3 r0 + r1) / 4) dt / 2 */
    if (gs_fabs(d) <= GS_R(0.01)) {
        c = GS_R(1.0); sn = d;   /* first order: relative error at most d^2 / 2 = 5e-5 */
    } else {
        gs_sincos(d, &sn, &c);
    }
    k = (r1 - r0) * fsw->inv_dt;
    ph = v - r0 * m->a[0];   /* b' + (1 - r0) a'_x, v = a'_x + b' */
    /* J (k R_x(d)^T a'_perp + w_d x ph e_x), the burn and turning terms (spin_turn); u_ff[0] is
     * zero (gsf_opt_reference) */
    y = c * m->a[1] + sn * m->a[2];
    u_ff[1] = cfg->J[1] * (k * y + w_d[2] * ph);
    y = c * m->a[2] - sn * m->a[1];
    u_ff[2] = cfg->J[2] * (k * y - w_d[1] * ph);
}

gs_status_t gsf_opt_reference(gs_fsw_t *fsw, gs_real_t t_m, gs_real_t q_d[4], gs_real_t w_d[3],
                              gs_real_t u_ff[3], int32_t *coast)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    const gs_real_t Tm = fsw->T_a + fsw->burn.t_b, dt = cfg->dt;
    const int32_t sp = (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_SPIN) ? 1 : 0;   /* the sail family (§24) */
    gs_real_t r0, r1, g, s0, s1, wn[3], k, d, c, sn, y;
    gs_status_t st = GS_OK;
    uint32_t i;
    /* the burn came from gs_burn_plan for this Tm (gsf_opt_setup), t_m is finite; the sail
     * family's burn steps take the warp at this step from the step before (spin_next) */
    if (sp != 0 && fsw->wc_ok != 0 && fsw->t_prev_ms == fsw->wc_ms) {
        r0 = fsw->wc_r; s0 = fsw->wc_s;
    } else if (sp != 0 && !(t_m > GS_R(0.0))) {
        r0 = GS_R(0.0); s0 = GS_R(0.0);   /* the warp at 0 (burn_up, t_b > 0: r = sigma = 0) */
    } else {
        gsb_warp_trusted(&fsw->burn, Tm, t_m, &r0, &g, &s0);
    }
    fsw->wc_ok = 0;
    u_ff[0] = GS_R(0.0); u_ff[1] = GS_R(0.0); u_ff[2] = GS_R(0.0);
    if (!(t_m < fsw->burn.t_b) && !(t_m + dt > Tm - fsw->burn.t_b)) {
        if (sp != 0) {
            /* the sail family's coast: the representative evaluated directly, as in a burn (one
             * sine and cosine a step and no stepper to set up in the coast's first step: the
             * Cortex-M3 budget); it feeds its reference torque forward, so the tracker must not
             * coast it off (track.c) */
            *coast = 0;
            spin_point(fsw, GS_R(1.0), s0, q_d, w_d);
            spin_turn(cfg, w_d, fsw->ref.b, u_ff);   /* J dw_d/dt of the coast (§23, §24) */
            if (t_m + GS_R(2.0) * dt > Tm - fsw->burn.t_b) { (void)spin_next(fsw); }   /* a burn next */
            return GS_OK;
        }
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
    if (sp != 0) {
        spin_burn(fsw, r0, s0, q_d, w_d, u_ff);
        return GS_OK;
    }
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

gs_status_t gsf_opt_reference(gs_fsw_t *fsw, gs_real_t t_m, gs_real_t q_d[4], gs_real_t w_d[3],
                              gs_real_t u_ff[3], int32_t *coast)
{
    (void)fsw; (void)t_m; (void)q_d; (void)w_d; (void)u_ff; (void)coast;
    return GS_ERR_CONFIG;
}

#endif /* GS_FSW_OPTIMAL */
