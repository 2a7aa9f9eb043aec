/* Internal, unchecked spin-family kernels shared with the planner (not installed). */
#ifndef GEOSLEW_SPIN_INTERNAL_H
#define GEOSLEW_SPIN_INTERNAL_H

#include "geoslew/types.h"

/** F2 of eq 5.44 (docs/derivations.md §5) for principal J, spin rate v, zeta, alpha = v + psi, beta
 *  and horizon T, without validation (gs_spin_f2 is the checked form). */
gs_real_t gsp_f2(const gs_real_t J[3], gs_real_t v, gs_real_t z, gs_real_t a, gs_real_t beta, gs_real_t T);

#endif /* GEOSLEW_SPIN_INTERNAL_H */
