/* Flight module: sequencing, onboard planning, fallback, desaturation (include/geoslew/fsw.h). */
#include "geoslew/fsw.h"

#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/quat.h"
#include "geoslew/spin.h"
#include "quat_inline.h"
#include "track_internal.h"

#define GS_FSW_MAGIC 0x5F3D2C11u
#define GS_FSW_MISSED_MAX 100u
#define GS_FSW_DT_MAX GS_R(10.0)
/* Fraction of u_max a spin-family reference may need (the PD loop keeps the rest). */
#define GS_FSW_REF_TORQUE_FRAC GS_R(0.5)
/* |B|^2 [T^2] below which no dipole is commanded. */
#define GS_FSW_B2_MIN GS_R(1.0e-20)

/* Keep the planners' locals out of gs_fsw_step's frame (stack budget on the target). */
#if defined(__GNUC__)
#define GS_NOINLINE __attribute__((noinline))
#else
#define GS_NOINLINE
#endif

static const gs_real_t k_qid[4] = {GS_R(1.0), GS_R(0.0), GS_R(0.0), GS_R(0.0)};

static int nonneg_finite(gs_real_t x) { return gs_isfinite(x) && x >= GS_R(0.0); }

/* gs_fsw_step's timing check on a gap of d ms (d > 0): 0 for one nominal period, 1 for an
 * accepted gap that needs a resync (missed cycles or jitter beyond 0.1 %; *n periods),
 * -1 too short, -2 too long. */
static int32_t timing_check(const gs_fsw_cfg_t *cfg, uint32_t d, uint32_t *n)
{
    const gs_real_t dt = (gs_real_t)d * GS_R(0.001);
    if (dt < GS_R(0.5) * cfg->dt) { return -1; }
    if (dt > ((gs_real_t)cfg->max_missed + GS_R(1.5)) * cfg->dt) { return -2; }
    *n = (uint32_t)(dt / cfg->dt + GS_R(0.5));
    return (*n != 1u || gs_fabs(dt - cfg->dt) > GS_R(1.0e-3) * cfg->dt) ? 1 : 0;
}

/* The contiguous range of gaps [ms] timing_check takes as nominal, found by evaluating it
 * around dt (bounded: at most 2 dt / 1000 + 8 candidates); lo > hi when there is none. */
static void timing_nominal_range(const gs_fsw_cfg_t *cfg, uint32_t *lo, uint32_t *hi)
{
    const gs_real_t c = cfg->dt * GS_R(1000.0);
    const uint32_t from = (c > GS_R(5.0)) ? (uint32_t)(c * GS_R(0.998)) - 3u : 1u;
    const uint32_t to = (uint32_t)(c * GS_R(1.002)) + 3u;
    uint32_t d, n;
    *lo = 1u; *hi = 0u;
    for (d = from; d <= to; ++d) {
        if (timing_check(cfg, d, &n) == 0) {
            if (*lo > *hi) { *lo = d; }
            *hi = d;
        }
    }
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
    if (cfg->max_missed > GS_FSW_MISSED_MAX) { return GS_ERR_CONFIG; }
    st = gs_track_init(&fsw->track, &tc);
    if (st != GS_OK) { return st; }
    fsw->cfg = *cfg;
    timing_nominal_range(cfg, &fsw->d_nom_lo, &fsw->d_nom_hi);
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
    fsw->phase = (int32_t)GS_FSW_PHASE_IDLE;
    fsw->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    fsw->plan_status = (int32_t)GS_OK;
    fsw->st_sync = 0;
    fsw->t_switch = GS_R(0.0);
    fsw->t0_ms = 0u;
    fsw->t_prev_ms = 0u;
    fsw->i_phase = -1;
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
    if (!gs_isfinite(cmd->T) || !gs_isfinite(cmd->spin_v)) { return GS_ERR_NONFINITE; }
    if (!(cmd->T > GS_R(0.0)) || cmd->T > GS_PHASE_MAX * GS_R(1000.0)) { return GS_ERR_TIME; }
    if (cmd->controller != (int32_t)GS_FSW_CTRL_QF && cmd->controller != (int32_t)GS_FSW_CTRL_NATURAL &&
        cmd->controller != (int32_t)GS_FSW_CTRL_SPIN && cmd->controller != (int32_t)GS_FSW_CTRL_PURESPIN) {
        return GS_ERR_CONFIG;
    }
    if (cmd->end != (int32_t)GS_FSW_END_REST && cmd->end != (int32_t)GS_FSW_END_SPIN) { return GS_ERR_CONFIG; }
    if (cmd->end == (int32_t)GS_FSW_END_SPIN && cmd->controller != (int32_t)GS_FSW_CTRL_SPIN &&
        cmd->controller != (int32_t)GS_FSW_CTRL_PURESPIN) {
        return GS_ERR_CONFIG;
    }
    if ((cmd->controller == (int32_t)GS_FSW_CTRL_SPIN || cmd->end == (int32_t)GS_FSW_END_SPIN) &&
        (!(cmd->spin_v > GS_R(0.0)) || cmd->spin_v > GS_RATE_MAX)) {
        return GS_ERR_RANGE;
    }
    fsw->cmd = c;
    fsw->cmd_pending = 1;
    return GS_OK;
}

/* Feasibility of a reference with start rate w0 and per-axis rate amplitudes amp [rad/s]
 * against the actuator limits. Returns nonzero when trackable. */
static int within_limits(const gs_fsw_cfg_t *cfg, const gs_real_t w0[3], const gs_real_t amp[3],
                         gs_real_t t_avail)
{
    gs_real_t t_up = GS_R(0.0);
    uint32_t i;
    for (i = 0u; i < 3u; ++i) {
        if (cfg->J[i] * amp[i] > cfg->h_max) { return 0; }
        t_up = gs_max(t_up, cfg->J[i] * gs_fabs(w0[i]) / cfg->u_max);
    }
    t_up += cfg->u_max / cfg->du_max;
    return t_up <= cfg->spinup_frac * t_avail;
}

static void no_cone(gs_cone_t *c)
{
    c->kind = GS_CONE_NONE;
    c->boresight_B[0] = GS_R(1.0); c->boresight_B[1] = GS_R(0.0); c->boresight_B[2] = GS_R(0.0);
    c->axis_R[0] = GS_R(1.0); c->axis_R[1] = GS_R(0.0); c->axis_R[2] = GS_R(0.0);
    c->half_angle = GS_R(0.5);
}

/* Least-energy natural motion (planner inertia diag(J1, Js, Js), Js = mean(Jp2, Jp3)). */
static GS_NOINLINE gs_status_t plan_natural_ref(gs_fsw_t *fsw, const gs_real_t Jp[3], const gs_real_t q_i[4],
                                                gs_real_t T_a, int *ok)
{
    gs_plan_natural_req_t *req = &fsw->scratch.nat.req;
    gs_plan_natural_out_t *po = &fsw->scratch.nat.out;
    gs_natural_cfg_t *nc = &fsw->scratch.nat.cfg;
    gs_natural_t *nm = &fsw->scratch.nat.nm;
    gs_real_t amp[3];
    gs_status_t st;
    req->J1 = Jp[0];
    req->Js = GS_R(0.5) * (Jp[1] + Jp[2]);
    gs_copy(q_i, req->q_i, 4u);
    gs_copy(fsw->cmd.q_f, req->q_f, 4u);
    req->T = T_a;
    req->w_max = fsw->cfg.w_max;
    no_cone(&req->cone);
    st = gs_plan_natural(req, po);
    if (st == GS_OK) {
        nc->J1 = req->J1; nc->Js = req->Js;
        gs_copy(po->w0, nc->w0, 3u);
        gs_copy(q_i, nc->q_i, 4u);
        st = gs_natural_init(nm, nc);
    }
    if (st == GS_OK) {
        amp[0] = gs_fabs(po->w0[0]);
        amp[1] = nm->sigma1; amp[2] = nm->sigma1;
        *ok = within_limits(&fsw->cfg, po->w0, amp, T_a);
        fsw->ref = nm->motion;
    }
    return st;
}

/* Least-F2 spin repointing at the commanded spin rate. */
static GS_NOINLINE gs_status_t plan_spin_ref(gs_fsw_t *fsw, const gs_real_t Jp[3], const gs_real_t q_i[4],
                                             const gs_real_t w_now[3], gs_real_t T_a, int *ok)
{
    gs_plan_spin_req_t *req = &fsw->scratch.spin.req;
    gs_plan_spin_out_t *po = &fsw->scratch.spin.out;
    gs_spin_cfg_t *sc = &fsw->scratch.spin.cfg;
    gs_spin_t *sp = &fsw->scratch.spin.sp;
    gs_real_t w0[3], amp[3], sb, cb, alpha, n1, n2, n3, lim;
    gs_status_t st;
    gs_copy(Jp, req->J, 3u);
    req->v = fsw->cmd.spin_v;
    gs_copy(q_i, req->q_i, 4u);
    req->target = GS_TARGET_ATTITUDE;
    gs_copy(fsw->cmd.q_f, req->q_f, 4u);
    req->axis_R[0] = GS_R(1.0); req->axis_R[1] = GS_R(0.0); req->axis_R[2] = GS_R(0.0);
    req->T = T_a;
    req->w_max = fsw->cfg.w_max;
    req->v_free = 0;
    no_cone(&req->cone);
    /* least effort: the reference's torque bound plus joining it from the measured rate and
     * leaving it for rest or the final spin (least F2 alone ignores both) */
    req->cost = (int32_t)GS_PLAN_COST_EFFORT;
    gs_copy(w_now, req->w_start, 3u);
    req->w_end[0] = (fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? fsw->cmd.spin_v : GS_R(0.0);
    req->w_end[1] = GS_R(0.0); req->w_end[2] = GS_R(0.0);
    st = gs_plan_spin(req, po);
    if (st == GS_OK) {
        sc->v = po->v; sc->zeta = po->zeta; sc->psi = po->psi; sc->beta = po->beta;
        gs_copy(q_i, sc->q_i, 4u);
        st = gs_spin_init(sp, sc);
    }
    if (st == GS_OK) {
        gs_sincos(po->beta, &sb, &cb);
        w0[0] = po->v; w0[1] = po->zeta * sb; w0[2] = po->zeta * cb;
        amp[0] = gs_fabs(po->v); amp[1] = gs_fabs(po->zeta); amp[2] = gs_fabs(po->zeta);
        *ok = within_limits(&fsw->cfg, w0, amp, T_a);
        /* peak reference torque bounds of eq 5.43 */
        alpha = po->v + po->psi;
        n1 = GS_R(0.5) * gs_fabs(Jp[2] - Jp[1]) * po->zeta * po->zeta;
        n2 = gs_fabs(po->zeta * (Jp[1] * alpha + (Jp[0] - Jp[2]) * po->v));
        n3 = gs_fabs(po->zeta * (Jp[2] * alpha + (Jp[0] - Jp[1]) * po->v));
        lim = GS_FSW_REF_TORQUE_FRAC * fsw->cfg.u_max;
        if (n1 > lim || n2 > lim || n3 > lim) { *ok = 0; }
        fsw->ref = sp->motion;
    }
    return st;
}

/* Pure-spin benchmark (Lemma 7): the constant body rate a = log(q_i* (x) q_f) / T_a of the
 * shorter way round, i.e. q(t) = q_i (x) exp(t a), a coning motion with b = 0. */
static GS_NOINLINE gs_status_t plan_purespin_ref(gs_fsw_t *fsw, const gs_real_t q_i[4], gs_real_t T_a, int *ok)
{
    gs_coning_t *mot = &fsw->ref;
    gs_real_t Q[4], u[3], amp[3];
    gs_status_t st;
    /* short-way relative rotation q_i* (x) q_f (scalar >= 0), then its principal log */
    st = gs_quat_error(q_i, fsw->cmd.q_f, Q);
    if (st == GS_OK) { st = gs_quat_log(Q, 0, u); }
    if (st != GS_OK) { return st; }
    mot->a[0] = u[0] / T_a; mot->a[1] = u[1] / T_a; mot->a[2] = u[2] / T_a;
    mot->b = GS_R(0.0);
    gs_copy(q_i, mot->q_i, 4u);
    st = gs_coning_setup(mot);
    if (st == GS_OK) {
        amp[0] = gs_fabs(mot->a[0]); amp[1] = gs_fabs(mot->a[1]); amp[2] = gs_fabs(mot->a[2]);
        *ok = within_limits(&fsw->cfg, mot->a, amp, T_a);
    }
    return st;
}

/* Plan the latched command from attitude q_i (frame of the plan); sets phase/fallback. */
static GS_NOINLINE void plan_manoeuvre(gs_fsw_t *fsw, const gs_real_t q_i[4], const gs_real_t w_now[3])
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    const gs_fsw_cmd_t *cmd = &fsw->cmd;
    gs_real_t Jp[3], T_a;
    gs_status_t st;
    int ok = 0;
    if (cfg->J_plan[0] > GS_R(0.0)) { gs_copy(cfg->J_plan, Jp, 3u); } else { gs_copy(cfg->J, Jp, 3u); }
    fsw->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    fsw->plan_status = (int32_t)GS_OK;
    fsw->st_sync = 0;
    T_a = cmd->T - cfg->tau;
    fsw->t_switch = T_a;
    if (cmd->controller == (int32_t)GS_FSW_CTRL_QF) {
        fsw->phase = (int32_t)GS_FSW_PHASE_QF;
        return;
    }
    if (!(T_a > GS_R(0.0))) {
        fsw->plan_status = (int32_t)GS_ERR_TIME;
        fsw->fallback = (int32_t)GS_FSW_FALLBACK_PLAN;
        fsw->phase = (int32_t)GS_FSW_PHASE_QF;
        return;
    }
    if (cmd->controller == (int32_t)GS_FSW_CTRL_NATURAL) {
        st = plan_natural_ref(fsw, Jp, q_i, T_a, &ok);
    } else if (cmd->controller == (int32_t)GS_FSW_CTRL_PURESPIN) {
        st = plan_purespin_ref(fsw, q_i, T_a, &ok);
    } else {
        st = plan_spin_ref(fsw, Jp, q_i, w_now, T_a, &ok);
    }
    fsw->plan_status = (int32_t)st;
    if (st != GS_OK) {
        fsw->fallback = (int32_t)GS_FSW_FALLBACK_PLAN;
        fsw->phase = (int32_t)GS_FSW_PHASE_QF;
    } else if (!ok) {
        fsw->fallback = (int32_t)GS_FSW_FALLBACK_LIMITS;
        fsw->phase = (int32_t)GS_FSW_PHASE_QF;
    } else {
        fsw->phase = (int32_t)GS_FSW_PHASE_TRACK;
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
                 : (gs_real_t)(fsw->t_prev_ms - fsw->t0_ms) * GS_R(0.001);
    out->status = (int32_t)st;
    out->phase = fsw->phase;
    out->fallback = fsw->fallback;
    out->plan_status = fsw->plan_status;
    out->coasting = 0;
    out->missed = fsw->missed;
    out->faults = fsw->faults;
    return st;
}

static int sensors_ok(const gs_fsw_cfg_t *cfg, const gs_fsw_in_t *in, gs_real_t q[4], gs_real_t q_oi[4])
{
    if (gsq_check_unit(in->q, q) != GS_OK) { return 0; }
    if (!gs_all_finite(in->w, 3u)) { return 0; }
    if (!gsv_rates_ok(in->w)) { return 0; }
    if (gs_lt(GS_R(0.0), cfg->k_desat) && (!gs_all_finite(in->h_w, 3u) || !gs_all_finite(in->b_B, 3u))) { return 0; }
    if (cfg->orbital_frame != 0) {
        if (gsq_check_unit(in->q_oi, q_oi) != GS_OK || !gs_all_finite(in->w_oi_I, 3u)) { return 0; }
    }
    return 1;
}

/* Integral gain of the current phase (QF and HOLD only, track.h) and an integrator that
 * starts from zero on every phase change (a manoeuvre start included). */
static void fsw_integral_phase(gs_fsw_t *fsw)
{
    const int32_t ph = fsw->phase;
    fsw->track.cfg.k_i = (ph == (int32_t)GS_FSW_PHASE_QF) ? fsw->cfg.k_i_qf
                       : ((ph == (int32_t)GS_FSW_PHASE_HOLD) ? fsw->cfg.k_i_hold : GS_R(0.0));
    if (ph != fsw->i_phase) {
        (void)gs_track_reset_integral(&fsw->track);
        fsw->i_phase = ph;
    }
}

/* The control part of a step (reference, tracking law, desaturation, outputs), out of line
 * so that its locals are not on the stack while the step plans a new manoeuvre. */
static GS_NOINLINE gs_status_t fsw_control(gs_fsw_t *fsw, const gs_fsw_in_t *in, const gs_real_t q_rel[4],
                                           const gs_real_t w_off[3], gs_real_t dt, gs_fsw_out_t *out)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    gs_track_out_t to;
    gs_real_t w_dt[3], q_d[4], w_d[3], dip[3];
    gs_real_t t_man = GS_R(0.0);
    gs_status_t st;
    uint32_t i;

    /* reference for this cycle */
    gs_copy(q_rel, q_d, 4u);
    w_d[0] = GS_R(0.0); w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    if (fsw->phase != (int32_t)GS_FSW_PHASE_IDLE) {
        t_man = (gs_real_t)(in->t_ms - fsw->t0_ms) * GS_R(0.001);
    }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && t_man + GS_R(0.25) * cfg->dt >= fsw->t_switch) {
        fsw->phase = (fsw->cmd.end == (int32_t)GS_FSW_END_SPIN) ? (int32_t)GS_FSW_PHASE_SPIN
                                                                  : (int32_t)GS_FSW_PHASE_HOLD;
    }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK) {
        st = GS_OK;
        if (fsw->st_sync == 0) {
            st = gs_coning_stepper_init(&fsw->ref, t_man, cfg->dt, &fsw->st);
            fsw->st_sync = (st == GS_OK) ? 1 : 0;
        }
        fsw->st.mot = &fsw->ref;
        if (st == GS_OK) { st = gs_coning_stepper_next(&fsw->st, q_d, w_d); }
        if (st != GS_OK) {
            fsw->phase = (int32_t)GS_FSW_PHASE_QF;
            fsw->fallback = (int32_t)GS_FSW_FALLBACK_PLAN;
            fsw->plan_status = (int32_t)st;
            fsw->st_sync = 0;
        }
    }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_QF || fsw->phase == (int32_t)GS_FSW_PHASE_HOLD) {
        gs_copy(fsw->cmd.q_f, q_d, 4u);
        w_d[0] = GS_R(0.0); w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    } else if (fsw->phase == (int32_t)GS_FSW_PHASE_SPIN) {
        const gs_real_t four_pi = GS_R(2.0) * GS_TWO_PI;
        gs_real_t th = fsw->cmd.spin_v * (t_man - fsw->t_switch), s, c, e[4];
        th -= four_pi * (gs_real_t)(int32_t)(th / four_pi);
        gs_sincos(GS_R(0.5) * th, &s, &c);
        e[0] = c; e[1] = s; e[2] = GS_R(0.0); e[3] = GS_R(0.0);
        gsq_mul_unit(fsw->cmd.q_f, e, q_d);
        w_d[0] = fsw->cmd.spin_v; w_d[1] = GS_R(0.0); w_d[2] = GS_R(0.0);
    }

    /* control */
    if (fsw->phase == (int32_t)GS_FSW_PHASE_QF) {
        fsw->track.cfg.k_w = cfg->k_w_qf; fsw->track.cfg.k_q = cfg->k_q_qf;
    } else if (fsw->phase == (int32_t)GS_FSW_PHASE_IDLE) {
        fsw->track.cfg.k_w = GS_R(0.0); fsw->track.cfg.k_q = GS_R(0.0);
    } else {
        fsw->track.cfg.k_w = cfg->k_w_track; fsw->track.cfg.k_q = cfg->k_q_track;
    }
    fsw_integral_phase(fsw);
    if (cfg->orbital_frame != 0) {
        for (i = 0u; i < 3u; ++i) { w_dt[i] = w_d[i] + w_off[i]; }
    } else {
        gs_copy(w_d, w_dt, 3u);   /* w_off is zero */
    }
    /* q_rel and in->w were validated by sensors_ok, dt by the timing check; the reference
     * is checked here, so the tracking law runs without re-validating (track_internal.h) */
    if (!gs_all_finite(q_d, 4u) || !gs_all_finite(w_dt, 3u)) { return safe_out(fsw, out, GS_ERR_NONFINITE); }
    st = gst_track_step_trusted(&fsw->track, q_rel, in->w, q_d, w_dt, dt,
                       fsw->phase == (int32_t)GS_FSW_PHASE_TRACK ? 1 : 0, &to);
    if (st != GS_OK) { return safe_out(fsw, out, st); }
    if (fsw->phase == (int32_t)GS_FSW_PHASE_TRACK && gs_lt(GS_R(0.0), cfg->track_err_max) &&
        gs_lt(cfg->track_err_max, to.angle_err)) {
        fsw->phase = (int32_t)GS_FSW_PHASE_QF;
        fsw->fallback = (int32_t)GS_FSW_FALLBACK_TRACKING;
    }

    /* desaturation, eq 5.50: u_des = -k (h_w - h_wd), m = sat(B x u_des / |B|^2) */
    dip[0] = GS_R(0.0); dip[1] = GS_R(0.0); dip[2] = GS_R(0.0);
    if (gs_lt(GS_R(0.0), cfg->k_desat)) {
        gs_real_t ud[3], b2 = gsv_dot(in->b_B, in->b_B);
        for (i = 0u; i < 3u; ++i) { ud[i] = -cfg->k_desat * (in->h_w[i] - cfg->h_wd[i]); }
        if (gs_lt(GS_FSW_B2_MIN, b2)) {
            const gs_real_t inv_b2 = GS_R(1.0) / b2;   /* one division (software on Cortex-M3) */
            gsv_cross(in->b_B, ud, dip);
            for (i = 0u; i < 3u; ++i) { dip[i] *= inv_b2; }
        }
        if (gs_all_finite(dip, 3u)) {
            for (i = 0u; i < 3u; ++i) { dip[i] = gs_clamp_finite(dip[i], -cfg->dipole_max, cfg->dipole_max); }
        } else {
            dip[0] = GS_R(0.0); dip[1] = GS_R(0.0); dip[2] = GS_R(0.0);
        }
    }
    if (!gs_all_finite(to.u, 3u) || !gs_all_finite(q_d, 4u) || !gs_all_finite(w_d, 3u)) {
        return safe_out(fsw, out, GS_ERR_NONFINITE);
    }
    gs_copy(to.u, fsw->u, 3u);
    gs_copy(q_d, fsw->q_d, 4u);
    gs_copy(w_dt, fsw->w_d, 3u);
    gs_copy(to.u, out->torque, 3u);
    gs_copy(dip, out->dipole, 3u);
    gs_copy(q_d, out->q_d, 4u);
    gs_copy(w_dt, out->w_d, 3u);
    out->angle_err = to.angle_err;
    out->w_err = to.w_err;
    out->t_man = t_man;
    out->status = (int32_t)GS_OK;
    out->phase = fsw->phase;
    out->fallback = fsw->fallback;
    out->plan_status = fsw->plan_status;
    out->coasting = to.coasting;
    out->missed = fsw->missed;
    out->faults = fsw->faults;
    return GS_OK;
}

gs_status_t gs_fsw_step(gs_fsw_t *fsw, const gs_fsw_in_t *in, gs_fsw_out_t *out)
{
    gs_fsw_cfg_t *cfg;
    gs_real_t q[4], q_oi[4], qc[4], q_rel[4], w_off[3], w_dt[3];
    gs_real_t dt;
    int32_t resync = 0;
    uint32_t i, d, n;

    if (out == 0) { return GS_ERR_NULL; }
    if (fsw == 0) { zero_out(out, GS_ERR_NULL); return GS_ERR_NULL; }
    if (fsw->magic != GS_FSW_MAGIC) { zero_out(out, GS_ERR_NOT_INIT); return GS_ERR_NOT_INIT; }
    cfg = &fsw->cfg;
    if (in == 0) { return safe_out(fsw, out, GS_ERR_NULL); }

    /* timing */
    dt = cfg->dt;
    if (fsw->have_prev != 0) {
        d = in->t_ms - fsw->t_prev_ms;
        if (d == 0u || d > 0x7FFFFFFFu) { return safe_out(fsw, out, GS_ERR_DT); }
        dt = (gs_real_t)d * GS_R(0.001);
        if (d < fsw->d_nom_lo || d > fsw->d_nom_hi) {   /* integer compares on the nominal path */
            const int32_t tc = timing_check(cfg, d, &n);
            if (tc == -1) { return safe_out(fsw, out, GS_ERR_DT); }
            if (tc == -2) {
                fsw->t_prev_ms = in->t_ms;
                fsw->st_sync = 0;
                return safe_out(fsw, out, GS_ERR_DT);
            }
            if (n > 1u) { fsw->missed += n - 1u; }
            resync = (tc != 0) ? 1 : 0;
        }
    }
    fsw->t_prev_ms = in->t_ms;
    fsw->have_prev = 1;
    if (resync != 0) { fsw->st_sync = 0; }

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
        for (i = 0u; i < 3u; ++i) { w_dt[i] = in->w[i] - w_off[i]; }  /* rate relative to the plan frame */
        plan_manoeuvre(fsw, q_rel, w_dt);
        fsw->t0_ms = in->t_ms;
        fsw->track.coasting = 0;
        fsw->i_phase = -1;   /* a new manoeuvre starts its integrator from zero */
    }

    return fsw_control(fsw, in, q_rel, w_off, dt, out);
}
