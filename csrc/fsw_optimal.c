/* Flight module: optimal execution of natural motion (csrc/fsw_optimal.h, docs/derivations.md §15):
 * the natural motion for the full T, joined and left by feed-forward burns designed onboard
 * (include/geoslew/burn.h), the PD acting on the residual. */
#include "fsw_optimal.h"

#include "burn_internal.h"
#include "fsw_desat.h"

/* Fraction of u_max and du_max the feed-forward burns may use (the PD keeps the rest). */
#define GS_FSW_BURN_FRAC GS_R(0.9)
/* The sail family's burns are refused (the tau execution flown) when the torque or torque rate
 * left to them is below this fraction of u_max or du_max. */
#define GS_FSW_SPIN_BURN_MIN GS_R(0.05)

int gsf_opt_active(const gs_fsw_t *fsw)
{
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_NATURAL &&
            fsw->cmd.execution == (int32_t)GS_FSW_EXEC_OPTIMAL) ? 1 : 0;
}

#if GS_FSW_OPTIMAL

/* J dw_d/dt of a set-point whose axes turn at ph about body x while its rate is constant in
 * them: J (w_d x ph e_x) = [0, J_2 w_3 ph, -J_3 w_2 ph] (docs/derivations.md §23, §24). */
static void spin_turn(const gs_fsw_cfg_t *cfg, const gs_real_t w_d[3], gs_real_t ph, gs_real_t u[3])
{
    u[0] = GS_R(0.0);
    u[1] = cfg->J[1] * w_d[2] * ph;
    u[2] = -cfg->J[2] * w_d[1] * ph;
}

/* Bounds at rate scale s of the warped reference's own torque (docs/derivations.md §24): the
 * coning part J dw_d/dt + w_d x J w_d without the burn is r s zeta |J_1 v - r s J_t a_x| along
 * e_x x w_perp (perpendicular to the burn, which is along w_perp), whose maximum over r in
 * [0, 1] is that of f(x) = x |A - x B| on x = r s in [0, s] (A = J_1 v, B = J_t a_x): at most
 * max(f(s), A^2 / (4 |B|)) (a bound increasing with s; for the near torque-free least-effort
 * plans A / B is about 1 and the extremum lies inside), *nc; the orbit
 * frame's terms of gsf_frame_feedforward, |w_off| (J_1 |v| + max(J_1, |J_1 - 2 J_t|) s zeta) +
 * |J_1 - J_t| |w_off|^2 (the spin momentum's precession, the transverse momentum's cross terms
 * and the frame's own), *nf. */
static void spin_ref_torque(const gs_fsw_t *fsw, gs_real_t v, gs_real_t ax, gs_real_t zt, gs_real_t s,
                            gs_real_t *nc, gs_real_t *nf)
{
    const gs_real_t *J = fsw->cfg.J, Jt = gs_max(J[1], J[2]), wo = fsw->w_off_n;
    const gs_real_t A = J[0] * v, B = Jt * ax;
    /* |x (A - x B)| on [0, s] is at most |s (A - s B)| or its extremum A^2 / (4 |B|) at
     * x* = A / (2 B) (an overestimate when x* is outside [0, s]); when 4 |B| < |A| / s, |x*| > 2 s
     * is outside and s |A| >= the values inside replaces it: the divisor is then |A| / s > 0
     * (v > 0, s >= 1), so no division by zero */
    *nc = zt * gs_max(s * gs_fabs(A - s * B), A * A / gs_max(GS_R(4.0) * gs_fabs(B), gs_fabs(A) / s));
    *nf = wo * (gs_fabs(A) + gs_max(J[0], gs_fabs(J[0] - GS_R(2.0) * Jt)) * s * zt + gs_fabs(J[0] - Jt) * wo);
}

/* The burns' share of the actuator at rate scale s (docs/derivations.md §24): per axis
 * |u_i| <= sqrt(U_b^2 + nc^2) + nf <= GS_FSW_BURN_FRAC u_max gives U_b <= *ul, and the reference
 * torque turning in the body at most at s (|v| + |a_x|) leaves *dul of the torque rate.
 * Nonzero when both are at least GS_FSW_SPIN_BURN_MIN of u_max, du_max. */
static int spin_limits(const gs_fsw_t *fsw, gs_real_t v, gs_real_t ax, gs_real_t zt, gs_real_t s,
                       gs_real_t *ul, gs_real_t *dul)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_real_t nc, nf, u;
    spin_ref_torque(fsw, v, ax, zt, s, &nc, &nf);
    u = GS_FSW_BURN_FRAC * cfg->u_max - nf;
    *ul = (u > nc) ? gs_sqrt(u * u - nc * nc) : GS_R(0.0);
    *dul = GS_FSW_BURN_FRAC * cfg->du_max - (nc + nf) * s * (gs_fabs(v) + gs_fabs(ax));
    return (*ul > GS_FSW_SPIN_BURN_MIN * cfg->u_max && *dul > GS_FSW_SPIN_BURN_MIN * cfg->du_max) ? 1 : 0;
}

/* The sail family's optimal execution (GS_FSW_CTRL_SPIN, axis target, END_SPIN;
 * docs/derivations.md §24): only the transverse rotation is warped, the spin about body x is
 * kept at v = a_x + b. The plan for T_a is rescaled to T_c = T_a - t_b by a' = s a (body x of
 * q_i (x) exp(sigma a') (x) exp(b' sigma e_x) depends on sigma a' only, so it points where the
 * plan's does at T_a) and b' = v - a'_x (the spin rate kept). Burns: H0 = J_t |a_perp| (the
 * transverse momentum), D0 = H0 (|v| + |a_x|) (the set-point turns at phi' = b' + (1 - r) a'_x
 * about body x in a burn, |phi'| <= s (|v| + |a_x|), so D(s) <= D0 s^2), within the share
 * spin_limits(s) leaves. The burn is gs_burn_plan's fixed point t_b = F(t_b),
 * F(t) = gs_burn_design(H0 s, D0 s^2, limits(s)).t_b with s = T_a / (T_a - t), the limits now
 * depending on s too (F is still increasing: the iterates from t = 0 rise monotonically to it),
 * one design a call (spin_setup charges them to the step's planning budget: GS_PENDING until
 * done), at most GS_FSW_SPIN_BURN_ITER, then gs_burn_plan's last step: t_f = 1.0001 t, the burn designed for
 * s(t_f) stretched onto t_f (not longer: the contraction), so that sigma(T_a) = T_a - t_f.
 * Anything that does not fit leaves t_b = 0: the tau execution (gsf_opt_spin 0). */
static gs_status_t spin_design(gs_fsw_t *fsw)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_coning_t *mot = &fsw->ref;
    const gs_real_t T = fsw->T_a, v = mot->a[0] + mot->b, ax = mot->a[0];
    const gs_real_t zt = gs_sqrt(mot->a[1] * mot->a[1] + mot->a[2] * mot->a[2]);
    const gs_real_t Jt = gs_max(cfg->J[1], cfg->J[2]);
    const int32_t last = (fsw->burn_k < 0) ? 1 : 0;   /* converged: the final design */
    const gs_real_t t = last ? fsw->burn_it * GS_R(1.0001) : fsw->burn_it;
    gs_real_t s, ul, dul;
    gs_burn_t b;
    fsw->burn.t_b = GS_R(0.0); fsw->burn.t_r = GS_R(0.0); fsw->burn.g_max = GS_R(0.0);
    /* nothing transverse to burn (H0 = 0): the tau execution; else every design has t_b > 0 */
    if (!(zt > GS_R(0.0))) { return GS_OK; }
    /* 2 t < T: t is 0 or a design's t_b checked below 2 t_b < T (times 1.0001 in the last), so
     * T - t > 0 and s is finite, at most 2.0002 */
    s = T / (T - t);
    if (!spin_limits(fsw, v, ax, zt, s, &ul, &dul) ||
        gs_burn_design(Jt * zt * s, Jt * zt * (gs_fabs(v) + gs_fabs(ax)) * s * s, ul, dul, last ? t : GS_R(0.0),
                       &b) != GS_OK || !(GS_R(2.0) * b.t_b < T)) {
        return GS_OK;   /* the tau execution */
    }
    if (last == 0) {
        const int32_t conv = (gs_fabs(b.t_b - t) <= GS_R(1.0e-5) * b.t_b) ? 1 : 0;
        fsw->burn_it = b.t_b;
        fsw->burn_k = conv ? -1 : fsw->burn_k + 1;
        /* no fixed point within GS_FSW_SPIN_BURN_ITER designs: the tau execution */
        return (conv || fsw->burn_k < (int32_t)GS_FSW_SPIN_BURN_ITER) ? GS_PENDING : GS_OK;
    }
    /* the final design: not longer than t_f (F(t_f) <= t_f), stretched onto it; the wheels carry
     * the transverse momentum change from the hold (fsw_plan.c within_limits), the rates within
     * GS_RATE_MAX */
    if (!(b.t_b <= t) || !(Jt * (zt * s + gs_fabs(fsw->hold.a[1]) + gs_fabs(fsw->hold.a[2])) <= cfg->h_max) ||
        !(gs_fabs(v) + zt * s <= GS_RATE_MAX)) {
        return GS_OK;   /* the tau execution */
    }
    b.t_b = t;
    b.g_max = GS_R(1.0) / (t - b.t_r);
    mot->a[0] *= s; mot->a[1] *= s; mot->a[2] *= s;
    mot->b = v - mot->a[0];
    fsw->burn = b;
    fsw->T_a = T - b.t_b;
    fsw->inv_dt = GS_R(1.0) / cfg->dt;   /* dt > 0 (gs_fsw_init) */
    return GS_OK;
}

/* The sail family's BURN sub-step: spin_design's iterations charged to the step's planning
 * budget like the planner's work, one unit a design (a design and its limits cost about 5,700
 * Cortex-M3 instructions, below GS_PLAN_UNIT_INSN_M3 = 6,500): at most max(1, plan_budget) of
 * them (the sails' flight budget of 1: one a step; the host's 4,096: all in one), and at most
 * GS_FSW_SPIN_BURN_ITER + 1 in all (spin_design ends the iteration). */
static gs_status_t spin_setup(gs_fsw_t *fsw)
{
    const uint32_t cap = (fsw->cfg.plan_budget > 1u) ? fsw->cfg.plan_budget : 1u;
    uint32_t n = 0u;
    gs_status_t st;
    do {
        st = spin_design(fsw);
        ++n;
    } while (st == GS_PENDING && n < cap);
    return st;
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
    if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_SPIN) { return spin_setup(fsw); }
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

/* The sail family's reference in a burn (docs/derivations.md §24), evaluated directly at
 * sigma = s0, r = r0: the representative p(sigma) = q_i (x) exp(sigma a') of its spin orbit
 * (the free phase turns it to the body's phase, so exp(b' sigma e_x) is not needed: one sine and
 * cosine; c q_i + s qa with qa = q_i (x) [0, a'/|a'|] from gs_coning_setup, unit up to rounding)
 * and its rate in the same axes, w = [v, r0 a'_y, r0 a'_z]; u_ff = J dw/dt in those axes: the
 * burn term, the cycle's mean J (r(t + dt) - r0) / dt a'_perp turned to mid-cycle by
 * d = phi(t + dt/2) - phi(t) = v dt / 2 - a'_x (sigma(t + dt/2) - s0), the increment of sigma
 * by the quadrature dt (3 r0 + r(t + dt)) / 8 (error O(dg/dt dt^3)), plus the turning term at
 * phi' = b' + (1 - r0) a'_x (spin_turn). |d| <= (|v| + |a'_x|) dt / 2 (1e-3 rad on the sails):
 * to first order below 0.01 rad, else gs_sincos. 1 / dt is fsw->inv_dt (spin_setup: no division
 * a step, the Cortex-M3 budget). Inputs as gsf_opt_reference's (s0 in [0, T_c], the
 * motion set up), so everything is finite. */
static void spin_burn(const gs_fsw_t *fsw, gs_real_t t_m, gs_real_t r0, gs_real_t s0, gs_real_t q_d[4],
                      gs_real_t w_d[3], gs_real_t u_ff[3])
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    const gs_coning_t *m = &fsw->ref;
    const gs_real_t dt = cfg->dt, v = m->a[0] + m->b;
    gs_real_t c, sn, r1, g, y, d, k, ph;
    uint32_t i;
    gs_sincos(GS_R(0.5) * m->amag * s0, &sn, &c);
    for (i = 0u; i < 4u; ++i) { q_d[i] = c * m->q_i[i] + sn * m->qa[i]; }
    w_d[0] = v; w_d[1] = r0 * m->a[1]; w_d[2] = r0 * m->a[2];
    gsb_warp_trusted(&fsw->burn, fsw->T_a + fsw->burn.t_b, t_m + dt, &r1, &g, &y);
    d = (v - m->a[0] * GS_R(0.25) * (GS_R(3.0) * r0 + r1)) * (GS_R(0.5) * dt);
    if (gs_fabs(d) <= GS_R(0.01)) {
        c = GS_R(1.0); sn = d;   /* first order: relative error at most d^2 / 2 = 5e-5 */
    } else {
        gs_sincos(d, &sn, &c);
    }
    k = (r1 - r0) * fsw->inv_dt;
    ph = m->b + (GS_R(1.0) - r0) * m->a[0];
    /* J (k R_x(d)^T a'_perp + w_d x ph e_x), the burn and turning terms (spin_turn) */
    u_ff[0] = GS_R(0.0);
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
        if (sp != 0) { spin_turn(cfg, w_d, fsw->ref.b, u_ff); }   /* J dw_d/dt of the coast (§23, §24) */
        return st;
    }
    /* burn: direct evaluation, the stepper re-anchored when the coast starts */
    *coast = 0;
    fsw->st_sync = 0;
    if (sp != 0) {
        spin_burn(fsw, t_m, r0, s0, q_d, w_d, u_ff);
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
