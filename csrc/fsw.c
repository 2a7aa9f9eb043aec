/* Flight module: manoeuvre sequencing (include/geoslew/fsw.h). The plan adapters are in
 * fsw_plan.c, the timing rule in fsw_timing.c, the desaturation law in fsw_desat.c. */
#include "geoslew/fsw.h"

#include "fsw_desat.h"
#include "fsw_optimal.h"
#include "fsw_plan.h"
#include "fsw_timing.h"
#include "geoslew/quat.h"
#include "quat_inline.h"
#include "track_internal.h"

#define GS_FSW_MAGIC 0x5F3D2C11u
#define GS_FSW_MISSED_MAX 100u
#define GS_FSW_DT_MAX GS_R(10.0)
/* fsw->planning: the planning sub-step the next PLAN step does (one a step, fsw_plan.h). */
#define GS_FSW_PLANNING_START 1
#define GS_FSW_PLANNING_RESUME 2
#define GS_FSW_PLANNING_REFERENCE 3
#define GS_FSW_PLANNING_CHECK 4
#define GS_FSW_PLANNING_BEGIN 5
#define GS_FSW_PLANNING_BURN 6      /* optimal execution: the burns and the motion's rate scale (fsw_optimal.h) */
#define GS_FSW_PLANNING_RESCALE 7   /* optimal execution: the rescaled motion set up */
/* Largest T [s] (gs_fsw_command). */
#define GS_FSW_TIME_MAX (GS_PHASE_MAX * GS_R(1000.0))
/* Quaternion feedback to a spin: |(p0, p1)| below which body x is taken as opposite its
 * target and the set-point's twist as the identity (qf_spin_ref). */
#define GS_QF_SPIN_N_MIN GS_R(1.0e-6)
/* th / (4 pi) below this converts to int32 exactly (float mantissa 2^23 in float). */
#define GS_FSW_TURNS_MAX GS_R(8388608.0)

static const gs_real_t k_qid[4] = {GS_R(1.0), GS_R(0.0), GS_R(0.0), GS_R(0.0)};

/* Every caller has checked x finite (gs_fsw_init, gs_fsw_command): the sign is what is left. */
static int nonneg_finite(gs_real_t x) { return (x >= GS_R(0.0)) ? 1 : 0; }

/* The one place the phase changes: the gains follow the phase (QF: k_*_qf; IDLE: none;
 * PLAN, TRACK, HOLD, SPIN: k_*_track), so the step never rewrites them in between. */
static void set_phase(gs_fsw_t *fsw, int32_t phase)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    fsw->phase = phase;
    if (phase == (int32_t)GS_FSW_PHASE_QF) {
        fsw->track.cfg.k_w = cfg->k_w_qf; fsw->track.cfg.k_q = cfg->k_q_qf;
    } else if (phase == (int32_t)GS_FSW_PHASE_IDLE) {
        fsw->track.cfg.k_w = GS_R(0.0); fsw->track.cfg.k_q = GS_R(0.0);
    } else {
        fsw->track.cfg.k_w = cfg->k_w_track; fsw->track.cfg.k_q = cfg->k_q_track;
    }
    /* integral action in quaternion feedback, the hold and the spin end only (track.h; the
     * spin end holds a pure spin: a sail's SRP torque is constant in body axes there), from
     * zero on every phase change (and on every new manoeuvre: gs_fsw_step sets i_phase = -1) */
    fsw->track.cfg.k_i = (phase == (int32_t)GS_FSW_PHASE_QF) ? cfg->k_i_qf
                       : ((phase == (int32_t)GS_FSW_PHASE_HOLD || phase == (int32_t)GS_FSW_PHASE_SPIN)
                          ? cfg->k_i_hold : GS_R(0.0));
    if (phase != fsw->i_phase) {   /* GCOVR_EXCL_BR_LINE COV-61 */
        (void)gs_track_reset_integral(&fsw->track);
        fsw->i_phase = phase;
    }
}

/* Fall back to quaternion feedback towards the goal, with the reason. */
static void fall_back(gs_fsw_t *fsw, int32_t reason)
{
    /* before the START sub-step the goal is not latched yet (gsf_plan_goal) */
    if (fsw->planning == GS_FSW_PLANNING_START) { gsf_plan_goal(fsw); }
    fsw->fallback = reason;
    fsw->planning = 0;
    fsw->st_sync = 0;
    set_phase(fsw, (int32_t)GS_FSW_PHASE_QF);
}

gs_status_t gs_fsw_init(gs_fsw_t *fsw, const gs_fsw_cfg_t *cfg)
{
    gs_track_cfg_t tc;
    gs_status_t st;
    uint32_t i, nz = 0u;
    if (fsw == 0 || cfg == 0) { return GS_ERR_NULL; }
    if (!gs_all_finite(cfg->J, 3u) || !gs_all_finite(cfg->J_plan, 3u) || !gs_isfinite(cfg->dt) ||
        !gs_isfinite(cfg->k_w_qf) || !gs_isfinite(cfg->k_q_qf) || !gs_isfinite(cfg->k_w_track) ||
        !gs_isfinite(cfg->k_q_track) || !gs_isfinite(cfg->u_max) || !gs_isfinite(cfg->du_max) ||
        !gs_isfinite(cfg->h_max) || !gs_isfinite(cfg->w_max) || !gs_isfinite(cfg->tau) ||
        !gs_isfinite(cfg->spinup_frac) || !gs_isfinite(cfg->track_err_max) ||
        !gs_isfinite(cfg->coast_off) || !gs_isfinite(cfg->coast_on) || !gs_isfinite(cfg->k_desat) ||
        !gs_isfinite(cfg->dipole_max) || !gs_all_finite(cfg->h_wd, 3u) || !gs_isfinite(cfg->k_i_qf) ||
        !gs_isfinite(cfg->k_i_hold) || !gs_isfinite(cfg->i_max) || !gs_isfinite(cfg->i_zone)) {
        return GS_ERR_NONFINITE;
    }
    for (i = 0u; i < 3u; ++i) {
        if (cfg->J_plan[i] < GS_R(0.0)) { return GS_ERR_INERTIA; }
        if (cfg->J_plan[i] > GS_R(0.0)) { ++nz; }
    }
    if (nz != 0u && nz != 3u) { return GS_ERR_INERTIA; }
    if (!(cfg->dt > GS_R(0.0)) || cfg->dt > GS_FSW_DT_MAX) { return GS_ERR_DT; }
    tc.J[0] = cfg->J[0]; tc.J[1] = cfg->J[1]; tc.J[2] = cfg->J[2];
    tc.k_w = cfg->k_w_qf; tc.k_q = cfg->k_q_qf;
    tc.u_max = cfg->u_max; tc.du_max = cfg->du_max;
    tc.coast_off = cfg->coast_off; tc.coast_on = cfg->coast_on;
    tc.k_i = cfg->k_i_qf; tc.i_max = cfg->i_max; tc.i_zone = cfg->i_zone;
    st = gs_track_check_cfg(&tc);
    if (st != GS_OK) { return st; }
    tc.k_w = cfg->k_w_track; tc.k_q = cfg->k_q_track; tc.k_i = cfg->k_i_hold;
    st = gs_track_check_cfg(&tc);
    if (st != GS_OK) { return st; }
    if (!(cfg->h_max > GS_R(0.0)) || !(cfg->w_max > GS_R(0.0)) || cfg->w_max > GS_RATE_MAX ||
        !nonneg_finite(cfg->tau) || !(cfg->spinup_frac > GS_R(0.0)) || cfg->spinup_frac > GS_R(1.0) ||
        !nonneg_finite(cfg->track_err_max) || !nonneg_finite(cfg->k_desat) || !nonneg_finite(cfg->dipole_max) ||
        (cfg->k_desat > GS_R(0.0) && !(cfg->dipole_max > GS_R(0.0)))) {
        return GS_ERR_RANGE;
    }
    if (cfg->plan_budget > GS_FSW_PLAN_BUDGET_MAX) { return GS_ERR_RANGE; }
    if (cfg->max_missed > GS_FSW_MISSED_MAX) { return GS_ERR_CONFIG; }
    st = gs_track_init(&fsw->track, &tc);
    if (st != GS_OK) { return st; }   /* GCOVR_EXCL_BR_LINE COV-41 */
    fsw->cfg = *cfg;
    if (fsw->cfg.plan_budget == 0u) { fsw->cfg.plan_budget = GS_FSW_PLAN_BUDGET_DEFAULT; }
    gsf_timing_nominal_range(cfg, &fsw->d_nom_lo, &fsw->d_nom_hi);
    fsw->magic = GS_FSW_MAGIC;
    return gs_fsw_reset(fsw);
}

gs_status_t gs_fsw_reset(gs_fsw_t *fsw)
{
    gs_status_t st;
    if (fsw == 0) { return GS_ERR_NULL; }
    if (fsw->magic != GS_FSW_MAGIC) { return GS_ERR_NOT_INIT; }
    st = gs_track_reset(&fsw->track, 0);
    if (st != GS_OK) { return st; }
    fsw->cmd_pending = 0;
    fsw->i_phase = -1;
    set_phase(fsw, (int32_t)GS_FSW_PHASE_IDLE);
    fsw->planning = 0;
    fsw->plan_begun = 0;
    fsw->plan_asym = 0;
    fsw->plan_cycles = 0u;
    fsw->t_ref = GS_R(0.0);
    fsw->T_a = GS_R(0.0);
    gs_copy(k_qid, fsw->q_goal, 4u);
    fsw->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    fsw->plan_status = (int32_t)GS_OK;
    fsw->st_sync = 0;
    fsw->t_switch = GS_R(0.0);
    fsw->t0_ms = 0u;
    fsw->t_prev_ms = 0u;
    fsw->have_prev = 0;
    gs_copy(k_qid, fsw->q_d, 4u);
    fsw->w_d[0] = GS_R(0.0); fsw->w_d[1] = GS_R(0.0); fsw->w_d[2] = GS_R(0.0);
    fsw->u[0] = GS_R(0.0); fsw->u[1] = GS_R(0.0); fsw->u[2] = GS_R(0.0);
    fsw->missed = 0u;
    fsw->faults = 0u;
    return GS_OK;
}

gs_status_t gs_fsw_command(gs_fsw_t *fsw, const gs_fsw_cmd_t *cmd)
{
    gs_fsw_cmd_t c;
    gs_status_t st;
    if (fsw == 0 || cmd == 0) { return GS_ERR_NULL; }
    if (fsw->magic != GS_FSW_MAGIC) { return GS_ERR_NOT_INIT; }
    c = *cmd;
    st = gsq_check_unit(cmd->q_f, c.q_f);
    if (st != GS_OK) { return st; }
    if (!gs_isfinite(cmd->T) || !gs_isfinite(cmd->spin_v) || !gs_isfinite(cmd->plan_reserve)) {
        return GS_ERR_NONFINITE;
    }
    if (!(cmd->T > GS_R(0.0)) || cmd->T > GS_FSW_TIME_MAX) { return GS_ERR_TIME; }
    if (!nonneg_finite(cmd->plan_reserve) || !(cmd->plan_reserve < cmd->T)) { return GS_ERR_RANGE; }
    if (cmd->controller != (int32_t)GS_FSW_CTRL_QF && cmd->controller != (int32_t)GS_FSW_CTRL_NATURAL &&
        cmd->controller != (int32_t)GS_FSW_CTRL_SPIN && cmd->controller != (int32_t)GS_FSW_CTRL_PURESPIN &&
        cmd->controller != (int32_t)GS_FSW_CTRL_SPINTARGET && cmd->controller != (int32_t)GS_FSW_CTRL_EIGEN) {
        return GS_ERR_CONFIG;
    }
    if (cmd->end != (int32_t)GS_FSW_END_REST && cmd->end != (int32_t)GS_FSW_END_SPIN) { return GS_ERR_CONFIG; }
    if (cmd->target != (int32_t)GS_FSW_TARGET_ATTITUDE && cmd->target != (int32_t)GS_FSW_TARGET_AXIS) {
        return GS_ERR_CONFIG;
    }
    if (cmd->execution != (int32_t)GS_FSW_EXEC_TAU &&
        (cmd->execution != (int32_t)GS_FSW_EXEC_OPTIMAL || cmd->controller != (int32_t)GS_FSW_CTRL_NATURAL)) {
        return GS_ERR_CONFIG;
    }
    if (cmd->target == (int32_t)GS_FSW_TARGET_AXIS) {
        gs_real_t n;
        if (cmd->controller != (int32_t)GS_FSW_CTRL_SPIN) { return GS_ERR_CONFIG; }
        if (!gs_all_finite(cmd->axis, 3u)) { return GS_ERR_NONFINITE; }
        n = gsv_norm(cmd->axis);
        if (!(n > GS_R(1.0e-6)) || !gs_isfinite(n)) { return GS_ERR_ZERO_NORM; }
        n = GS_R(1.0) / n;
        c.axis[0] = cmd->axis[0] * n; c.axis[1] = cmd->axis[1] * n; c.axis[2] = cmd->axis[2] * n;
    }
    if (cmd->end == (int32_t)GS_FSW_END_SPIN && cmd->controller != (int32_t)GS_FSW_CTRL_SPIN &&
        cmd->controller != (int32_t)GS_FSW_CTRL_PURESPIN && cmd->controller != (int32_t)GS_FSW_CTRL_SPINTARGET &&
        cmd->controller != (int32_t)GS_FSW_CTRL_QF) {
        return GS_ERR_CONFIG;
    }
    if (cmd->controller == (int32_t)GS_FSW_CTRL_SPINTARGET && cmd->end != (int32_t)GS_FSW_END_SPIN) {
        return GS_ERR_CONFIG;
    }
#if !GS_FSW_EIGEN
    /* built without the eigen-axis controller (geoslew/config.h, fsw.h) */
    if (cmd->controller == (int32_t)GS_FSW_CTRL_EIGEN) { return GS_ERR_CONFIG; }
#endif
#if !GS_FSW_OPTIMAL
    /* built without the optimal execution of natural motion (geoslew/config.h, fsw.h) */
    if (cmd->execution == (int32_t)GS_FSW_EXEC_OPTIMAL) { return GS_ERR_CONFIG; }
#endif
    /* the optimal execution rescales the axisymmetric family's coning motion (fsw_optimal.c):
     * a planning inertia that is not axisymmetric about body x flies the tau execution only */
    if (cmd->execution == (int32_t)GS_FSW_EXEC_OPTIMAL && !gsf_plan_axisym(&fsw->cfg)) { return GS_ERR_CONFIG; }
#if !GS_FSW_ASYM
    /* built without the asymmetric natural family: refused, not flown axisymmetrised (fsw.h) */
    if (cmd->controller == (int32_t)GS_FSW_CTRL_NATURAL && !gsf_plan_axisym(&fsw->cfg)) { return GS_ERR_CONFIG; }
#endif
    if ((cmd->controller == (int32_t)GS_FSW_CTRL_SPIN || cmd->end == (int32_t)GS_FSW_END_SPIN) &&
        (!(cmd->spin_v > GS_R(0.0)) || cmd->spin_v > GS_RATE_MAX)) {
        return GS_ERR_RANGE;
    }
    fsw->cmd = c;
    fsw->cmd_pending = 1;
    return GS_OK;
}

/* Quaternion feedback to the target's spin state (GS_FSW_CTRL_QF with GS_FSW_END_SPIN,
 * docs/derivations.md §18): a regulator, no path and no clock. */
static int qf_spin(const gs_fsw_t *fsw)
{
    return (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_QF && fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? 1 : 0;
}

/* Table 5.7 benchmark (docs/derivations.md §12): the target's pure spin from t = 0, i.e.
 * the SPIN phase (spin_end_ref: q_goal (x) exp(v (t - t_switch) e_x), w_d = v e_x) on the
 * whole manoeuvre; closed form, no planner, no fallback. */
static void start_spin_target(gs_fsw_t *fsw)
{
    set_phase(fsw, (int32_t)GS_FSW_PHASE_SPIN);
}

/* Latch the manoeuvre at the first good step after gs_fsw_command: the clock starts, and
 * the planner begins from the measured state q_c, w_c (plan frame). */
static GS_NOINLINE void start_manoeuvre(gs_fsw_t *fsw, const gs_real_t q_c[4], const gs_real_t w_c[3])
{
    gs_status_t st;
    fsw->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    fsw->plan_status = (int32_t)GS_OK;
    fsw->st_sync = 0;
    fsw->planning = 0;
    fsw->plan_begun = 0;
    fsw->plan_asym = 0;
    fsw->plan_cycles = 0u;
    fsw->t_ref = GS_R(0.0);
    /* the eigen-axis profile arrives at rest at T: no stabilisation time */
    fsw->t_switch = fsw->cmd.T - ((fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) ? GS_R(0.0) : fsw->cfg.tau);
    gs_copy(fsw->cmd.q_f, fsw->q_goal, 4u);
    if (fsw->cmd.controller == (int32_t)GS_FSW_CTRL_QF) {
        set_phase(fsw, (int32_t)GS_FSW_PHASE_QF);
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
        fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN);
    } else {
        fsw->planning = GS_FSW_PLANNING_START;
        fsw->plan_status = (int32_t)GS_PENDING;
        set_phase(fsw, (int32_t)GS_FSW_PHASE_PLAN);
    }
}

/* The planning part of a PLAN step, one sub-step a step (fsw_plan.h): begin the planner,
 * spend at most cfg.plan_budget work units on it (gs_planner_resume), turn the finished
 * plan into the reference, check its miss. Out of line: the planner's frames are not on
 * the stack together with the control part's. */
static GS_NOINLINE void plan_work(gs_fsw_t *fsw)
{
    gs_status_t st;
    int32_t fb = (int32_t)GS_FSW_FALLBACK_NONE;
    const int32_t sub = fsw->planning;
    if (sub == GS_FSW_PLANNING_START) {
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
        if (st == GS_OK) { fsw->planning = gsf_opt_active(fsw) ? GS_FSW_PLANNING_BURN : GS_FSW_PLANNING_CHECK; }
    } else if (sub == GS_FSW_PLANNING_BURN) {
        st = gsf_opt_setup(fsw, &fsw->plan_ok);
        if (st == GS_OK) { fsw->planning = GS_FSW_PLANNING_RESCALE; }
    } else if (sub == GS_FSW_PLANNING_RESCALE) {
        st = gsf_opt_rescale(fsw);
        if (st == GS_OK) { fsw->planning = GS_FSW_PLANNING_CHECK; }
    } else {
        st = gsf_plan_check(fsw, &fb);
        if (st == GS_OK) { fsw->planning = 0; }
    }
    if (st == GS_OK || st == GS_PENDING) {
        fsw->plan_status = (fsw->planning == 0) ? (int32_t)GS_OK : (int32_t)GS_PENDING;
        if (fb != (int32_t)GS_FSW_FALLBACK_NONE) { fall_back(fsw, fb); }
        return;
    }
    fsw->plan_status = (int32_t)st;
    fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN);
}

/* plan_reserve = 0: the ground accepts the planning inside the command step (software in
 * the loop on a host, a fast computer): every sub-step runs now, the planner resumed once
 * with cfg.plan_budget; a plan not finished by then is not ready at t_ref = 0 (PLAN_TIME).
 * Bounded: at most the seven sub-steps start, begin, resume, reference, burn and rescale
 * (optimal execution), check. */
static GS_NOINLINE void plan_in_command_step(gs_fsw_t *fsw)
{
    uint32_t i;
    for (i = 0u; i < 7u && fsw->planning != 0; ++i) {
        const int32_t sub = fsw->planning;
        plan_work(fsw);
        if (sub == GS_FSW_PLANNING_RESUME && fsw->planning == GS_FSW_PLANNING_RESUME) { break; }
    }
}

static void progress_out(const gs_fsw_t *fsw, gs_fsw_out_t *out)
{
    gs_plan_progress_t pr;
    out->plan_work = 0u; out->plan_cap = 0u;
    out->plan_stage = (int32_t)GS_PLAN_STAGE_IDLE;
    out->plan_cycles = fsw->plan_cycles;
    if (fsw->plan_begun != 0 && gsf_plan_progress(fsw, &pr) == GS_OK) {   /* GCOVR_EXCL_BR_LINE COV-62 */
        out->plan_work = pr.work_used; out->plan_cap = pr.work_cap; out->plan_stage = pr.stage;
    }
}

static void zero_out(gs_fsw_out_t *out, gs_status_t st)
{
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        out->torque[i] = GS_R(0.0); out->dipole[i] = GS_R(0.0); out->w_d[i] = GS_R(0.0);
    }
    gs_copy(k_qid, out->q_d, 4u);
    out->angle_err = GS_R(0.0); out->w_err = GS_R(0.0); out->t_man = GS_R(0.0);
    out->status = (int32_t)st;
    out->phase = (int32_t)GS_FSW_PHASE_IDLE;
    out->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    out->plan_status = (int32_t)GS_OK;
    out->coasting = 0;
    out->missed = 0u; out->faults = 0u;
    out->plan_work = 0u; out->plan_cap = 0u; out->plan_stage = (int32_t)GS_PLAN_STAGE_IDLE; out->plan_cycles = 0u;
}

/* Safe output: torque towards zero within the rate limit, no dipole. */
static gs_status_t safe_out(gs_fsw_t *fsw, gs_fsw_out_t *out, gs_status_t st)
{
    const gs_real_t step = fsw->cfg.du_max * fsw->cfg.dt;
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        gs_real_t u = fsw->u[i];
        u = (u > step) ? u - step : ((u < -step) ? u + step : GS_R(0.0));
        fsw->u[i] = u;
        fsw->track.u_prev[i] = u;
        out->torque[i] = u;
        out->dipole[i] = GS_R(0.0);
    }
    fsw->track.coasting = 0;
    ++fsw->faults;
    gs_copy(fsw->q_d, out->q_d, 4u);
    gs_copy(fsw->w_d, out->w_d, 3u);
    out->angle_err = GS_R(0.0);
    out->w_err = GS_R(0.0);
    out->t_man = (fsw->phase == (int32_t)GS_FSW_PHASE_IDLE) ? GS_R(0.0)
                 : (gs_real_t)(uint32_t)(fsw->t_prev_ms - fsw->t0_ms) * GS_R(0.001); /* wrapping difference */
    out->status = (int32_t)st;
    out->phase = fsw->phase;
    out->fallback = fsw->fallback;
    out->plan_status = fsw->plan_status;
    out->coasting = 0;
    out->missed = fsw->missed;
    out->faults = fsw->faults;
    progress_out(fsw, out);
    return st;
}

static int sensors_ok(const gs_fsw_cfg_t *cfg, const gs_fsw_in_t *in, gs_real_t q[4], gs_real_t q_oi[4])
{
    if (gsq_check_unit(in->q, q) != GS_OK) { return 0; }
    if (!gs_all_finite(in->w, 3u)) { return 0; }
    if (!gsv_rates_ok(in->w)) { return 0; }
    if (gs_lt(GS_R(0.0), cfg->k_desat) && (!gs_all_finite(in->h_w, 3u) || !gs_all_finite(in->b_B, 3u))) { return 0; }
    if (cfg->orbital_frame != 0) {
        if (gsq_check_unit(in->q_oi, q_oi) != GS_OK || !gs_all_finite(in->w_oi_I, 3u) ||
            !gsv_rates_ok(in->w_oi_I)) {
            return 0;
        }
    }
    return 1;
}

/* Spin-end reference q_goal (x) exp(v (t - t_switch) e_x). The phase is reduced modulo
 * 4 pi with the turn count validated in floating point before its conversion: t_man is
 * at most 2^32 ms and v at most GS_RATE_MAX, so the count stays below 3.5e6 (< 2^23)
 * unless t_switch = T - tau is hugely negative (a stabilisation time tau far beyond T),
 * where the phase is taken as is (tests/test_fsw_edges.py).
 * Quaternion feedback to a spin (free_phase = qf_spin, docs/derivations.md §18) has no clock: its
 * twist [c, s, 0, 0] is that of p = q_goal* (x) q about body x, [p0, p1] / n with
 * n = |(p0, p1)|, so that q_d is the member of the spin orbit {q_goal (x) exp(phi/2 e_x)}
 * nearest the measured attitude q and the error q_d* (x) q has no body-x part (the phase
 * is free; only the direction of body x and the rate are regulated). n below
 * GS_QF_SPIN_N_MIN is body x opposite its target (every phase equally near): the twist is
 * then the identity. q and q_goal are unit (sensors_ok, gs_fsw_command), so q_d is unit. */
static void spin_end_ref(const gs_fsw_t *fsw, int32_t free_phase, gs_real_t t_man, const gs_real_t q[4],
                         gs_real_t q_d[4], gs_real_t w_d[3])
{
    const gs_real_t *g = fsw->q_goal;
    gs_real_t s, c;
#ifdef GS_FIXED_KERNELS
    gs_real_t e[4];
#endif
    if (free_phase != 0) {
        /* p0, p1 of p = q_goal* (x) q */
        const gs_real_t p0 = g[0] * q[0] + g[1] * q[1] + g[2] * q[2] + g[3] * q[3];
        const gs_real_t p1 = g[0] * q[1] - g[1] * q[0] - g[2] * q[3] + g[3] * q[2];
        const gs_real_t n = gs_sqrt(p0 * p0 + p1 * p1);
        c = GS_R(1.0); s = GS_R(0.0);
        if (gs_lt(GS_QF_SPIN_N_MIN, n) != 0) {
            const gs_real_t inv = GS_R(1.0) / n;
            c = p0 * inv; s = p1 * inv;
        }
    } else {
        const gs_real_t four_pi = GS_R(2.0) * GS_TWO_PI;
        gs_real_t th = fsw->cmd.spin_v * (t_man - fsw->t_switch);
        const gs_real_t turns = th / four_pi;
        if (gs_abs_lt(turns, GS_FSW_TURNS_MAX) != 0) {
            th -= four_pi * (gs_real_t)(int32_t)turns;
        }
        gs_sincos(GS_R(0.5) * th, &s, &c);
    }
#ifdef GS_FIXED_KERNELS
    e[0] = c; e[1] = s; e[2] = GS_R(0.0); e[3] = GS_R(0.0);
    gsq_mul_unit(g, e, q_d);   /* the Q30 kernel: no float arithmetic on Cortex-M3 */
#else
    /* q_goal (x) [c, s, 0, 0] without the products by zero (the flash budget of the minimal image) */
    q_d[0] = c * g[0] - s * g[1]; q_d[1] = c * g[1] + s * g[0];
    q_d[2] = c * g[2] + s * g[3]; q_d[3] = c * g[3] - s * g[2];
#endif
    w_d[0] = fsw->cmd.spin_v; w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
}

/* Sample the stepper's motion (hold in PLAN, the plan in TRACK) at motion time t. */
static gs_status_t sample_ref(gs_fsw_t *fsw, const gs_coning_t *mot, gs_real_t t, gs_real_t q_d[4], gs_real_t w_d[3])
{
    gs_status_t st = GS_OK;
#if GS_FSW_ASYM
    if (mot == &fsw->ref && fsw->plan_asym != 0) { return gsf_plan_sample(fsw, t, q_d, w_d); }
#endif
    if (fsw->st_sync == 0) {
        st = gs_coning_stepper_init(mot, t, fsw->cfg.dt, &fsw->st);
        fsw->st_sync = (st == GS_OK) ? 1 : 0;
    }
    fsw->st.mot = mot;
    if (st == GS_OK) { st = gs_coning_stepper_next(&fsw->st, q_d, w_d); }
    return st;
}

static int out_finite(const gs_fsw_out_t *o)
{
    return gs_all_finite(o->torque, 3u) && gs_all_finite(o->dipole, 3u) && gs_all_finite(o->q_d, 4u) && /* GCOVR_EXCL_BR_LINE COV-42 */
           gs_all_finite(o->w_d, 3u) && gs_isfinite(o->angle_err) && gs_isfinite(o->w_err) && gs_isfinite(o->t_man); /* GCOVR_EXCL_BR_LINE COV-42 */
}

/* The control part of a step (phase changes, reference, tracking law, desaturation,
 * outputs), out of line so that its locals are not on the stack while the step plans. */
static GS_NOINLINE gs_status_t fsw_control(gs_fsw_t *fsw, const gs_fsw_in_t *in, const gs_real_t q_rel[4],
                                           const gs_real_t w_off[3], gs_real_t dt, gs_fsw_out_t *out)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_track_out_t to;
    gs_real_t w_dt[3], q_d[4], w_d[3], u_ff[3] = {GS_R(0.0), GS_R(0.0), GS_R(0.0)};
    gs_real_t t_man = GS_R(0.0), t_late;
    int32_t coast_ok = 1;
    const int32_t qs = qf_spin(fsw);   /* quaternion feedback to a spin state (§18) */
    gs_status_t st;
    uint32_t i;

    /* phase changes due by the clock */
    if (fsw->phase != (int32_t)GS_FSW_PHASE_IDLE) {
        t_man = (gs_real_t)(uint32_t)(in->t_ms - fsw->t0_ms) * GS_R(0.001); /* wrapping difference */
    }
    t_late = t_man + GS_R(0.25) * cfg->dt;
    if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN && !gs_lt(t_late, fsw->t_ref)) {
        if (fsw->planning != 0) {
            fsw->plan_status = (int32_t)GS_ERR_TIME;
            fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN_TIME);
        } else {
            fsw->st_sync = 0;
            set_phase(fsw, (int32_t)GS_FSW_PHASE_TRACK);
        }
    }
    /* quaternion feedback to a spin (END_SPIN) holds its set-point with the spin end's gains from T - tau (§18) */
    if ((fsw->phase == (int32_t)GS_FSW_PHASE_TRACK || (fsw->phase == (int32_t)GS_FSW_PHASE_QF && qs != 0)) &&
        !gs_lt(t_late, fsw->t_switch)) {
        set_phase(fsw, (fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? (int32_t)GS_FSW_PHASE_SPIN
                                                                  : (int32_t)GS_FSW_PHASE_HOLD);
    }

    /* reference for this cycle */
    gs_copy(q_rel, q_d, 4u);
    w_d[0] = GS_R(0.0); w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN || fsw->phase == (int32_t)GS_FSW_PHASE_TRACK) {
        const int32_t track = (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK) ? 1 : 0;
        /* motion time >= 0: the PLAN -> TRACK change is taken up to dt/4 early */
        const int32_t eigen = (track != 0 && fsw->cmd.controller == (int32_t)GS_FSW_CTRL_EIGEN) ? 1 : 0;
        if (eigen != 0) {
#if GS_FSW_EIGEN
            st = gs_eigen_track_ref(&fsw->eigen, cfg->J, cfg->k_w_track, gs_max(t_man - fsw->t_ref, GS_R(0.0)),
                                    cfg->dt, q_d, w_d);
#else
            st = GS_ERR_CONFIG;   /* unreachable: gs_fsw_command refuses EIGEN in this build */
#endif
        } else if (track != 0 && gsf_opt_active(fsw)) {   /* burns, coast, burns (fsw_optimal.h) */
            st = gsf_opt_reference(fsw, gs_max(t_man - fsw->t_ref, GS_R(0.0)), q_d, w_d, u_ff, &coast_ok);
        } else {
            st = sample_ref(fsw, track ? &fsw->ref : &fsw->hold,
                            track ? gs_max(t_man - fsw->t_ref, GS_R(0.0)) : t_man, q_d, w_d);
        }
        if (st != GS_OK) {
            fsw->plan_status = (int32_t)st;
            fall_back(fsw, (int32_t)GS_FSW_FALLBACK_PLAN);
        }
    }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_SPIN || (fsw->phase == (int32_t)GS_FSW_PHASE_QF && qs != 0)) {
        spin_end_ref(fsw, qs, t_man, q_rel, q_d, w_d);   /* the pure spin (quaternion feedback to it: phase free, §18) */
    } else if (fsw->phase == (int32_t)GS_FSW_PHASE_QF || fsw->phase == (int32_t)GS_FSW_PHASE_HOLD) {
        gs_copy(fsw->q_goal, q_d, 4u);
        w_d[0] = GS_R(0.0); w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    } else { /* PLAN, TRACK, IDLE: the reference set above */ }

    /* control */
    if (cfg->orbital_frame != 0) {
        for (i = 0u; i < 3u; ++i) { w_dt[i] = w_d[i] + w_off[i]; }
    } else {
        gs_copy(w_d, w_dt, 3u);   /* w_off is zero */
    }
    /* q_rel and in->w were validated by sensors_ok, dt by the timing check; the reference
     * is checked here (finite, rates within GS_RATE_MAX), so the tracking law runs without
     * re-validating (track_internal.h) */
    if (!gs_all_finite(q_d, 4u) || !gs_all_finite(w_dt, 3u)) { return safe_out(fsw, out, GS_ERR_NONFINITE); }
    if (!gsv_rates_ok(w_dt)) { return safe_out(fsw, out, GS_ERR_RANGE); }
    if (cfg->orbital_frame != 0 &&
        (fsw->phase == (int32_t)GS_FSW_PHASE_SPIN || fsw->phase == (int32_t)GS_FSW_PHASE_HOLD ||
         qs != 0)) {
        gsf_frame_feedforward(cfg, w_d, w_off, u_ff);   /* the reference is fixed in the orbit frame */
        st = gst_track_step_trusted(&fsw->track, q_rel, in->w, q_d, w_dt, dt, 0, u_ff, &to);
    } else {
        /* the optimal execution's burn torque is fed forward in TRACK only */
        if (fsw->phase != (int32_t)GS_FSW_PHASE_TRACK) { u_ff[0] = GS_R(0.0); u_ff[1] = GS_R(0.0); u_ff[2] = GS_R(0.0); }
        st = gst_track_step_trusted(&fsw->track, q_rel, in->w, q_d, w_dt, dt,
                                    (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && coast_ok != 0) ? 1 : 0, u_ff, &to);
    }
    if (st != GS_OK) { return safe_out(fsw, out, st); }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && gs_lt(GS_R(0.0), cfg->track_err_max) &&
        gs_lt(cfg->track_err_max, to.angle_err)) {
        fall_back(fsw, (int32_t)GS_FSW_FALLBACK_TRACKING);
    }

    /* outputs, checked whole before GS_OK (nothing non-finite is ever reported as good;
     * on a failed check safe_out overwrites all of *out) */
    gsf_desat_dipole(cfg, in->h_w, in->b_B, out->dipole);   /* eq 5.50 */
    gs_copy(to.u, out->torque, 3u);
    gs_copy(q_d, out->q_d, 4u);
    gs_copy(w_dt, out->w_d, 3u);
    out->angle_err = to.angle_err;
    out->w_err = to.w_err;
    out->t_man = t_man;
    if (!out_finite(out)) { return safe_out(fsw, out, GS_ERR_NONFINITE); }   /* GCOVR_EXCL_BR_LINE COV-42 */
    gs_copy(to.u, fsw->u, 3u);
    gs_copy(q_d, fsw->q_d, 4u);
    gs_copy(w_dt, fsw->w_d, 3u);
    out->status = (int32_t)GS_OK;
    out->phase = fsw->phase;
    out->fallback = fsw->fallback;
    out->plan_status = fsw->plan_status;
    out->coasting = to.coasting;
    out->missed = fsw->missed;
    out->faults = fsw->faults;
    progress_out(fsw, out);
    return GS_OK;
}

gs_status_t gs_fsw_step(gs_fsw_t *fsw, const gs_fsw_in_t *in, gs_fsw_out_t *out)
{
    const gs_fsw_cfg_t *cfg;
    gs_real_t q[4], q_oi[4], qc[4], q_rel[4], w_off[3], w_rel[3];
    gs_real_t dt = GS_R(0.0);
    gs_status_t st;
    uint32_t i;

    if (out == 0) { return GS_ERR_NULL; }
    if (fsw == 0) { zero_out(out, GS_ERR_NULL); return GS_ERR_NULL; }
    if (fsw->magic != GS_FSW_MAGIC) { zero_out(out, GS_ERR_NOT_INIT); return GS_ERR_NOT_INIT; }
    cfg = &fsw->cfg;
    if (in == 0) { return safe_out(fsw, out, GS_ERR_NULL); }

    st = gsf_timing_step(fsw, in->t_ms, &dt);
    if (st != GS_OK) { return safe_out(fsw, out, st); }

    /* sensors */
    if (!sensors_ok(cfg, in, q, q_oi)) {
        fsw->st_sync = 0;
        return safe_out(fsw, out, GS_ERR_SENSOR);
    }
    if (cfg->orbital_frame != 0) {
        gsq_conj(q_oi, qc);
        gsq_mul_unit(qc, q, q_rel);
        gsq_conj(q, qc);
        gsq_rotate_unit(qc, in->w_oi_I, w_off);     /* R(q)^T w_oi: orbit-frame rate in body axes */
    } else {
        gs_copy(q, q_rel, 4u);
        w_off[0] = GS_R(0.0); w_off[1] = GS_R(0.0); w_off[2] = GS_R(0.0);
    }

    if (fsw->cmd_pending != 0) {
        fsw->cmd_pending = 0;
        for (i = 0u; i < 3u; ++i) { w_rel[i] = in->w[i] - w_off[i]; }  /* rate relative to the plan frame */
        fsw->t0_ms = in->t_ms;
        fsw->track.coasting = 0;
        fsw->i_phase = -1;   /* a new manoeuvre starts its integrator from zero (set_phase) */
        start_manoeuvre(fsw, q_rel, w_rel);   /* validation and set-up only: no planning work */
        if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN && !(fsw->t_ref > GS_R(0.0))) { plan_in_command_step(fsw); }
    } else if (fsw->phase == (int32_t)GS_FSW_PHASE_PLAN && fsw->planning != 0) {
        plan_work(fsw);
    } else { /* no command, no planning work this step */ }

    return fsw_control(fsw, in, q_rel, w_off, dt, out);
}
