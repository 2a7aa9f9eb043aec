/* Internal: the flight module's plan adapters (csrc/fsw_plan.c; not installed). They turn
 * the latched command into planner requests, and a finished plan into the reference the
 * flight module flies, with its feasibility and miss checks (include/geoslew/fsw.h). */
#ifndef GEOSLEW_FSW_PLAN_H
#define GEOSLEW_FSW_PLAN_H

#include "geoslew/fsw.h"

/** Start planning fsw->cmd (natural, spin or pure-spin controller) from the command-time
 *  state q_c (unit) and w_c [rad/s, body] relative to the plan frame. Sets fsw->hold (the
 *  command-time motion q_c (x) exp(t w_c)), fsw->t_ref, fsw->T_a and fsw->q_goal; then
 *  begins the planner on the state the hold reaches at t_ref (natural, spin: *ready = 0),
 *  or for the pure-spin benchmark builds fsw->ref at once (t_ref = 0, *ready = 1, *fb the
 *  feasibility verdict: GS_FSW_FALLBACK_NONE or GS_FSW_FALLBACK_LIMITS).
 *  @return GS_OK, GS_ERR_TIME (no time left for the reference: T - tau - t_ref <= 0), or
 *          the planner's begin status / the set-up status (all mean: plan failed). */
gs_status_t gsf_plan_begin(gs_fsw_t *fsw, const gs_real_t q_c[4], const gs_real_t w_c[3], int32_t *ready,
                           int32_t *fb);

/** After gs_planner_resume returned GS_OK: fetch the result, build fsw->ref (start q_i =
 *  the hold state at t_ref), re-evaluate it at T_a and check its miss against
 *  GS_FSW_PLAN_MISS_TOL (and the planner's angle_error), then the actuator limits.
 *  For an axis target fsw->q_goal becomes the reference's attitude at T_a.
 *  @param fb  out: GS_FSW_FALLBACK_NONE (fly it), _PLAN_MISS or _LIMITS
 *  @return GS_OK, or the status of the result / reference set-up (plan failed). */
gs_status_t gsf_plan_finish(gs_fsw_t *fsw, int32_t *fb);

#endif /* GEOSLEW_FSW_PLAN_H */
