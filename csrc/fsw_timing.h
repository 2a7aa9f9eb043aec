/* Internal: the flight module's step timing (csrc/fsw_timing.c; not installed). */
#ifndef GEOSLEW_FSW_TIMING_H
#define GEOSLEW_FSW_TIMING_H

#include "geoslew/fsw.h"

/** The contiguous range [*lo, *hi] of gaps [ms] that the timing rule takes as one nominal
 *  control period of cfg->dt (lo > hi when there is none); bounded search, at most
 *  2 dt / 1000 + 8 candidates. cfg must have passed gs_fsw_init's checks. */
void gsf_timing_nominal_range(const gs_fsw_cfg_t *cfg, uint32_t *lo, uint32_t *hi);

/** The timing part of gs_fsw_step for stamp t_ms (fsw.h "Timing"): the first step after
 *  init/reset is accepted as one nominal period; afterwards the gap d = t_ms - t_prev_ms
 *  must satisfy 0.5 dt <= d/1000 <= (max_missed + 1.5) dt. Updates the clock (t_prev_ms,
 *  have_prev), the missed-cycle count and, on a resync, st_sync.
 *  @param fsw  initialised instance
 *  @param t_ms time stamp [ms]
 *  @param dt   out: the gap [s] (cfg dt for the first step), written on GS_OK
 *  @return GS_OK, or GS_ERR_DT (repeated, early, backwards or too long a gap; a too-long
 *          gap re-synchronises the clock). */
gs_status_t gsf_timing_step(gs_fsw_t *fsw, uint32_t t_ms, gs_real_t *dt);

#endif /* GEOSLEW_FSW_TIMING_H */
