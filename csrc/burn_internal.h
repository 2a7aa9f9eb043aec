/* Internal entry of the burn warp for the flight module (not installed). */
#ifndef GEOSLEW_BURN_INTERNAL_H
#define GEOSLEW_BURN_INTERNAL_H

#include "geoslew/burn.h"

/** gs_burn_warp without the validation, for a burn gs_burn_plan returned for this T
 *  (0 <= t_r <= t_b / 2, 2 t_b < T, all finite) and a finite t: csrc/fsw_optimal.c. */
void gsb_warp_trusted(const gs_burn_t *b, gs_real_t T, gs_real_t t, gs_real_t *r, gs_real_t *g, gs_real_t *sigma);

#endif /* GEOSLEW_BURN_INTERNAL_H */
