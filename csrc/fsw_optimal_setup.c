/* Flight module: the set-up of the optimal execution (csrc/fsw_optimal.h, docs/derivations.md
 * §15 and §24), the PLAN phase's burn sub-steps: the burns designed onboard and the motion
 * rescaled. A unit of its own (cold: planning only) so that the flight image builds it for size
 * (tools/target/image.mk FLIGHT_OS) and the control step's reference (fsw_optimal.c) for speed. */
#include "fsw_optimal.h"

#include "geoslew/burn.h"
#include "geoslew/gsmath.h"

/* Fraction of u_max and du_max the feed-forward burns may use (the PD keeps the rest). */
#define GS_FSW_BURN_FRAC GS_R(0.9)
/* The sail family's burns are refused (the tau execution flown) when the torque or torque rate
 * left to them is below this fraction of u_max or du_max. */
#define GS_FSW_SPIN_BURN_MIN GS_R(0.05)

#if GS_FSW_OPTIMAL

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
 * torque turning in the body at most at s (|v| + |a_x|) leaves d of the torque rate. The burn's
 * own torque rate beyond its ramps (gs_burn_design is called with D = 0 and bounds only those,
 * g' H): its torque U_b turning with the set-point at up to s (|v| + |a_x|), and the coning part
 * growing with r at g s zeta |A - 2 r s B| <= U_b max(|A|, |A - 2 s B|) / J_t (g <= U_b / (J_t
 * zeta s)), at most U_b k; U_b is capped at d / (2 k) so that these take at most half of d, and
 * *dul = d - k U_b is left to the ramps. k > 0 (v > 0). Nonzero when U_b and *dul are at least
 * GS_FSW_SPIN_BURN_MIN of u_max, du_max. */
static int spin_limits(const gs_fsw_t *fsw, gs_real_t v, gs_real_t ax, gs_real_t zt, gs_real_t s,
                       gs_real_t *ul, gs_real_t *dul)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    const gs_real_t Jt = gs_max(cfg->J[1], cfg->J[2]), A = cfg->J[0] * v, B = Jt * ax;
    gs_real_t nc, nf, u, d, k;
    spin_ref_torque(fsw, v, ax, zt, s, &nc, &nf);
    u = GS_FSW_BURN_FRAC * cfg->u_max - nf;
    *ul = (u > nc) ? gs_sqrt(u * u - nc * nc) : GS_R(0.0);
    d = GS_FSW_BURN_FRAC * cfg->du_max - (nc + nf) * s * (gs_fabs(v) + gs_fabs(ax));
    k = s * (gs_fabs(v) + gs_fabs(ax)) + gs_max(gs_fabs(A), gs_fabs(A - GS_R(2.0) * s * B)) / Jt;
    if (k * *ul > GS_R(0.5) * d) { *ul = GS_R(0.5) * d / k; }
    *dul = d - k * *ul;
    return (*ul > GS_FSW_SPIN_BURN_MIN * cfg->u_max && *dul > GS_FSW_SPIN_BURN_MIN * cfg->du_max) ? 1 : 0;
}

/* The sail family's optimal execution (GS_FSW_CTRL_SPIN, axis target, END_SPIN;
 * docs/derivations.md §24): only the transverse rotation is warped, the spin about body x is
 * kept at v = a_x + b. The plan for T_a is rescaled to T_c = T_a - t_b by a' = s a (body x of
 * q_i (x) exp(sigma a') (x) exp(b' sigma e_x) depends on sigma a' only, so it points where the
 * plan's does at T_a) and b' = v - a'_x (the spin rate kept). Burns: H0 = J_t |a_perp| (the
 * transverse momentum), D = 0: the burn torque's turning with the set-point (at phi' = b' +
 * (1 - r) a'_x about body x, |phi'| <= s (|v| + |a_x|)) and the coning part's growth are
 * budgeted by spin_limits(s) in the torque rate left to the ramps (gs_burn_design's g_max^2 D
 * term is not that bound: D is in N m, the turning torque rate is g r D <= U_b |phi'|). The burn is gs_burn_plan's fixed point t_b = F(t_b),
 * F(t) = gs_burn_design(H0 s, 0, limits(s)).t_b with s = T_a / (T_a - t), the limits now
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
    gs_real_t s, ul, dul, ms;
    gs_burn_t b;
    fsw->burn.t_b = GS_R(0.0);   /* the tau execution until the burns are designed (gsf_opt_spin) */
    /* nothing transverse to burn (H0 = 0): the tau execution; else every design has t_b > 0 */
    if (!(zt > GS_R(0.0))) { return GS_OK; }
    /* 2 t < T: t is 0 or a design's t_b checked below 2 t_b < T (times 1.0001 in the last), so
     * T - t > 0 and s is finite, at most 2.0002 */
    s = T / (T - t);
    if (!spin_limits(fsw, v, ax, zt, s, &ul, &dul) ||
        gs_burn_design(Jt * zt * s, GS_R(0.0), ul, dul, last ? t : GS_R(0.0), &b) != GS_OK || !(GS_R(2.0) * b.t_b < T)) {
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
     * GS_RATE_MAX, dt_ms >= 1 (dt of at least 0.5 ms: the kept warp's stamp, spin_next) */
    ms = cfg->dt * GS_R(1000.0) + GS_R(0.5);   /* dt in (0, 10] s (gs_fsw_init): ms in (0.5, 10000.5] */
    if (!(b.t_b <= t) || !(Jt * (zt * s + gs_fabs(fsw->hold.a[1]) + gs_fabs(fsw->hold.a[2])) <= cfg->h_max) ||
        !(gs_fabs(v) + zt * s <= GS_RATE_MAX) || !(ms >= GS_R(1.0))) {
        return GS_OK;   /* the tau execution */
    }
    b.t_b = t;
    b.g_max = GS_R(1.0) / (t - b.t_r);
    mot->a[0] *= s; mot->a[1] *= s; mot->a[2] *= s;
    mot->b = v - mot->a[0];
    fsw->burn = b;
    fsw->T_a = T - b.t_b;
    fsw->inv_dt = GS_R(1.0) / cfg->dt;   /* dt > 0 (gs_fsw_init) */
    fsw->dt_ms = (uint32_t)ms;   /* in [1, 10000.5] */
    fsw->wc_ok = 0;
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
    const gs_status_t st = gs_coning_setup(&fsw->ref);
    if (st == GS_OK && fsw->cmd.controller == (int32_t)GS_FSW_CTRL_SPIN) {
        /* the sail family's burn-step constants (fsw_optimal.c spin_burn: fewer software float
         * operations a step, the Cortex-M3 budget); finite: |a'|, v within GS_RATE_MAX, dt <= 10 s */
        const gs_real_t hdt = GS_R(0.5) * fsw->cfg.dt;
        fsw->burn_c[0] = GS_R(0.5) * fsw->ref.amag;
        fsw->burn_c[1] = hdt * (fsw->ref.a[0] + fsw->ref.b);
        fsw->burn_c[2] = GS_R(0.25) * hdt * fsw->ref.a[0];
    }
    return st;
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

#endif /* GS_FSW_OPTIMAL */
