/* Internal: the optimal execution of natural motion in the flight module (csrc/fsw_optimal.c;
 * not installed; include/geoslew/fsw.h GS_FSW_EXEC_OPTIMAL, docs/derivations.md §15). The
 * burn design itself is the public module include/geoslew/burn.h. */
#ifndef GEOSLEW_FSW_OPTIMAL_H
#define GEOSLEW_FSW_OPTIMAL_H

#include "geoslew/fsw.h"

/** Nonzero when the latched command flies the optimal execution. */
int gsf_opt_active(const gs_fsw_t *fsw);

/** The planning sub-step after the plan for arrival T_a became fsw->ref (fsw.c
 *  GS_FSW_PLANNING_BURN). The sail family (GS_FSW_CTRL_SPIN, docs/derivations.md §24): one burn
 *  design of its fixed-point iteration a call, GS_PENDING until the last, then GS_OK with the
 *  rescaled motion and burns, or GS_OK with t_b = 0 (the tau execution). Natural motion: design the burns
 *  (gs_burn_plan with cfg.u_max, cfg.du_max times GS_FSW_BURN_FRAC), rescale fsw->ref to
 *  the arrival T_c = T_a - t_b (the same end attitude: its rates a, b times T_a / T_c, set
 *  up by gsf_opt_rescale in the next sub-step), set fsw->T_a = T_c (so the plan check
 *  re-evaluates the motion flown at its arrival) and fsw->t_switch = T.
 *  @param ok  in/out: cleared when the rescaled motion exceeds h_max or GS_RATE_MAX
 *  @return GS_OK, or the status of gs_burn_plan / gs_coning_setup (plan failed). */
gs_status_t gsf_opt_setup(gs_fsw_t *fsw, int32_t *ok);

/** The planning sub-step after gsf_opt_setup (fsw.c GS_FSW_PLANNING_RESCALE): set up the
 *  rescaled fsw->ref (gs_coning_setup), a sub-step of its own so that no step pays for both.
 *  @return GS_OK, or the set-up status (plan failed). */
gs_status_t gsf_opt_rescale(gs_fsw_t *fsw);

/** The optimal-execution reference at motion time t_m = t_man - t_ref [s]: q_d, w_d of the
 *  warped natural motion and the feed-forward torque u_ff [N m, body] averaged over the
 *  cycle [t_m, t_m + dt]; *coast nonzero on natural motion's coast (no burn in the cycle: u_ff = 0;
 *  the sail family's coast feeds its reference torque forward and does not coast).
 *  Uses the stepper on the coast (re-anchored when it starts), direct evaluations in burns.
 *  @return GS_OK, or the warp's / motion's status. */
gs_status_t gsf_opt_reference(gs_fsw_t *fsw, gs_real_t t_m, gs_real_t q_d[4], gs_real_t w_d[3],
                              gs_real_t u_ff[3], int32_t *coast);

#if GS_FSW_OPTIMAL
/** Most burn designs (planning sub-steps GS_FSW_PLANNING_BURN) the sail family's set-up iterates
 *  for its fixed point, one a step (gs_burn_plan's cap is GS_BURN_PLAN_ITER_MAX = 40 in one call:
 *  above the Cortex-M3 step budget; the sails' contraction factor t_b / (T_a - t_b) is below
 *  0.05: 1e-5 in at most 5). */
#define GS_FSW_SPIN_BURN_ITER 12u
/** Planning sub-steps the optimal execution may add (fsw_plan.c gsf_plan_in_command_step's bound):
 *  GS_FSW_SPIN_BURN_ITER designs and the final one. */
#define GS_FSW_OPT_EXTRA_SUBSTEPS (GS_FSW_SPIN_BURN_ITER + 1u)

/** Nonzero when the latched command flies the sail family's optimal execution (GS_FSW_CTRL_SPIN
 *  with GS_FSW_EXEC_OPTIMAL, docs/derivations.md §24) and gsf_opt_setup designed its burns
 *  (t_b > 0; otherwise the tau execution is flown). */
int gsf_opt_spin(const gs_fsw_t *fsw);

/** The sail family's TRACK feed-forward after the free phase (docs/derivations.md §24): u_ff,
 *  in: J dw_d/dt of gsf_opt_reference, turned by free_phase_ref (fsw.c) with the set-point;
 *  out: plus gsf_frame_feedforward(w_d, w_off, b = 0), the Euler and frame terms.
 *  @param cfg    the configuration (inertia J)
 *  @param w_d    the set-point's rate relative to the plan frame [rad/s, body]
 *  @param w_off  the plan frame's rate [rad/s, body] (zero inertially)
 *  @param u_ff   in/out [N m, body] */
void gsf_opt_spin_ff(const gs_fsw_cfg_t *cfg, const gs_real_t w_d[3], const gs_real_t w_off[3], gs_real_t u_ff[3]);
#else
/** Without GS_FSW_OPTIMAL no sub-steps are added. */
#define GS_FSW_OPT_EXTRA_SUBSTEPS 0u
/** Without GS_FSW_OPTIMAL no command flies the optimal execution. */
static inline int gsf_opt_spin(const gs_fsw_t *fsw) { (void)fsw; return 0; }
#endif

#endif /* GEOSLEW_FSW_OPTIMAL_H */
