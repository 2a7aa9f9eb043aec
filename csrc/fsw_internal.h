/* Internal: what the flight module's two translation units share (csrc/fsw.c, the control
 * step; csrc/fsw_cmd.c, init / reset / command; not installed). */
#ifndef GEOSLEW_FSW_INTERNAL_H
#define GEOSLEW_FSW_INTERNAL_H

#include "geoslew/fsw.h"
#include "geoslew/track.h"

/** gs_fsw_t.magic of an initialised instance. */
#define GS_FSW_MAGIC 0x5F3D2C11u

/** The one place the phase changes: the gains follow the phase (QF: k_*_qf; IDLE: none;
 *  PLAN, TRACK, HOLD, SPIN: k_*_track), so the step never rewrites them in between; the
 *  integrator restarts from zero on a change of phase (track.h).
 *  @param fsw   initialised instance
 *  @param phase the new phase, a GS_FSW_PHASE_* value */
static inline void gsf_set_phase(gs_fsw_t *fsw, int32_t phase)
{
    const gs_fsw_cfg_t *cfg = &fsw->cfg;
    fsw->phase = phase;
    if (phase == (int32_t)GS_FSW_PHASE_QF) {
        fsw->track.cfg.k_w = cfg->k_w_qf; fsw->track.cfg.k_q = cfg->k_q_qf;
    } else if (phase == (int32_t)GS_FSW_PHASE_IDLE) {
        fsw->track.cfg.k_w = GS_R(0.0); fsw->track.cfg.k_q = GS_R(0.0);
    } else if (phase == (int32_t)GS_FSW_PHASE_TRACK && cfg->k_w_ref > GS_R(0.0)) {
        /* the planned reference's own gains (docs/derivations.md §19) */
        fsw->track.cfg.k_w = cfg->k_w_ref; fsw->track.cfg.k_q = cfg->k_q_ref;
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

/* fsw->planning: the planning sub-step the next PLAN step does (one a step, fsw_plan.h). */
#define GS_FSW_PLANNING_START 1
#define GS_FSW_PLANNING_RESUME 2
#define GS_FSW_PLANNING_REFERENCE 3
#define GS_FSW_PLANNING_CHECK 4
#define GS_FSW_PLANNING_BEGIN 5
#define GS_FSW_PLANNING_BURN 6      /* optimal execution: the burns and the motion's rate scale (fsw_optimal.h) */
#define GS_FSW_PLANNING_RESCALE 7   /* optimal execution: the rescaled motion set up */
#define GS_FSW_PLANNING_STEPPER 8   /* the tracking stepper set up ahead of the PLAN -> TRACK step (fsw.c) */
/** Fall back to quaternion feedback towards the goal, with the reason (fsw->fallback): the
 *  planning stops and the phase becomes GS_FSW_PHASE_QF.
 *  @param fsw    initialised instance
 *  @param reason a GS_FSW_FALLBACK_* value */
void gsf_fall_back(gs_fsw_t *fsw, int32_t reason);

/** Latch the manoeuvre at the first good step after gs_fsw_command (fsw_plan.c): the clock
 *  starts; quaternion feedback and the spin target start their phase, the planned
 *  controllers validate and set up their plan (no planning work) and enter the PLAN phase,
 *  or fall back on a set-up error.
 *  @param fsw initialised instance with a pending command
 *  @param q_c measured attitude in the plan frame [unit]
 *  @param w_c measured rate in the plan frame [rad/s, body] */
void gsf_start_manoeuvre(gs_fsw_t *fsw, const gs_real_t q_c[4], const gs_real_t w_c[3]);

/** The planning part of a PLAN step, one sub-step a step (fsw->planning; fsw_plan.c).
 *  @param fsw initialised instance in the PLAN phase */
void gsf_plan_work(gs_fsw_t *fsw);

/** plan_reserve = 0: every planning sub-step now, in the command step (fsw_plan.c); bounded
 *  by the seven sub-steps.
 *  @param fsw initialised instance in the PLAN phase */
void gsf_plan_in_command_step(gs_fsw_t *fsw);

#endif
