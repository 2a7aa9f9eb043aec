#include "geoslew/types.h"

const char *gs_status_str(gs_status_t status)
{
    switch (status) {
    case GS_PENDING: return "work pending: resume again";
    case GS_OK: return "ok";
    case GS_ERR_NULL: return "required pointer argument is NULL";
    case GS_ERR_NONFINITE: return "input is NaN or infinite, or result overflowed";
    case GS_ERR_NOT_UNIT: return "quaternion norm differs from 1 beyond tolerance";
    case GS_ERR_ZERO_NORM: return "zero-norm vector or quaternion";
    case GS_ERR_INERTIA: return "inertia non-positive or non-physical";
    case GS_ERR_TIME: return "time negative, too large or span empty";
    case GS_ERR_RANGE: return "argument outside its documented range";
    case GS_ERR_NOT_INIT: return "instance not initialised";
    case GS_ERR_NO_FEASIBLE_PLAN: return "no feasible plan within the rate bound and constraints";
    case GS_ERR_NO_CONVERGENCE: return "iteration cap reached without convergence";
    case GS_ERR_RATE_LIMIT: return "rate bound too small for any solution";
    case GS_ERR_CONFIG: return "inconsistent or unsupported configuration";
    case GS_ERR_SENSOR: return "sensor input rejected";
    case GS_ERR_DT: return "control period invalid";
    case GS_ERR_WORK_CAP: return "work cap reached before the work was done";
    default: return "unknown status";
    }
}
