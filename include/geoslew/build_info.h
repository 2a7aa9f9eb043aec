/**
 * @file build_info.h
 * @brief The library's own report of how it was built: version, real type, kernel choice
 *        and the size of every public struct, so that a program can check at start-up
 *        that it was compiled against matching headers (geoslew/config.h).
 *
 * A mismatch (a header from another build of geoslew, a consumer compiled with different
 * flags) changes struct sizes silently; compare sizeof on the consumer's side with
 * gs_sizeof() and refuse to run on a difference:
 *
 *   uint32_t n = 0u;
 *   if (gs_sizeof(GS_SIZEOF_FSW, &n) != GS_OK || n != (uint32_t)sizeof(gs_fsw_t)) { ... }
 */
#ifndef GEOSLEW_BUILD_INFO_H
#define GEOSLEW_BUILD_INFO_H

#include "geoslew/config.h"
#include "geoslew/types.h"

/** How the library was built. */
typedef struct {
    int32_t version_major;   /**< GS_VERSION_MAJOR of the library */
    int32_t version_minor;   /**< GS_VERSION_MINOR */
    int32_t version_patch;   /**< GS_VERSION_PATCH */
    int32_t real_double;     /**< 1 when gs_real_t is double (GS_REAL_DOUBLE), 0 for float32 */
    int32_t fixed_kernels;   /**< 1 when built with the integer kernels (GS_FIXED_KERNELS) */
    uint32_t sizeof_real;    /**< sizeof(gs_real_t) [bytes] */
    uint32_t sizeof_count;   /**< number of struct ids gs_sizeof() knows: 1..sizeof_count */
} gs_build_info_t;

/* Struct ids for gs_sizeof(). Append new ones at the end (ids never change meaning). */
#define GS_SIZEOF_CONING 1            /**< gs_coning_t */
#define GS_SIZEOF_CONING_STEPPER 2    /**< gs_coning_stepper_t */
#define GS_SIZEOF_NATURAL_CFG 3       /**< gs_natural_cfg_t */
#define GS_SIZEOF_NATURAL 4           /**< gs_natural_t */
#define GS_SIZEOF_SPIN_CFG 5          /**< gs_spin_cfg_t */
#define GS_SIZEOF_SPIN 6              /**< gs_spin_t */
#define GS_SIZEOF_CONE 7              /**< gs_cone_t */
#define GS_SIZEOF_PLAN_NATURAL_REQ 8  /**< gs_plan_natural_req_t */
#define GS_SIZEOF_PLAN_NATURAL_OUT 9  /**< gs_plan_natural_out_t */
#define GS_SIZEOF_PLAN_SPIN_REQ 10    /**< gs_plan_spin_req_t */
#define GS_SIZEOF_PLAN_SPIN_OUT 11    /**< gs_plan_spin_out_t */
#define GS_SIZEOF_TRACK_CFG 12        /**< gs_track_cfg_t */
#define GS_SIZEOF_TRACK 13            /**< gs_track_t */
#define GS_SIZEOF_TRACK_OUT 14        /**< gs_track_out_t */
#define GS_SIZEOF_FSW_CFG 15          /**< gs_fsw_cfg_t */
#define GS_SIZEOF_FSW_CMD 16          /**< gs_fsw_cmd_t */
#define GS_SIZEOF_FSW_IN 17           /**< gs_fsw_in_t */
#define GS_SIZEOF_FSW_OUT 18          /**< gs_fsw_out_t */
#define GS_SIZEOF_FSW 19              /**< gs_fsw_t */
#define GS_SIZEOF_BUILD_INFO 20       /**< gs_build_info_t */
#define GS_SIZEOF_ELL_JACOBI 21       /**< gs_ell_jacobi_t */
#define GS_SIZEOF_ASYM_CFG 22         /**< gs_asym_cfg_t */
#define GS_SIZEOF_ASYM 23             /**< gs_asym_t */
#define GS_SIZEOF_ASYM_PLAN_PROGRESS 24 /**< gs_asym_plan_progress_t */
#define GS_SIZEOF_PLAN_ASYM_REQ 25    /**< gs_plan_asym_req_t */
#define GS_SIZEOF_PLAN_ASYM_OUT 26    /**< gs_plan_asym_out_t */
#define GS_SIZEOF_ASYM_PLANNER 27     /**< gs_asym_planner_t */
#define GS_SIZEOF_SE2_SOL 28          /**< gs_se2_sol_t */
#define GS_SIZEOF_SE2_MOTION 29       /**< gs_se2_motion_t */
#define GS_SIZEOF_SE2_STATE 30        /**< gs_se2_state_t */
#define GS_SIZEOF_SE2_CIRCLE 31       /**< gs_se2_circle_t */
#define GS_SIZEOF_SE2_PLAN_REQ 32     /**< gs_se2_plan_req_t */
#define GS_SIZEOF_SE2_PLAN_OUT 33     /**< gs_se2_plan_out_t */
#define GS_SIZEOF_SE2_PROGRESS 34     /**< gs_se2_progress_t */
#define GS_SIZEOF_SE2_SEARCH 35       /**< gs_se2_search_t */
#define GS_SIZEOF_SE2_PLANNER 36      /**< gs_se2_planner_t */
#define GS_SIZEOF_PLAN_PROGRESS 37    /**< gs_plan_progress_t */
#define GS_SIZEOF_PLAN_PROBLEM 38     /**< gs_plan_problem_t */
#define GS_SIZEOF_PLAN_BRACKET 39     /**< gs_plan_bracket_t */
#define GS_SIZEOF_PLAN_JOB 40         /**< gs_plan_job_t */
#define GS_SIZEOF_PLAN_DRIVER 41      /**< gs_plan_driver_t */
#define GS_SIZEOF_PLANNER 42          /**< gs_planner_t */
#define GS_SIZEOF_EIGEN_REQ 43        /**< gs_eigen_req_t */
#define GS_SIZEOF_EIGEN 44            /**< gs_eigen_t */
#define GS_SIZEOF_BURN 45             /**< gs_burn_t */
#define GS_SIZEOF_ELL_RJ_RUN 46       /**< gs_ell_rj_run_t */
#define GS_SIZEOF_ASYM_RUN 47         /**< gs_asym_run_t */
/** Number of struct ids (the largest id). */
#define GS_SIZEOF_COUNT 47

/**
 * @brief Report how the library was built (constant for a given library binary).
 * @param[out] info version, real type, kernel choice, sizeof(gs_real_t) and the number of
 *                  struct ids; written only on GS_OK.
 * @return GS_OK, or GS_ERR_NULL when info is NULL.
 */
gs_status_t gs_build_info(gs_build_info_t *info);

/**
 * @brief sizeof a public struct as the library was compiled.
 * @param[in]  type_id one of the GS_SIZEOF_* ids (1..GS_SIZEOF_COUNT).
 * @param[out] bytes   the size [bytes]; written only on GS_OK.
 * @return GS_OK; GS_ERR_NULL when bytes is NULL; GS_ERR_RANGE for an unknown type_id.
 */
gs_status_t gs_sizeof(int32_t type_id, uint32_t *bytes);

#endif /* GEOSLEW_BUILD_INFO_H */
