/* Flight module: plan adapters between the command and the planner, and the PLAN phase's
 * sub-steps that call them (csrc/fsw_plan.h, fsw_internal.h). */
#include "fsw_plan.h"

#include "fsw_internal.h"

#include "asym_internal.h"

#include "geoslew/asym.h"
#include "geoslew/eigen.h"
#include "fsw_optimal.h"   /* gsf_opt_active: the optimal execution plans for the full T */
#include "geoslew/natural.h"
#include "geoslew/plan_asym.h"
#include "geoslew/quat.h"
#include "geoslew/spin.h"
#include "quat_inline.h"

/* Fraction of u_max a spin-family reference may need (the PD loop keeps the rest). */
#define GS_FSW_REF_TORQUE_FRAC GS_R(0.5)
/* The same relative to the orbit frame (the sails of Chapter 5): the thesis's criterion of
 * Section 5.4.1, a reference whose peak torque exceeds the actuator limit is not flown
 * ("NA" in Table 5.4); slow sail references leave the PD loop the time the limit takes. */
#define GS_FSW_REF_TORQUE_FRAC_ORBIT GS_R(1.0)

/* Feasibility of a reference against the actuator limits, for a vehicle that enters it at
 * the hold's rate w_c (fsw->hold.a). The wheels carry only the change of body momentum, not
 * the momentum the body already has: a sail commanded while it spins about body x keeps its
 * spin J_1 v in the body (docs/derivations.md §7). dev[i] bounds |w_ref,i(t) - w_c,i| over
 * the reference [rad/s] (a constant component c: |c - w_c,i|; an oscillating one of
 * amplitude A: A + |w_c,i|). Checks: wheel momentum J_i dev_i <= h_max, and the spin-up
 * time max_i J_i |w0_i - w_c,i| / u_max + u_max / du_max <= spinup_frac t_avail, compared
 * multiplied through by u_max (one division: software on Cortex-M3). From rest (w_c = 0)
 * these are the checks on J_i |w_ref,i| and J_i |w0_i|. Nonzero when trackable. */
static int within_limits(const gs_fsw_cfg_t *cfg, const gs_real_t w_c[3], const gs_real_t w0[3],
                         const gs_real_t dev[3], gs_real_t t_avail)
{
    gs_real_t h_up = GS_R(0.0);
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        if (cfg->J[i] * dev[i] > cfg->h_max) { return 0; }
        h_up = gs_max(h_up, cfg->J[i] * gs_fabs(w0[i] - w_c[i]));
    }
    return h_up <= cfg->u_max * (cfg->spinup_frac * t_avail - cfg->u_max / cfg->du_max);
}

static void no_cone(gs_cone_t *c)
{
    c->kind = (int32_t)GS_CONE_NONE;
    c->boresight_B[0] = GS_R(1.0); c->boresight_B[1] = GS_R(0.0); c->boresight_B[2] = GS_R(0.0);
    c->axis_R[0] = GS_R(1.0); c->axis_R[1] = GS_R(0.0); c->axis_R[2] = GS_R(0.0);
    c->half_angle = GS_R(0.5);
}

static void planner_inertia(const gs_fsw_cfg_t *cfg, gs_real_t Jp[3])
{
    if (cfg->J_plan[0] > GS_R(0.0)) { gs_copy(cfg->J_plan, Jp, 3u); } else { gs_copy(cfg->J, Jp, 3u); }
}

/* Body x of unit q in reference axes: R(q) e_x. */
static void body_x(const gs_real_t q[4], gs_real_t x[3])
{
    x[0] = GS_R(1.0) - GS_R(2.0) * (q[2] * q[2] + q[3] * q[3]);
    x[1] = GS_R(2.0) * (q[1] * q[2] + q[0] * q[3]);
    x[2] = GS_R(2.0) * (q[1] * q[3] - q[0] * q[2]);
}

/* Angle [rad] between body x of q and the unit axis: atan2(|x x a|, x . a), in [0, pi]. */
static gs_real_t axis_miss(const gs_real_t q[4], const gs_real_t axis[3])
{
    gs_real_t x[3], c[3];
    body_x(q, x);
    gsv_cross(x, axis, c);
    return gs_atan2(gsv_norm(c), gsv_dot(x, axis));
}

/* The attitude q turned the shortest way so that body x points along the unit axis: the
 * fallback target of an axis command. q_r = [1 + x.a, x x a] normalised; when x is within
 * ~1e-3 rad of -a any perpendicular half turn does (about body y or z of q, the larger). */
static void axis_goal(const gs_real_t q[4], const gs_real_t axis[3], gs_real_t o[4])
{
    gs_real_t x[3], r[4], n2;
    body_x(q, x);
    r[0] = GS_R(1.0) + gsv_dot(x, axis);
    gsv_cross(x, axis, &r[1]);
    n2 = gsq_dot4(r, r);
    if (r[0] < GS_R(1.0e-6)) {
        /* anti-parallel: a half turn about the reference-frame axis perpendicular to x */
        gs_real_t p[3], e[3] = {GS_R(0.0), GS_R(0.0), GS_R(0.0)};
        const uint32_t k = (gs_fabs(x[1]) < gs_fabs(x[2])) ? 1u : 2u;
        e[k] = GS_R(1.0);
        gsv_cross(x, e, p);
        r[0] = GS_R(0.0); r[1] = p[0]; r[2] = p[1]; r[3] = p[2];
        n2 = gsv_dot(p, p);
    }
    n2 = GS_R(1.0) / gs_sqrt(n2);
    r[0] *= n2; r[1] *= n2; r[2] *= n2; r[3] *= n2;
    gsq_mul(r, q, o);
}

/* Pure-spin benchmark (Lemma 7): the constant body rate a = log(q_i* (x) q_f) / T_a of the
 * shorter way round, i.e. q(t) = q_i (x) exp(t a), a coning motion with b = 0. Closed form:
 * no planner work. Two sub-steps (Cortex-M3: each about half of it): the rate in the START
 * sub-step (purespin_rate), the motion's set-up and the limits in REFERENCE (purespin_ref). */
static GS_NOINLINE gs_status_t purespin_rate(gs_fsw_t *fsw, const gs_real_t q_i[4])
{
    gs_coning_t *mot = &fsw->ref;
    const gs_real_t inv_T = GS_R(1.0) / fsw->T_a;
    gs_real_t Q[4], u[3];
    gs_status_t st;
    /* short-way relative rotation q_i* (x) q_f (scalar >= 0; both unit, validated), then its
     * principal log */
    gsq_conj(q_i, Q);
    gsq_mul_unit(Q, fsw->cmd.q_f, Q);
    if (Q[0] < GS_R(0.0)) { Q[0] = -Q[0]; Q[1] = -Q[1]; Q[2] = -Q[2]; Q[3] = -Q[3]; }
    st = gs_quat_log(Q, 0, u);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-31 */
    mot->a[0] = u[0] * inv_T; mot->a[1] = u[1] * inv_T; mot->a[2] = u[2] * inv_T;
    mot->b = GS_R(0.0);
    gs_copy(q_i, mot->q_i, 4u);
    return GS_OK;
}

static GS_NOINLINE gs_status_t purespin_ref(gs_fsw_t *fsw, int *ok)
{
    gs_coning_t *mot = &fsw->ref;
    gs_real_t amp[3];
    const gs_status_t st = gs_coning_setup(mot);
    if (st == GS_OK) {
        amp[0] = gs_fabs(mot->a[0] - fsw->hold.a[0]); amp[1] = gs_fabs(mot->a[1] - fsw->hold.a[1]);
        amp[2] = gs_fabs(mot->a[2] - fsw->hold.a[2]);
        *ok = within_limits(&fsw->cfg, fsw->hold.a, mot->a, amp, fsw->T_a);
    }
    return st;
}

#if GS_FSW_EIGEN
/* Eigen-axis profile (eigen.h, docs/derivations.md §14) from q_i at rest to q_f at T_a, with
 * GS_FSW_EIGEN_FRAC of the torque and torque-rate limits; momentum checked against h_max. */
static GS_NOINLINE gs_status_t eigen_ref(gs_fsw_t *fsw, const gs_real_t q_i[4], int *ok)
{
    gs_eigen_req_t req;
    gs_status_t st;
    planner_inertia(&fsw->cfg, req.J);
    req.u_max = fsw->cfg.u_max;
    req.du_max = fsw->cfg.du_max;
    req.frac = GS_FSW_EIGEN_FRAC;
    gs_copy(q_i, req.q_i, 4u);
    gs_copy(fsw->cmd.q_f, req.q_f, 4u);
    req.T = fsw->T_a;
    st = gs_eigen_design(&req, &fsw->eigen);
    if (st == GS_OK) { *ok = (fsw->eigen.h_peak <= fsw->cfg.h_max) ? 1 : 0; }
    return st;
}
#endif /* GS_FSW_EIGEN */

static GS_NOINLINE gs_status_t begin_natural(gs_fsw_t *fsw, const gs_real_t q_i[4])
{
    gs_plan_natural_req_t req;
    gs_real_t Jp[3];
    planner_inertia(&fsw->cfg, Jp);
    req.J1 = Jp[0];
    req.Js = GS_R(0.5) * (Jp[1] + Jp[2]);
    gs_copy(q_i, req.q_i, 4u);
    gs_copy(fsw->cmd.q_f, req.q_f, 4u);
    req.T = fsw->T_a;
    req.w_max = fsw->cfg.w_max;
    no_cone(&req.cone);
    return gs_planner_begin_natural(&fsw->planner, &req);
}

/* Nonzero when the planning inertia Jp is axisymmetric about body x within GS_FSW_AXI_TOL
 * (the existing family); otherwise the natural controller plans the asymmetric family. */
static int axisym_about_x(const gs_real_t Jp[3])
{
    return gs_fabs(Jp[1] - Jp[2]) <= GS_FSW_AXI_TOL * gs_max(Jp[1], Jp[2]);
}

int gsf_plan_axisym(const gs_fsw_cfg_t *cfg)
{
    gs_real_t Jp[3];
    planner_inertia(cfg, Jp);
    return axisym_about_x(Jp);
}

#if GS_FSW_ASYM
/* gs_asym_t.ini_stage of the module's reference before its staged set-up (finish_asym) has
 * begun: outside the stages of asym.c (0 = GSA_ST_DONE: set up or failed, 1.. the stages
 * due), so "not begun" and "done" are told apart. */
#define FSW_ASYM_INI_NOT_BEGUN (-1)

static GS_NOINLINE gs_status_t begin_asym(gs_fsw_t *fsw, const gs_real_t q_i[4])
{
    gs_plan_asym_req_t req;
    planner_inertia(&fsw->cfg, req.J);
    gs_copy(q_i, req.q_i, 4u);
    gs_copy(fsw->cmd.q_f, req.q_f, 4u);
    req.T = fsw->T_a;
    req.w_max = fsw->cfg.w_max;
    no_cone(&req.cone);
    fsw->aref.ini_stage = FSW_ASYM_INI_NOT_BEGUN;   /* the reference's staged set-up (finish_asym) */
    fsw->aref.ev.stage = 0;    /* nor its staged sample at the arrival (gsf_plan_check) not begun */
    return gs_asym_planner_begin(&fsw->aplanner, &req);
}
#endif /* GS_FSW_ASYM */

static GS_NOINLINE gs_status_t begin_spin(gs_fsw_t *fsw, const gs_real_t q_i[4], const gs_real_t w_i[3])
{
    gs_plan_spin_req_t req;
    planner_inertia(&fsw->cfg, req.J);
    req.v = fsw->cmd.spin_v;
    gs_copy(q_i, req.q_i, 4u);
    if (fsw->cmd.target == (int32_t)GS_FSW_TARGET_AXIS) {
        req.target = (int32_t)GS_TARGET_AXIS;
        req.q_f[0] = GS_R(1.0); req.q_f[1] = GS_R(0.0); req.q_f[2] = GS_R(0.0); req.q_f[3] = GS_R(0.0);
        gs_copy(fsw->cmd.axis, req.axis_R, 3u);
    } else {
        req.target = (int32_t)GS_TARGET_ATTITUDE;
        gs_copy(fsw->cmd.q_f, req.q_f, 4u);
        req.axis_R[0] = GS_R(1.0); req.axis_R[1] = GS_R(0.0); req.axis_R[2] = GS_R(0.0);
    }
    req.T = fsw->T_a;
    req.w_max = fsw->cfg.w_max;
    req.v_free = 0;
    no_cone(&req.cone);
    /* least effort: the reference's torque bound plus joining it from the hold's rate and
     * leaving it for rest or the final spin (least F2 alone ignores both) */
    req.cost = (int32_t)GS_PLAN_COST_EFFORT;
    gs_copy(w_i, req.w_start, 3u);
    req.w_end[0] = (fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? fsw->cmd.spin_v : GS_R(0.0);
    req.w_end[1] = GS_R(0.0); req.w_end[2] = GS_R(0.0);
    return gs_planner_begin_spin(&fsw->planner, &req);
}

gs_status_t gsf_plan_setup(gs_fsw_t *fsw, const gs_real_t q_c[4], const gs_real_t w_c[3])
{
    const gs_fsw_cmd_t *cmd = &fsw->cmd;
    gs_status_t st;
    /* the hold: the command-time motion (rest: the command-time attitude) */
    gs_copy(w_c, fsw->hold.a, 3u);
    fsw->hold.b = GS_R(0.0);
    gs_copy(q_c, fsw->hold.q_i, 4u);
    /* the goal (axis_goal) is latched by gsf_plan_goal in the START sub-step, not in the
     * command step (Cortex-M3: the command step's heaviest part after the hold's set-up) */
#if GS_FSW_ASYM
    fsw->plan_asym = (cmd->controller == (int32_t)GS_FSW_CTRL_NATURAL && !gsf_plan_axisym(&fsw->cfg)) ? 1 : 0;
#else
    fsw->plan_asym = 0;   /* gs_fsw_command refused a natural command on such a body */
#endif
    fsw->t_ref = cmd->plan_reserve;
    fsw->T_a = cmd->T - ((cmd->controller == (int32_t)GS_FSW_CTRL_EIGEN || gsf_opt_active(fsw)) ? GS_R(0.0) : fsw->cfg.tau)
               - fsw->t_ref;
    if (!(fsw->T_a > GS_R(0.0))) { return GS_ERR_TIME; }
    st = gs_coning_setup(&fsw->hold);
    if (st == GS_OK && !(fsw->t_ref <= fsw->hold.t_max)) { st = GS_ERR_TIME; }
    return st;
}

void gsf_plan_goal(gs_fsw_t *fsw)
{
    /* hold.q_i is q_c to the bit (gs_coning_setup reads q_i only) */
    if (fsw->cmd.target == (int32_t)GS_FSW_TARGET_AXIS) {
        axis_goal(fsw->hold.q_i, fsw->cmd.axis, fsw->q_goal);
    } else {
        gs_copy(fsw->cmd.q_f, fsw->q_goal, 4u);
    }
}

gs_status_t gsf_plan_start(gs_fsw_t *fsw)
{
    gsf_plan_goal(fsw);
    /* the plan starts from the state the hold reaches at t_ref (its rate is w_c) */
    gs_status_t st = gs_coning_eval(&fsw->hold, fsw->t_ref, fsw->q_start, 0);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-31 */
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_PURESPIN) ? purespin_rate(fsw, fsw->q_start) : GS_OK;
}

gs_status_t gsf_plan_begin(gs_fsw_t *fsw)
{
#if GS_FSW_ASYM
    if (fsw->plan_asym != 0) { return begin_asym(fsw, fsw->q_start); }
#endif
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_NATURAL) ? begin_natural(fsw, fsw->q_start)
                                                                  : begin_spin(fsw, fsw->q_start, fsw->hold.a);
}

gs_status_t gsf_plan_resume(gs_fsw_t *fsw)
{
#if GS_FSW_ASYM
    if (fsw->plan_asym != 0) { return gs_asym_planner_resume(&fsw->aplanner, fsw->cfg.plan_budget); }
#endif
    return gs_planner_resume(&fsw->planner, fsw->cfg.plan_budget);
}

gs_status_t gsf_plan_progress(const gs_fsw_t *fsw, gs_plan_progress_t *out)
{
#if GS_FSW_ASYM
    gs_asym_plan_progress_t ap;
    gs_status_t st;
#endif
    if (fsw->plan_asym == 0) { return gs_planner_progress(&fsw->planner, out); }
#if GS_FSW_ASYM
    st = gs_asym_planner_progress(&fsw->aplanner, &ap);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-30 */
    out->work_used = ap.work_used;
    out->work_cap = ap.work_cap;
    out->roots = ap.roots;
    /* asymmetric stages in the terms of gs_plan_stage_t: seeds = the seed planner's scan,
     * Jacobian and Newton = refine, check, done */
    if (ap.stage == GS_PLAN_ASYM_STAGE_SETUP) { out->stage = (int32_t)GS_PLAN_STAGE_SETUP; }   /* GCOVR_EXCL_BR_LINE COV-33 */
    else if (ap.stage == GS_PLAN_ASYM_STAGE_SEED) { out->stage = (int32_t)GS_PLAN_STAGE_SCAN; }
    else if (ap.stage == GS_PLAN_ASYM_STAGE_CHECK) { out->stage = (int32_t)GS_PLAN_STAGE_CHECK; }
    else if (ap.stage == GS_PLAN_ASYM_STAGE_DONE) { out->stage = (int32_t)GS_PLAN_STAGE_DONE; }
    else { out->stage = (int32_t)GS_PLAN_STAGE_REFINE; }
    return GS_OK;
#else
    return GS_ERR_CONFIG;   /* unreachable: plan_asym is always 0 without GS_FSW_ASYM */
#endif
}

#if GS_FSW_ASYM
gs_status_t gsf_plan_sample(const gs_fsw_t *fsw, gs_real_t t, gs_real_t q[4], gs_real_t w[3])
{
    return gs_asym_eval(&fsw->aref, t, q, w);
}

/* Asymmetric-family result -> reference fsw->aref (closed form of asym.h on J_plan), with
 * the per-axis rate amplitudes of its motion for the limit check. The set-up (with its
 * Fourier or Hermite table) is done a stage per call (asym_internal.h gsa_init_begin /
 * gsa_init_next on the module's own instance: no copy on the stack), GS_PENDING until the
 * last; all of it in one call when planning in the command step (t_ref = 0). Bounded:
 * GSA_INIT_STAGES_MAX + 1 stages. */
static GS_NOINLINE gs_status_t finish_asym(gs_fsw_t *fsw, const gs_real_t q_i[4], gs_real_t *miss, int *ok)
{
    gs_plan_asym_out_t po;
    gs_real_t amp[3];
    gs_asym_t *a = &fsw->aref;
    gs_status_t st = gs_asym_planner_result(&fsw->aplanner, &po);
    uint32_t k;
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-30 */
    if (a->ini_stage == FSW_ASYM_INI_NOT_BEGUN) {
        gs_asym_cfg_t ac;
        planner_inertia(&fsw->cfg, ac.J);
        gs_copy(po.w0, ac.w0, 3u);
        gs_copy(q_i, ac.q_i, 4u);
        a->ini_stage = 0;   /* asym.c GSA_ST_DONE (asym.h), unless gsa_init_begin leaves a stage due */
        st = gsa_init_begin(a, &ac, 1);
    } else {
        st = gsa_init_next(a);
    }
    if (fsw->t_ref <= GS_R(0.0)) {
        for (k = 0u; st == GS_PENDING && k < GSA_INIT_STAGES_MAX; ++k) { st = gsa_init_next(a); }   /* GCOVR_EXCL_BR_LINE COV-32 */
    }
    if (st != GS_OK) { return st; }   /* GS_PENDING: more stages next call */
    for (k = 0u; k < 3u; ++k) { amp[k] = gs_fabs(po.w0[k]); }
    if (a->kind == GS_ASYM_KIND_ASYM) {
        for (k = 0u; k < 3u; ++k) { amp[a->w_axis[k]] = gs_fabs(a->amp[k]); }
    } else if (a->kind == GS_ASYM_KIND_AXISYM) {
        amp[a->n_axis[1]] = a->nat.sigma1; amp[a->n_axis[2]] = a->nat.sigma1;
    } else {
        /* a pure spin: its constant rate |w0| per axis */
    }
    *ok = within_limits(&fsw->cfg, fsw->hold.a, po.w0, amp, fsw->T_a);
    *miss = po.angle_error;
    return GS_OK;
}
#endif /* GS_FSW_ASYM */

/* Natural-motion result -> reference (inertia diag(J1, Js, Js) of the request). */
static GS_NOINLINE gs_status_t finish_natural(gs_fsw_t *fsw, const gs_real_t q_i[4], gs_real_t *miss, int *ok)
{
    gs_plan_natural_out_t po;
    gs_natural_cfg_t nc;
    gs_natural_t nm;
    gs_real_t amp[3], Jp[3];
    gs_status_t st = gs_planner_result_natural(&fsw->planner, &po);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-30 */
    planner_inertia(&fsw->cfg, Jp);
    nc.J1 = Jp[0]; nc.Js = GS_R(0.5) * (Jp[1] + Jp[2]);
    gs_copy(po.w0, nc.w0, 3u);
    gs_copy(q_i, nc.q_i, 4u);
    st = gs_natural_init(&nm, &nc);
    if (st != GS_OK) { return st; }
    amp[0] = gs_fabs(po.w0[0] - fsw->hold.a[0]);
    amp[1] = nm.sigma1 + gs_fabs(fsw->hold.a[1]); amp[2] = nm.sigma1 + gs_fabs(fsw->hold.a[2]);
    *ok = within_limits(&fsw->cfg, fsw->hold.a, po.w0, amp, fsw->T_a);
    *miss = po.angle_error;
    fsw->ref = nm.motion;
    return GS_OK;
}

/* Spin-repointing result -> reference, with the peak torque bounds of eq 5.43. */
static GS_NOINLINE gs_status_t finish_spin(gs_fsw_t *fsw, const gs_real_t q_i[4], gs_real_t *miss, int *ok)
{
    gs_plan_spin_out_t po;
    gs_spin_cfg_t sc;
    gs_spin_t sp;
    gs_real_t w0[3], amp[3], Jp[3], sb, cb, alpha, n1, n2, n3, lim;
    gs_status_t st = gs_planner_result_spin(&fsw->planner, &po);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-30 */
    sc.v = po.v; sc.zeta = po.zeta; sc.psi = po.psi; sc.beta = po.beta;
    gs_copy(q_i, sc.q_i, 4u);
    st = gs_spin_init(&sp, &sc);
    if (st != GS_OK) { return st; }
    planner_inertia(&fsw->cfg, Jp);
    gs_sincos(po.beta, &sb, &cb);
    w0[0] = po.v; w0[1] = po.zeta * sb; w0[2] = po.zeta * cb;
    amp[0] = gs_fabs(po.v - fsw->hold.a[0]);
    amp[1] = gs_fabs(po.zeta) + gs_fabs(fsw->hold.a[1]); amp[2] = gs_fabs(po.zeta) + gs_fabs(fsw->hold.a[2]);
    *ok = within_limits(&fsw->cfg, fsw->hold.a, w0, amp, fsw->T_a);
    alpha = po.v + po.psi;
    n1 = GS_R(0.5) * gs_fabs(Jp[2] - Jp[1]) * po.zeta * po.zeta;
    n2 = gs_fabs(po.zeta * (Jp[1] * alpha + (Jp[0] - Jp[2]) * po.v));
    n3 = gs_fabs(po.zeta * (Jp[2] * alpha + (Jp[0] - Jp[1]) * po.v));
    lim = ((fsw->cfg.orbital_frame != 0) ? GS_FSW_REF_TORQUE_FRAC_ORBIT : GS_FSW_REF_TORQUE_FRAC) * fsw->cfg.u_max;
    if (!(n1 <= lim && n2 <= lim && n3 <= lim)) { *ok = 0; }
    *miss = po.angle_error;
    fsw->ref = sp.motion;
    return GS_OK;
}

gs_status_t gsf_plan_reference(gs_fsw_t *fsw)
{
    gs_status_t st;
    int ok = 0;
    fsw->plan_miss = GS_R(0.0);
    if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_PURESPIN) {
        st = purespin_ref(fsw, &ok);
#if GS_FSW_EIGEN
    } else if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) {
        st = eigen_ref(fsw, fsw->q_start, &ok);
#endif
#if GS_FSW_ASYM
    } else if (fsw->plan_asym != 0) {
        st = finish_asym(fsw, fsw->q_start, &fsw->plan_miss, &ok);
#endif
    } else if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_NATURAL) {
        st = finish_natural(fsw, fsw->q_start, &fsw->plan_miss, &ok);
    } else {
        st = finish_spin(fsw, fsw->q_start, &fsw->plan_miss, &ok);
    }
    fsw->plan_ok = (st == GS_OK && ok) ? 1 : 0;
    return st;
}

gs_status_t gsf_plan_check(gs_fsw_t *fsw, int32_t *fb)
{
    gs_real_t q_T[4], own;
    gs_status_t st;
    *fb = (int32_t)GS_FSW_FALLBACK_NONE;
    /* the miss of the reference that will be flown, evaluated directly at its arrival */
    if (0) {
#if GS_FSW_EIGEN
    } else if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) {
        st = gs_eigen_eval(&fsw->eigen, fsw->T_a, q_T, 0, 0);
#endif
#if GS_FSW_ASYM
    } else if (fsw->plan_asym != 0) {
        /* a piece a call (asym_internal.h gsa_eval_begin / next: GS_PENDING until the last;
         * all at once when planning in the command step) */
        gs_asym_t *a = &fsw->aref;
        uint32_t k;
        st = (a->ev.stage == 0) ? gsa_eval_begin(a, &a->ev, fsw->T_a) : gsa_eval_next(a, &a->ev, q_T, 0);
        if (fsw->t_ref <= GS_R(0.0)) {
            for (k = 0u; st == GS_PENDING && k < GSA_RJ_CALLS_MAX + 2u; ++k) { st = gsa_eval_next(a, &a->ev, q_T, 0); }   /* GCOVR_EXCL_BR_LINE COV-92 */
        }
        if (st == GS_PENDING) { return st; }
#endif
    } else {
        st = gs_coning_eval(&fsw->ref, fsw->T_a, q_T, 0);
    }
    if (st != GS_OK) { return st; }
    if (fsw->cmd.target == (int32_t)GS_FSW_TARGET_AXIS) {
        own = axis_miss(q_T, fsw->cmd.axis);
    } else {
        st = gs_quat_angle(q_T, fsw->cmd.q_f, &own);
        if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-31 */
    }
    if (!(own <= GS_FSW_PLAN_MISS_TOL) || !(gs_fabs(fsw->plan_miss) <= GS_FSW_PLAN_MISS_TOL)) {
        *fb = (int32_t)GS_FSW_FALLBACK_PLAN_MISS;
        return GS_OK;
    }
    if (fsw->cmd.target == (int32_t)GS_FSW_TARGET_AXIS) { gs_copy(q_T, fsw->q_goal, 4u); }
    if (fsw->plan_ok == 0) { *fb = (int32_t)GS_FSW_FALLBACK_LIMITS; }
    return GS_OK;
}

/* Table 5.7 benchmark (docs/derivations.md §12): the target's pure spin from t = 0, i.e.
 * the SPIN phase (spin_end_ref: q_goal (x) exp(v (t - t_switch) e_x), w_d = v e_x) on the
 * whole manoeuvre; closed form, no planner, no fallback. */
static void start_spin_target(gs_fsw_t *fsw)
{
    gsf_set_phase(fsw, (int32_t)GS_FSW_PHASE_SPIN);
}

/* Latch the manoeuvre at the first good step after gs_fsw_command: the clock starts, and
 * the planner begins from the measured state q_c, w_c (plan frame). */
GS_NOINLINE void gsf_start_manoeuvre(gs_fsw_t *fsw, const gs_real_t q_c[4], const gs_real_t w_c[3])
{
    gs_status_t st;
    fsw->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    fsw->plan_status = (int32_t)GS_OK;
    fsw->st_sync = 0;
    fsw->st_ahead_ok = 0;
    fsw->planning = 0;
    fsw->plan_begun = 0;
    fsw->plan_asym = 0;
    fsw->plan_cycles = 0u;
    fsw->t_ref = GS_R(0.0);
#if GS_FSW_OPTIMAL
    fsw->burn.t_b = GS_R(0.0);   /* no burns until gsf_opt_setup designs them (gsf_opt_spin) */
    fsw->burn_it = GS_R(0.0);
    fsw->burn_k = 0;
    fsw->wc_ok = 0;
#endif
    /* the eigen-axis profile arrives at rest at T: no stabilisation time */
    fsw->t_switch = fsw->cmd.T - ((fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) ? GS_R(0.0) : fsw->cfg.tau);
    gs_copy(fsw->cmd.q_f, fsw->q_goal, 4u);
    if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_QF) {
        gsf_set_phase(fsw, (int32_t)GS_FSW_PHASE_QF);
        return;
    }
    if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_SPINTARGET) {
        start_spin_target(fsw);
        return;
    }
    st = gsf_plan_setup(fsw, q_c, w_c);
    fsw->plan_status = (int32_t)st;
    if (st != GS_OK) {
        gsf_plan_goal(fsw);
        gsf_fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN);
    } else {
        fsw->planning = GS_FSW_PLANNING_START;
        fsw->plan_status = (int32_t)GS_PENDING;
        gsf_set_phase(fsw, (int32_t)GS_FSW_PHASE_PLAN);
    }
}

/* fsw_control's t_late = t_man + dt/4 of the current step (t_prev_ms is its stamp:
 * gsf_timing_step), formed by the same float operations. */
static gs_real_t t_late_now(const gs_fsw_t *fsw)
{
    return (gs_real_t)(uint32_t)(fsw->t_prev_ms - fsw->t0_ms) * GS_R(0.001) + GS_R(0.25) * fsw->cfg.dt;
}

/* Most steps ahead the stepper is set up for (track_stepper_ahead): with d <= 10,003 ms,
 * n d stays below 2^32. */
#define GS_FSW_AHEAD_STEPS_MAX GS_R(400000.0)

/* The planning sub-step GS_FSW_PLANNING_STEPPER (after the check of a plan flown by the
 * coning stepper, fsw_plan.c): set up st_ahead on ref for the motion time of the step
 * predicted to change PLAN to TRACK, so that the first TRACK step does not pay for the
 * stepper's set-up (four sines and cosines and the motion check: about a third of a
 * tracking step on Cortex-M4F). The prediction is the nominal clock: time stamps
 * t_ms + n d, d the shortest gap the timing check takes as one period (dt in ms), n >= 1 the fewest steps with t_man + (n + 1/4) dt >= t_ref
 * (fsw_control's rule; n = floor(x) + 1 for x = (t_ref - t_late) / dt, t_late = t_man + dt/4, one step late
 * in the tie x integral), x compared in floating point before its conversion; the motion time
 * is then formed from the predicted stamp exactly as fsw_control will form it. Nothing is
 * set up when TRACK starts in this step or n exceeds GS_FSW_AHEAD_STEPS_MAX (then TRACK
 * sets its stepper up itself, as after any mismatch). When the check ran in the
 * PLAN -> TRACK step itself, fsw_control takes the plan as final (the sub-step is not
 * needed: TRACK sets its stepper up in that step). */
static void track_stepper_ahead(gs_fsw_t *fsw)
{
    const uint32_t t_ms = fsw->t_prev_ms;
    const gs_real_t dt = fsw->cfg.dt;
    const gs_real_t x = (fsw->t_ref - t_late_now(fsw)) / dt;
    /* st_ahead_ok is 0 here: cleared by gsf_start_manoeuvre, set only here */
    if (gs_lt(GS_R(0.0), x) && gs_lt(x, GS_FSW_AHEAD_STEPS_MAX)) {
        const uint32_t d_ms = fsw->d_nom_lo;   /* the shortest nominal gap, <= 10,003 ms (fsw_timing.c) */
        const uint32_t n = (uint32_t)x + 1u;   /* x integral (a tie of the rule): one step late, a mismatch */
        const gs_real_t t_sw = (gs_real_t)(uint32_t)(t_ms + n * d_ms - fsw->t0_ms) * GS_R(0.001);   /* n d_ms < 2^32 */
        fsw->st_ahead_ok = (int32_t)(gs_coning_stepper_init(&fsw->ref, gs_max(t_sw - fsw->t_ref, GS_R(0.0)), dt,
                                                            &fsw->st_ahead) == GS_OK);
    }
}

/* The planning part of a PLAN step, one sub-step a step (fsw_plan.h): begin the planner,
 * spend at most cfg.plan_budget work units on it (gs_planner_resume), turn the finished
 * plan into the reference, check its miss. Out of line: the planner's frames are not on
 * the stack together with the control part's. */
GS_NOINLINE void gsf_plan_work(gs_fsw_t *fsw)
{
    gs_status_t st;
    int32_t fb = (int32_t)GS_FSW_FALLBACK_NONE;
    const int32_t sub = fsw->planning;
    if (sub == GS_FSW_PLANNING_STEPPER) {
        track_stepper_ahead(fsw);
        fsw->planning = 0;
        st = GS_OK;
    } else if (sub == GS_FSW_PLANNING_START) {
        st = gsf_plan_start(fsw);
        if (st == GS_OK) {   /* GCOVR_EXCL_BR_LINE COV-62 */
            /* the pure spin and the eigen-axis profile are closed form: no planner */
            fsw->planning = (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_PURESPIN ||
                             fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) ? GS_FSW_PLANNING_REFERENCE
                                                                                : GS_FSW_PLANNING_BEGIN;
        }
    } else if (sub == GS_FSW_PLANNING_BEGIN) {
        /* a sub-step of its own: the planner's validation and set-up cost about a control
         * step on Cortex-M3 */
        st = gsf_plan_begin(fsw);
        if (st == GS_OK) {
            fsw->plan_begun = 1;
            fsw->planning = GS_FSW_PLANNING_RESUME;
        }
    } else if (sub == GS_FSW_PLANNING_RESUME) {
        st = gsf_plan_resume(fsw);
        ++fsw->plan_cycles;
        if (st == GS_OK) { fsw->planning = GS_FSW_PLANNING_REFERENCE; }
    } else if (sub == GS_FSW_PLANNING_REFERENCE) {
        st = gsf_plan_reference(fsw);
        if (st == GS_OK) {
            fsw->planning = (gsf_opt_active(fsw)
#if GS_FSW_OPTIMAL
                             || fsw->cmd.execution == (int32_t)GS_FSW_EXEC_OPTIMAL   /* the sail family (§24) */
#endif
                             ) ? GS_FSW_PLANNING_BURN : GS_FSW_PLANNING_CHECK;
        }
    } else if (sub == GS_FSW_PLANNING_BURN) {
        st = gsf_opt_setup(fsw, &fsw->plan_ok);
        if (st == GS_OK) { fsw->planning = GS_FSW_PLANNING_RESCALE; }
    } else if (sub == GS_FSW_PLANNING_RESCALE) {
        st = gsf_opt_rescale(fsw);
        if (st == GS_OK) { fsw->planning = GS_FSW_PLANNING_CHECK; }
    } else {
        st = gsf_plan_check(fsw, &fb);
        /* a reference of the coning stepper (not the eigen-axis profile or the asymmetric
         * family) gets its tracking stepper set up in a sub-step of its own, the last
         * (track_stepper_ahead), unless the check falls back; when TRACK starts in this
         * very step (R = 0 among them), fsw_control ends the planning with it. (The optimal execution's reference steps its own motion,
         * fsw_optimal.c: the stepper set up ahead is then not taken.) */
        if (st == GS_OK) {
            fsw->planning = (fb == (int32_t)GS_FSW_FALLBACK_NONE
#if GS_FSW_ASYM
                             && fsw->plan_asym == 0
#endif
#if GS_FSW_EIGEN
                             && fsw->cmd.controller != (int32_t)GS_FSW_CTRL_EIGEN
#endif
                             ) ? GS_FSW_PLANNING_STEPPER : 0;
        }
    }
    if (st == GS_OK || st == GS_PENDING) {
        fsw->plan_status = (fsw->planning == 0) ? (int32_t)GS_OK : (int32_t)GS_PENDING;
        if (fb != (int32_t)GS_FSW_FALLBACK_NONE) { gsf_fall_back(fsw, fb); }
        return;
    }
    fsw->plan_status = (int32_t)st;
    gsf_fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN);
}

/* plan_reserve = 0: the ground accepts the planning inside the command step (software in
 * the loop on a host, a fast computer): every sub-step runs now, the planner resumed once
 * with cfg.plan_budget; a plan not finished by then is not ready at t_ref = 0 (PLAN_TIME).
 * Bounded: at most the seven sub-steps start, begin, resume, reference, burn and rescale
 * (optimal execution), check, and the sail family's further burn designs
 * (GS_FSW_OPT_EXTRA_SUBSTEPS, fsw_optimal.h). */
GS_NOINLINE void gsf_plan_in_command_step(gs_fsw_t *fsw)
{
    uint32_t i;
    for (i = 0u; i < 7u + GS_FSW_OPT_EXTRA_SUBSTEPS && fsw->planning != 0; ++i) {
        const int32_t sub = fsw->planning;
        gsf_plan_work(fsw);
        if (sub == GS_FSW_PLANNING_RESUME && fsw->planning == GS_FSW_PLANNING_RESUME) { break; }
    }
}
