/* Internal entry of the asymmetric-body module for the planner (not installed). */
#ifndef GEOSLEW_ASYM_INTERNAL_H
#define GEOSLEW_ASYM_INTERNAL_H

#include "geoslew/asym.h"

/** gs_asym_init with the Fourier set-up of the precession integral optional: fourier = 0
 *  keeps every sample on the Carlson RJ path (same results to rounding), which is the
 *  cheaper choice for a motion sampled only a few times (the planner's forward model).
 *  Validates the request in full first (no write to *a on any of its refusals), then sets
 *  up in *a itself through gsa_init_inplace (no gs_asym_t copy on the stack). */
gs_status_t gsa_init_opt(gs_asym_t *a, const gs_asym_cfg_t *cfg, int32_t fourier);

/** gsa_init_opt writing *a in place (no gs_asym_t copy on the stack, for the planner's and
 *  the flight module's own instances): on error *a is left not initialised (gs_asym_eval
 *  then returns GS_ERR_NOT_INIT or is not to be called) instead of untouched. cfg may lie
 *  inside *a (it is copied first). */
gs_status_t gsa_init_inplace(gs_asym_t *a, const gs_asym_cfg_t *cfg, int32_t fourier);

/* Staged set-up (the same result as gsa_init_inplace, a bounded piece of it per call, for
 * the resumable planner and the flight module): gsa_init_begin validates and does the
 * first stage; gsa_init_next one more stage each call. Both return GS_PENDING while stages
 * remain, GS_OK when *a is set up, or an error (then *a is left not initialised). At most
 * GSA_INIT_STAGES_MAX calls of gsa_init_next. */
#define GSA_INIT_STAGES_MAX ((12u + (2u * (uint32_t)GS_ASYM_FOURIER_N) + (uint32_t)GS_ASYM_HERM_N) * \
                             (2u + GSA_RJ_CALLS_MAX))

/** Carlson RJ duplication steps a call of the staged set-up and sample (docs/derivations.md
 *  §16): an RJ of a stage takes at most GSA_RJ_CALLS_MAX calls. */
#define GSA_RJ_CHUNK 2
#define GSA_RJ_CALLS_MAX (((uint32_t)GS_ELL_DUP_MAX / (uint32_t)GSA_RJ_CHUNK) + 1u)
gs_status_t gsa_init_begin(gs_asym_t *a, const gs_asym_cfg_t *cfg, int32_t fourier);
gs_status_t gsa_init_next(gs_asym_t *a);

/* Staged sample of a set-up motion, the same result as gs_asym_eval bit for bit: begin
 * validates t (gs_asym_eval's statuses) and does the phase (and P from a table); next does
 * GSA_RJ_CHUNK duplication steps of P's RJ a call, then the attitude. GS_PENDING until next
 * returns GS_OK with q, w (either may be 0). At most GSA_RJ_CALLS_MAX + 2 calls of next
 * (the RJ, then the attitude in two halves).
 * e may lie inside *a (a->ev). */
gs_status_t gsa_eval_begin(const gs_asym_t *a, gs_asym_run_t *e, gs_real_t t);
gs_status_t gsa_eval_next(const gs_asym_t *a, gs_asym_run_t *e, gs_real_t q[4], gs_real_t w[3]);

#endif /* GEOSLEW_ASYM_INTERNAL_H */
