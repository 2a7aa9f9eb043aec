/**
 * @file types.h
 * @brief geoslew scalar type, status codes and shared limits.
 *
 * Build with GS_REAL_DOUBLE defined for the double-precision variant used in error
 * studies; the flight build is float32.
 */
#ifndef GEOSLEW_TYPES_H
#define GEOSLEW_TYPES_H

#include <stdint.h>

#ifdef GS_REAL_DOUBLE
typedef double gs_real_t;
#define GS_R(x) (x)
/** Largest phase [rad] a reference may reach before float resolution is lost. */
#define GS_PHASE_MAX (1.0e6)
#else
typedef float gs_real_t;
#define GS_R(x) (x##f)
/** Largest phase [rad] a reference may reach: ulp(1024 rad) = 1.2e-4 rad in float32. */
#define GS_PHASE_MAX (1024.0f)
#endif

/** Accepted |‖q‖ - 1| for quaternion inputs; inside it inputs are re-normalised. */
#define GS_QUAT_NORM_TOL GS_R(1.0e-3)
/** Largest accepted body rate component [rad/s]. */
#define GS_RATE_MAX GS_R(10.0)
/** Largest |branch| accepted by gs_quat_log. */
#define GS_LOG_BRANCH_MAX 64

/** Status of every fallible geoslew function: 0 is success, negatives are errors, positive
 *  (GS_PENDING) is resumable work still in progress. */
typedef enum {
    GS_PENDING = 1,                /**< resumable work not finished: call resume again (not an error) */
    GS_OK = 0,
    GS_ERR_NULL = -1,              /**< a required pointer argument is NULL */
    GS_ERR_NONFINITE = -2,         /**< an input is NaN or +-Inf, or a result overflowed */
    GS_ERR_NOT_UNIT = -3,          /**< quaternion norm differs from 1 beyond GS_QUAT_NORM_TOL */
    GS_ERR_ZERO_NORM = -4,         /**< zero-norm vector or quaternion where a direction is needed */
    GS_ERR_INERTIA = -5,           /**< inertia non-positive or violating the triangle inequality */
    GS_ERR_TIME = -6,              /**< time negative, too large (phase beyond GS_PHASE_MAX) or span empty */
    GS_ERR_RANGE = -7,             /**< an argument is outside its documented range */
    GS_ERR_NOT_INIT = -8,          /**< instance used before a successful init */
    GS_ERR_NO_FEASIBLE_PLAN = -9,  /**< no exact plan inside the rate bound and attitude constraint */
    GS_ERR_NO_CONVERGENCE = -10,   /**< an iteration hit its cap without meeting its tolerance */
    GS_ERR_RATE_LIMIT = -11,       /**< rate bound too small for any solution */
    GS_ERR_CONFIG = -12,           /**< inconsistent configuration or unsupported option combination */
    GS_ERR_SENSOR = -13,           /**< sensor input rejected (non-finite, non-unit, stale) */
    GS_ERR_DT = -14,               /**< control period non-positive, too large or inconsistent */
    GS_ERR_WORK_CAP = -15          /**< the documented work cap was reached before the work was done */
} gs_status_t;

/** Short constant description of a status; never NULL. */
const char *gs_status_str(gs_status_t status);

#endif /* GEOSLEW_TYPES_H */
