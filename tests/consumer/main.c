/* An outside program built against an installed geoslew: compares sizeof of every public
 * struct, as this compiler sees the installed headers, with the library's own report
 * (gs_sizeof). Exit status: 0 when everything matches, otherwise the number of
 * mismatches (+100 when the library cannot report). On the host it also prints the table.
 * The bare-metal build keeps the same checks; the test runs main() under emulation. */
#include "geoslew/asym.h"
#include "geoslew/build_info.h"
#include "geoslew/burn.h"
#include "geoslew/coning.h"
#include "geoslew/fsw.h"
#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/plan_asym.h"
#include "geoslew/se2.h"
#include "geoslew/spin.h"
#include "geoslew/track.h"

#ifndef GS_CONSUMER_BARE_METAL
#include <stdio.h>
#define REPORT(...) printf(__VA_ARGS__)
#else
#define REPORT(...) ((void)0)
#endif

typedef struct {
    int32_t id;
    uint32_t size;
    const char *name;
} entry_t;

#define E(id, type) {id, (uint32_t)sizeof(type), #type}
static const entry_t entries[] = {
    E(GS_SIZEOF_CONING, gs_coning_t),
    E(GS_SIZEOF_CONING_STEPPER, gs_coning_stepper_t),
    E(GS_SIZEOF_NATURAL_CFG, gs_natural_cfg_t),
    E(GS_SIZEOF_NATURAL, gs_natural_t),
    E(GS_SIZEOF_SPIN_CFG, gs_spin_cfg_t),
    E(GS_SIZEOF_SPIN, gs_spin_t),
    E(GS_SIZEOF_CONE, gs_cone_t),
    E(GS_SIZEOF_PLAN_NATURAL_REQ, gs_plan_natural_req_t),
    E(GS_SIZEOF_PLAN_NATURAL_OUT, gs_plan_natural_out_t),
    E(GS_SIZEOF_PLAN_SPIN_REQ, gs_plan_spin_req_t),
    E(GS_SIZEOF_PLAN_SPIN_OUT, gs_plan_spin_out_t),
    E(GS_SIZEOF_TRACK_CFG, gs_track_cfg_t),
    E(GS_SIZEOF_TRACK, gs_track_t),
    E(GS_SIZEOF_TRACK_OUT, gs_track_out_t),
    E(GS_SIZEOF_FSW_CFG, gs_fsw_cfg_t),
    E(GS_SIZEOF_FSW_CMD, gs_fsw_cmd_t),
    E(GS_SIZEOF_FSW_IN, gs_fsw_in_t),
    E(GS_SIZEOF_FSW_OUT, gs_fsw_out_t),
    E(GS_SIZEOF_FSW, gs_fsw_t),
    E(GS_SIZEOF_BUILD_INFO, gs_build_info_t),
    E(GS_SIZEOF_ELL_JACOBI, gs_ell_jacobi_t),
    E(GS_SIZEOF_ASYM_CFG, gs_asym_cfg_t),
    E(GS_SIZEOF_ASYM, gs_asym_t),
    E(GS_SIZEOF_ASYM_PLAN_PROGRESS, gs_asym_plan_progress_t),
    E(GS_SIZEOF_PLAN_ASYM_REQ, gs_plan_asym_req_t),
    E(GS_SIZEOF_PLAN_ASYM_OUT, gs_plan_asym_out_t),
    E(GS_SIZEOF_ASYM_PLANNER, gs_asym_planner_t),
    E(GS_SIZEOF_SE2_SOL, gs_se2_sol_t),
    E(GS_SIZEOF_SE2_MOTION, gs_se2_motion_t),
    E(GS_SIZEOF_SE2_STATE, gs_se2_state_t),
    E(GS_SIZEOF_SE2_CIRCLE, gs_se2_circle_t),
    E(GS_SIZEOF_SE2_PLAN_REQ, gs_se2_plan_req_t),
    E(GS_SIZEOF_SE2_PLAN_OUT, gs_se2_plan_out_t),
    E(GS_SIZEOF_SE2_PROGRESS, gs_se2_progress_t),
    E(GS_SIZEOF_SE2_SEARCH, gs_se2_search_t),
    E(GS_SIZEOF_SE2_PLANNER, gs_se2_planner_t),
    E(GS_SIZEOF_PLAN_PROGRESS, gs_plan_progress_t),
    E(GS_SIZEOF_PLAN_PROBLEM, gs_plan_problem_t),
    E(GS_SIZEOF_PLAN_BRACKET, gs_plan_bracket_t),
    E(GS_SIZEOF_PLAN_JOB, gs_plan_job_t),
    E(GS_SIZEOF_PLAN_DRIVER, gs_plan_driver_t),
    E(GS_SIZEOF_PLANNER, gs_planner_t),
    E(GS_SIZEOF_EIGEN_REQ, gs_eigen_req_t),
    E(GS_SIZEOF_EIGEN, gs_eigen_t),
    E(GS_SIZEOF_BURN, gs_burn_t),
    E(GS_SIZEOF_ELL_RJ_RUN, gs_ell_rj_run_t),
    E(GS_SIZEOF_ASYM_RUN, gs_asym_run_t),
};

int main(void)
{
    gs_build_info_t info;
    int bad = 0;
    if (gs_build_info(&info) != GS_OK) {
        return 100;
    }
    REPORT("geoslew %d.%d.%d real_double=%d fixed_kernels=%d sizeof_real=%u (headers: %s, %d, %d)\n",
           (int)info.version_major, (int)info.version_minor, (int)info.version_patch, (int)info.real_double,
           (int)info.fixed_kernels, (unsigned)info.sizeof_real, GS_VERSION_STRING, GS_CONFIG_REAL_DOUBLE,
           GS_CONFIG_FIXED_KERNELS);
    bad += info.real_double != GS_CONFIG_REAL_DOUBLE;
    bad += info.fixed_kernels != GS_CONFIG_FIXED_KERNELS;
    bad += info.sizeof_real != (uint32_t)sizeof(gs_real_t);
    bad += info.version_major != GS_VERSION_MAJOR || info.version_minor != GS_VERSION_MINOR;
    bad += info.sizeof_count != (uint32_t)(sizeof entries / sizeof entries[0]);
    for (uint32_t k = 0u; k < (uint32_t)(sizeof entries / sizeof entries[0]); ++k) {
        uint32_t lib = 0u;
        const int ok = gs_sizeof(entries[k].id, &lib) == GS_OK && lib == entries[k].size;
        REPORT("%-24s %5u %5u %s\n", entries[k].name, (unsigned)entries[k].size, (unsigned)lib, ok ? "ok" : "MISMATCH");
        bad += !ok;
    }
    return bad;
}
