/* Internal: the flight module's plan adapters (csrc/fsw_plan.c; not installed). They turn
 * the latched command into planner requests, and a finished plan into the reference the
 * flight module flies, with its feasibility and miss checks (include/geoslew/fsw.h). */
#ifndef GEOSLEW_FSW_PLAN_H
#define GEOSLEW_FSW_PLAN_H

#include "geoslew/fsw.h"

/* The planning of one manoeuvre runs over several steps, each doing one of these (plus
 * the control part), so that no step pays for two: setup (the step that latches the
 * command), start, gs_planner_resume as often as needed (not for the pure spin), reference,
 * check. */

/** Set up the command fsw->cmd (natural, spin, pure-spin or eigen-axis controller; the
 *  eigen-axis arrival is T - t_ref, without tau; fsw->plan_asym for a natural command whose
 *  planning inertia is not axisymmetric about body x) from the
 *  command-time state q_c (unit) and w_c [rad/s, body] relative to the plan frame: sets
 *  fsw->hold (the command-time motion q_c (x) exp(t w_c)), fsw->t_ref (cmd plan_reserve),
 *  fsw->T_a; fsw->q_goal follows from gsf_plan_goal (START sub-step, or a fall-back
 *  before it; on an error here the caller latches it).
 *  @return GS_OK, GS_ERR_TIME (no time left for the reference: T - tau - t_ref <= 0, or a
 *          hold whose phase would pass GS_PHASE_MAX before t_ref), or the set-up status. */
gs_status_t gsf_plan_setup(gs_fsw_t *fsw, const gs_real_t q_c[4], const gs_real_t w_c[3]);

/** Latch fsw->q_goal from the command and the hold set up by gsf_plan_setup: q_f, or for an
 *  axis target q_c (fsw->hold.q_i) turned the shortest way onto the axis. Kept out of the
 *  command step (Cortex-M3 step budget): called by gsf_plan_start, and by the flight module
 *  when it falls back before the START sub-step ran. */
void gsf_plan_goal(gs_fsw_t *fsw);

/** Latch the goal (gsf_plan_goal), evaluate the hold's state at t_ref into fsw->q_start (the start of the reference); for
 *  the pure spin also its constant rate (fsw->ref.a, the set-up follows in gsf_plan_reference).
 *  @return GS_OK, or the evaluation's / the logarithm's status (plan failed). */
gs_status_t gsf_plan_start(gs_fsw_t *fsw);

/** For the natural and spin controllers, begin the planner on fsw->q_start (request arrival
 *  T_a; the asymmetric planner when fsw->plan_asym): a sub-step of its own after
 *  gsf_plan_start (the begin's validation and set-up cost
 *  about a control step on Cortex-M3).
 *  @return GS_OK, or the planner's begin status (plan failed). */
gs_status_t gsf_plan_begin(gs_fsw_t *fsw);

/** Spend cfg.plan_budget work units on the plan begun by gsf_plan_start: the asymmetric
 *  planner (fsw->plan_asym) or the embedded gs_planner_t (begun by gsf_plan_begin).
 *  @return as gs_planner_resume / gs_asym_planner_resume (GS_PENDING while unfinished). */
gs_status_t gsf_plan_resume(gs_fsw_t *fsw);

/** Progress of the current plan in the terms of gs_plan_progress_t (the asymmetric
 *  planner's stages mapped onto gs_plan_stage_t: seeds SCAN, continuation REFINE, CHECK, DONE).
 *  @return GS_OK, or GS_ERR_NOT_INIT for a planner never begun (*out untouched). */
gs_status_t gsf_plan_progress(const gs_fsw_t *fsw, gs_plan_progress_t *out);

/** Nonzero when the planning inertia of cfg (J_plan, or J when J_plan is all zero) is
 *  axisymmetric about body x within GS_FSW_AXI_TOL (the natural controller's axisymmetric
 *  family; otherwise the asymmetric family, GS_FSW_ASYM). */
int gsf_plan_axisym(const gs_fsw_cfg_t *cfg);

#if GS_FSW_ASYM
/** Direct sample of the asymmetric reference fsw->aref at motion time t [s] (TRACK phase
 *  when fsw->plan_asym; no stepper: every sample is the closed form of asym.h).
 *  @return as gs_asym_eval (q, w untouched on error). */
gs_status_t gsf_plan_sample(const gs_fsw_t *fsw, gs_real_t t, gs_real_t q[4], gs_real_t w[3]);
#endif

/** Build fsw->ref from fsw->q_start: the pure-spin benchmark's closed form (Lemma 7), the
 *  eigen-axis profile (fsw->eigen, eigen.h; momentum against h_max), or,
 *  after gs_planner_resume returned GS_OK, the planner's result; the actuator-limit verdict
 *  is kept for gsf_plan_check. The asymmetric family's reference (fsw->aref) is set up a
 *  stage per call (asym_internal.h gsa_init_next; all at once when t_ref = 0).
 *  @return GS_OK, GS_PENDING (asymmetric reference: more set-up stages next call), or the
 *  status of the result / reference set-up (plan failed). */
gs_status_t gsf_plan_reference(gs_fsw_t *fsw);

/** Re-evaluate fsw->ref (the eigen-axis controller: fsw->eigen) directly at T_a and check its miss (and the planner's angle_error)
 *  against GS_FSW_PLAN_MISS_TOL, then the limits. For an axis target fsw->q_goal becomes
 *  the reference's attitude at T_a.
 *  The asymmetric family's reference is sampled at T_a a piece a call (asym_internal.h
 *  gsa_eval_begin / gsa_eval_next; docs/derivations.md §16): GS_PENDING until the last
 *  (all at once when planning in the command step, t_ref = 0).
 *  @param fb  out: GS_FSW_FALLBACK_NONE (fly it), _PLAN_MISS or _LIMITS
 *  @return GS_OK, GS_PENDING (more pieces next call), or the evaluation's status (plan failed). */
gs_status_t gsf_plan_check(gs_fsw_t *fsw, int32_t *fb);

#endif /* GEOSLEW_FSW_PLAN_H */
