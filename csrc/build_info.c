/* The library's own report of how it was built (build_info.h). */
#include "geoslew/build_info.h"

#include "geoslew/asym.h"
#include "geoslew/burn.h"
#include "geoslew/coning.h"
#include "geoslew/eigen.h"
#include "geoslew/fsw.h"
#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/plan_asym.h"
#include "geoslew/se2.h"
#include "geoslew/spin.h"
#include "geoslew/track.h"

gs_status_t gs_build_info(gs_build_info_t *info)
{
    if (info == NULL) {
        return GS_ERR_NULL;
    }
    info->version_major = GS_VERSION_MAJOR;
    info->version_minor = GS_VERSION_MINOR;
    info->version_patch = GS_VERSION_PATCH;
    info->real_double = GS_CONFIG_REAL_DOUBLE;
    info->fixed_kernels = GS_CONFIG_FIXED_KERNELS;
    info->sizeof_real = (uint32_t)sizeof(gs_real_t);
    info->sizeof_count = (uint32_t)GS_SIZEOF_COUNT;
    return GS_OK;
}

gs_status_t gs_sizeof(int32_t type_id, uint32_t *bytes)
{
    /* Indexed by id - 1: the table's order is the ids' order (build_info.h). */
    static const uint32_t sizes[GS_SIZEOF_COUNT] = {
        (uint32_t)sizeof(gs_coning_t),
        (uint32_t)sizeof(gs_coning_stepper_t),
        (uint32_t)sizeof(gs_natural_cfg_t),
        (uint32_t)sizeof(gs_natural_t),
        (uint32_t)sizeof(gs_spin_cfg_t),
        (uint32_t)sizeof(gs_spin_t),
        (uint32_t)sizeof(gs_cone_t),
        (uint32_t)sizeof(gs_plan_natural_req_t),
        (uint32_t)sizeof(gs_plan_natural_out_t),
        (uint32_t)sizeof(gs_plan_spin_req_t),
        (uint32_t)sizeof(gs_plan_spin_out_t),
        (uint32_t)sizeof(gs_track_cfg_t),
        (uint32_t)sizeof(gs_track_t),
        (uint32_t)sizeof(gs_track_out_t),
        (uint32_t)sizeof(gs_fsw_cfg_t),
        (uint32_t)sizeof(gs_fsw_cmd_t),
        (uint32_t)sizeof(gs_fsw_in_t),
        (uint32_t)sizeof(gs_fsw_out_t),
        (uint32_t)sizeof(gs_fsw_t),
        (uint32_t)sizeof(gs_build_info_t),
        (uint32_t)sizeof(gs_ell_jacobi_t),
        (uint32_t)sizeof(gs_asym_cfg_t),
        (uint32_t)sizeof(gs_asym_t),
        (uint32_t)sizeof(gs_asym_plan_progress_t),
        (uint32_t)sizeof(gs_plan_asym_req_t),
        (uint32_t)sizeof(gs_plan_asym_out_t),
        (uint32_t)sizeof(gs_asym_planner_t),
        (uint32_t)sizeof(gs_se2_sol_t),
        (uint32_t)sizeof(gs_se2_motion_t),
        (uint32_t)sizeof(gs_se2_state_t),
        (uint32_t)sizeof(gs_se2_circle_t),
        (uint32_t)sizeof(gs_se2_plan_req_t),
        (uint32_t)sizeof(gs_se2_plan_out_t),
        (uint32_t)sizeof(gs_se2_progress_t),
        (uint32_t)sizeof(gs_se2_search_t),
        (uint32_t)sizeof(gs_se2_planner_t),
        (uint32_t)sizeof(gs_plan_progress_t),
        (uint32_t)sizeof(gs_plan_problem_t),
        (uint32_t)sizeof(gs_plan_bracket_t),
        (uint32_t)sizeof(gs_plan_job_t),
        (uint32_t)sizeof(gs_plan_driver_t),
        (uint32_t)sizeof(gs_planner_t),
        (uint32_t)sizeof(gs_eigen_req_t),
        (uint32_t)sizeof(gs_eigen_t),
        (uint32_t)sizeof(gs_burn_t),
        (uint32_t)sizeof(gs_ell_rj_run_t),
        (uint32_t)sizeof(gs_asym_run_t),
    };
    if (bytes == NULL) {
        return GS_ERR_NULL;
    }
    if (type_id < 1 || type_id > (int32_t)GS_SIZEOF_COUNT) {
        return GS_ERR_RANGE;
    }
    *bytes = sizes[type_id - 1];
    return GS_OK;
}
