/* Internal inertia checks shared by the reference, spin and planner modules (not installed). */
#ifndef GEOSLEW_INERTIA_H
#define GEOSLEW_INERTIA_H

#include "geoslew/gsmath.h"

/** Principal inertias J [kg m^2]: GS_ERR_NONFINITE, or GS_ERR_INERTIA unless all are
 *  positive and satisfy the triangle inequality (as every rigid body does). */
static inline gs_status_t gsi_check_principal(const gs_real_t J[3])
{
    if (!gs_all_finite(J, 3u)) { return GS_ERR_NONFINITE; }
    if (!(J[0] > GS_R(0.0)) || !(J[1] > GS_R(0.0)) || !(J[2] > GS_R(0.0)) ||
        J[0] > J[1] + J[2] || J[1] > J[0] + J[2] || J[2] > J[0] + J[1]) {
        return GS_ERR_INERTIA;
    }
    return GS_OK;
}

/** Axisymmetric diag(J1, Js, Js): GS_ERR_NONFINITE, or GS_ERR_INERTIA unless both are
 *  positive and J1 <= 2 Js. */
static inline gs_status_t gsi_check_axisym(gs_real_t J1, gs_real_t Js)
{
    if (!gs_isfinite(J1) || !gs_isfinite(Js)) { return GS_ERR_NONFINITE; }
    if (!(J1 > GS_R(0.0)) || !(Js > GS_R(0.0)) || J1 > GS_R(2.0) * Js) { return GS_ERR_INERTIA; }
    return GS_OK;
}

#endif /* GEOSLEW_INERTIA_H */
