/* Flight module: configuration, reset and command acceptance (include/geoslew/fsw.h):
 * gs_fsw_init, gs_fsw_reset, gs_fsw_command. The control step is in fsw.c; this file is apart
 * so that images can build these once-per-manoeuvre paths for size (tools/target/image.mk
 * compiles it at -Os on Cortex-M4F, the control step at -O2). */
#include "geoslew/fsw.h"

#include <stddef.h>
#include <string.h>

#include "fsw_internal.h"
#include "fsw_plan.h"
#include "fsw_timing.h"
#include "quat_inline.h"
#include "track_internal.h"

#define GS_FSW_MISSED_MAX 100u
#define GS_FSW_DT_MAX GS_R(10.0)
/* Largest T [s] (gs_fsw_command). */
#define GS_FSW_TIME_MAX (GS_PHASE_MAX * GS_R(1000.0))

/* Every caller has checked x finite (gs_fsw_init, gs_fsw_command): the sign is what is left. */
static int nonneg_finite(gs_real_t x) { return (x >= GS_R(0.0)) ? 1 : 0; }

/* Every real of gs_fsw_cfg_t is checked finite by gs_fsw_init, as two runs of consecutive
 * reals (J .. h_wd, then k_i_qf .. w_lim_qf; the asserts below keep the runs in step with the
 * struct): one loop instead of an inlined test per field (flash of the flight images). */
#define GSF_CFG_REALS_A 25u
#define GSF_CFG_REALS_B 7u
_Static_assert(offsetof(gs_fsw_cfg_t, h_wd) + 3u * sizeof(gs_real_t) ==
               offsetof(gs_fsw_cfg_t, J) + GSF_CFG_REALS_A * sizeof(gs_real_t) &&
               offsetof(gs_fsw_cfg_t, max_missed) == offsetof(gs_fsw_cfg_t, h_wd) + 3u * sizeof(gs_real_t),
               "gs_fsw_cfg_t: J .. h_wd must be GSF_CFG_REALS_A consecutive reals");
_Static_assert(offsetof(gs_fsw_cfg_t, w_lim_qf) + sizeof(gs_real_t) ==
               offsetof(gs_fsw_cfg_t, k_i_qf) + GSF_CFG_REALS_B * sizeof(gs_real_t) &&
               offsetof(gs_fsw_cfg_t, w_lim_qf) + sizeof(gs_real_t) == offsetof(gs_fsw_cfg_t, ff_ref) &&
               offsetof(gs_fsw_cfg_t, ff_ref) + sizeof(int32_t) + sizeof(gs_real_t) > sizeof(gs_fsw_cfg_t),
               "gs_fsw_cfg_t: k_i_qf .. w_lim_qf must be the last GSF_CFG_REALS_B reals (then ff_ref)");

gs_status_t gs_fsw_init(gs_fsw_t *fsw, const gs_fsw_cfg_t *cfg)
{
    gs_track_cfg_t tc;
    gs_status_t st;
    uint32_t i, nz = 0u;
    if (fsw == 0 || cfg == 0) { return GS_ERR_NULL; }
    if (!gsq_reals_finite_at((const unsigned char *)cfg + offsetof(gs_fsw_cfg_t, J), GSF_CFG_REALS_A) ||
        !gsq_reals_finite_at((const unsigned char *)cfg + offsetof(gs_fsw_cfg_t, k_i_qf), GSF_CFG_REALS_B)) {
        return GS_ERR_NONFINITE;
    }
    for (i = 0u; i < 3u; ++i) {
        if (cfg->J_plan[i] < GS_R(0.0)) { return GS_ERR_INERTIA; }
        if (cfg->J_plan[i] > GS_R(0.0)) { ++nz; }
    }
    if (nz != 0u && nz != 3u) { return GS_ERR_INERTIA; }
    if (!(cfg->dt > GS_R(0.0)) || cfg->dt > GS_FSW_DT_MAX) { return GS_ERR_DT; }
    gs_copy(cfg->J, tc.J, 3u);
    tc.k_w = cfg->k_w_qf; tc.k_q = cfg->k_q_qf;
    tc.u_max = cfg->u_max; tc.du_max = cfg->du_max;
    tc.coast_off = cfg->coast_off; tc.coast_on = cfg->coast_on;
    tc.k_i = cfg->k_i_qf; tc.i_max = cfg->i_max; tc.i_zone = cfg->i_zone;
    st = gs_track_check_cfg(&tc);
    if (st != GS_OK) { return st; }
    tc.k_w = cfg->k_w_track; tc.k_q = cfg->k_q_track; tc.k_i = cfg->k_i_hold;
    st = gs_track_check_cfg(&tc);
    if (st != GS_OK) { return st; }
    tc.k_w = cfg->k_w_ref; tc.k_q = cfg->k_q_ref; tc.k_i = GS_R(0.0);   /* the TRACK phase's own gains (or 0, 0) */
    st = gs_track_check_cfg(&tc);
    if (st != GS_OK) { return st; }
    if (!(cfg->h_max > GS_R(0.0)) || !(cfg->w_max > GS_R(0.0)) || cfg->w_max > GS_RATE_MAX ||
        !nonneg_finite(cfg->tau) || !(cfg->spinup_frac > GS_R(0.0)) || cfg->spinup_frac > GS_R(1.0) ||
        !nonneg_finite(cfg->track_err_max) || !nonneg_finite(cfg->k_desat) || !nonneg_finite(cfg->dipole_max) ||
        !nonneg_finite(cfg->w_lim_qf) ||
        (cfg->k_desat > GS_R(0.0) && !(cfg->dipole_max > GS_R(0.0)))) {
        return GS_ERR_RANGE;
    }
    if (cfg->plan_budget > GS_FSW_PLAN_BUDGET_MAX) { return GS_ERR_RANGE; }
    if (cfg->max_missed > GS_FSW_MISSED_MAX) { return GS_ERR_CONFIG; }
#if !GS_FSW_QF_RATE_LIMIT
    /* built without the saturation-aware QF to a spin state (geoslew/config.h, fsw.h) */
    if (cfg->w_lim_qf > GS_R(0.0)) { return GS_ERR_CONFIG; }
#endif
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
    static const gs_real_t qid[4] = {GS_R(1.0), GS_R(0.0), GS_R(0.0), GS_R(0.0)};
    gs_status_t st;
    if (fsw == 0) { return GS_ERR_NULL; }
    if (fsw->magic != GS_FSW_MAGIC) { return GS_ERR_NOT_INIT; }
    st = gs_track_reset(&fsw->track, 0);
    if (st != GS_OK) { return st; }
    fsw->cmd_pending = 0;
    fsw->i_phase = -1;
    gsf_set_phase(fsw, (int32_t)GS_FSW_PHASE_IDLE);
    fsw->planning = 0;
    fsw->plan_begun = 0;
    fsw->plan_asym = 0;
    fsw->plan_cycles = 0u;
    fsw->t_ref = GS_R(0.0);
    fsw->T_a = GS_R(0.0);
    gs_copy(qid, fsw->q_goal, 4u);
    fsw->fallback = (int32_t)GS_FSW_FALLBACK_NONE;
    fsw->plan_status = (int32_t)GS_OK;
    fsw->st_sync = 0;
    fsw->st_ahead_ok = 0;
    fsw->t_switch = GS_R(0.0);
    fsw->t0_ms = 0u;
    fsw->t_prev_ms = 0u;
    fsw->have_prev = 0;
    gs_copy(qid, fsw->q_d, 4u);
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
    /* the optimal execution: of natural motion (§15), or of spin repointing with the axis target
     * ending in the spin (the sail family, §24) */
    if (cmd->execution != (int32_t)GS_FSW_EXEC_TAU &&
        (cmd->execution != (int32_t)GS_FSW_EXEC_OPTIMAL || (cmd->controller != (int32_t)GS_FSW_CTRL_NATURAL
#if GS_FSW_OPTIMAL
         && (cmd->controller != (int32_t)GS_FSW_CTRL_SPIN || cmd->target != (int32_t)GS_FSW_TARGET_AXIS ||
             cmd->end != (int32_t)GS_FSW_END_SPIN)
#endif
         ))) {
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
