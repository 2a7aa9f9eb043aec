/* build_info.h: gs_build_info and gs_sizeof on any id. Invariants: a known status;
 * gs_build_info reports this configuration (real type and size, kernel choice, version,
 * GS_SIZEOF_COUNT); gs_sizeof gives GS_OK exactly for 1..GS_SIZEOF_COUNT with the size the
 * harness itself compiles for that struct (ids this harness knows; later ids > 0), and
 * GS_ERR_RANGE with *bytes untouched for every other id; NULL: GS_ERR_NULL. */
#include "fuzz_common.h"

#include "geoslew/build_info.h"
#include "geoslew/asym.h"
#include "geoslew/coning.h"
#include "geoslew/fsw.h"
#include "geoslew/natural.h"
#include "geoslew/plan.h"
#include "geoslew/plan_asym.h"
#include "geoslew/se2.h"
#include "geoslew/spin.h"
#include "geoslew/track.h"

static uint32_t expected(int32_t id)
{
    switch (id) {
    case GS_SIZEOF_CONING: return (uint32_t)sizeof(gs_coning_t);
    case GS_SIZEOF_CONING_STEPPER: return (uint32_t)sizeof(gs_coning_stepper_t);
    case GS_SIZEOF_NATURAL_CFG: return (uint32_t)sizeof(gs_natural_cfg_t);
    case GS_SIZEOF_NATURAL: return (uint32_t)sizeof(gs_natural_t);
    case GS_SIZEOF_SPIN_CFG: return (uint32_t)sizeof(gs_spin_cfg_t);
    case GS_SIZEOF_SPIN: return (uint32_t)sizeof(gs_spin_t);
    case GS_SIZEOF_CONE: return (uint32_t)sizeof(gs_cone_t);
    case GS_SIZEOF_PLAN_NATURAL_REQ: return (uint32_t)sizeof(gs_plan_natural_req_t);
    case GS_SIZEOF_PLAN_NATURAL_OUT: return (uint32_t)sizeof(gs_plan_natural_out_t);
    case GS_SIZEOF_PLAN_SPIN_REQ: return (uint32_t)sizeof(gs_plan_spin_req_t);
    case GS_SIZEOF_PLAN_SPIN_OUT: return (uint32_t)sizeof(gs_plan_spin_out_t);
    case GS_SIZEOF_TRACK_CFG: return (uint32_t)sizeof(gs_track_cfg_t);
    case GS_SIZEOF_TRACK: return (uint32_t)sizeof(gs_track_t);
    case GS_SIZEOF_TRACK_OUT: return (uint32_t)sizeof(gs_track_out_t);
    case GS_SIZEOF_FSW_CFG: return (uint32_t)sizeof(gs_fsw_cfg_t);
    case GS_SIZEOF_FSW_CMD: return (uint32_t)sizeof(gs_fsw_cmd_t);
    case GS_SIZEOF_FSW_IN: return (uint32_t)sizeof(gs_fsw_in_t);
    case GS_SIZEOF_FSW_OUT: return (uint32_t)sizeof(gs_fsw_out_t);
    case GS_SIZEOF_FSW: return (uint32_t)sizeof(gs_fsw_t);
    case GS_SIZEOF_BUILD_INFO: return (uint32_t)sizeof(gs_build_info_t);
    case GS_SIZEOF_ELL_JACOBI: return (uint32_t)sizeof(gs_ell_jacobi_t);
    case GS_SIZEOF_ASYM_CFG: return (uint32_t)sizeof(gs_asym_cfg_t);
    case GS_SIZEOF_ASYM: return (uint32_t)sizeof(gs_asym_t);
    case GS_SIZEOF_ASYM_PLAN_PROGRESS: return (uint32_t)sizeof(gs_asym_plan_progress_t);
    case GS_SIZEOF_PLAN_ASYM_REQ: return (uint32_t)sizeof(gs_plan_asym_req_t);
    case GS_SIZEOF_PLAN_ASYM_OUT: return (uint32_t)sizeof(gs_plan_asym_out_t);
    case GS_SIZEOF_ASYM_PLANNER: return (uint32_t)sizeof(gs_asym_planner_t);
    case GS_SIZEOF_SE2_SOL: return (uint32_t)sizeof(gs_se2_sol_t);
    case GS_SIZEOF_SE2_MOTION: return (uint32_t)sizeof(gs_se2_motion_t);
    case GS_SIZEOF_SE2_STATE: return (uint32_t)sizeof(gs_se2_state_t);
    case GS_SIZEOF_SE2_CIRCLE: return (uint32_t)sizeof(gs_se2_circle_t);
    case GS_SIZEOF_SE2_PLAN_REQ: return (uint32_t)sizeof(gs_se2_plan_req_t);
    case GS_SIZEOF_SE2_PLAN_OUT: return (uint32_t)sizeof(gs_se2_plan_out_t);
    case GS_SIZEOF_SE2_PROGRESS: return (uint32_t)sizeof(gs_se2_progress_t);
    case GS_SIZEOF_SE2_SEARCH: return (uint32_t)sizeof(gs_se2_search_t);
    case GS_SIZEOF_SE2_PLANNER: return (uint32_t)sizeof(gs_se2_planner_t);
    case GS_SIZEOF_PLAN_PROGRESS: return (uint32_t)sizeof(gs_plan_progress_t);
    case GS_SIZEOF_PLAN_PROBLEM: return (uint32_t)sizeof(gs_plan_problem_t);
    case GS_SIZEOF_PLAN_BRACKET: return (uint32_t)sizeof(gs_plan_bracket_t);
    case GS_SIZEOF_PLAN_JOB: return (uint32_t)sizeof(gs_plan_job_t);
    case GS_SIZEOF_PLAN_DRIVER: return (uint32_t)sizeof(gs_plan_driver_t);
    case GS_SIZEOF_PLANNER: return (uint32_t)sizeof(gs_planner_t);
    default: return 0u;   /* an id appended later: only > 0 is checked */
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_build_info_t bi;
    gs_status_t s;
    uint32_t n, n0;
    memset(&bi, (int)fz_u8(&f), sizeof bi);
    s = gs_build_info(&bi);
    FZ_CHECK(s == GS_OK, "build_info %d", (int)s);
    FZ_CHECK(bi.sizeof_real == (uint32_t)sizeof(gs_real_t), "sizeof_real %u", (unsigned)bi.sizeof_real);
#ifdef GS_REAL_DOUBLE
    FZ_CHECK(bi.real_double == 1, "real_double %d", (int)bi.real_double);
#else
    FZ_CHECK(bi.real_double == 0, "real_double %d", (int)bi.real_double);
#endif
#if defined(GS_FIXED_KERNELS) || defined(GS_SOFT_KERNELS)
    FZ_CHECK(bi.fixed_kernels == 1, "fixed_kernels %d", (int)bi.fixed_kernels);
#else
    FZ_CHECK(bi.fixed_kernels == 0, "fixed_kernels %d", (int)bi.fixed_kernels);
#endif
    FZ_CHECK(bi.version_major == GS_VERSION_MAJOR && bi.version_minor == GS_VERSION_MINOR && bi.version_patch == GS_VERSION_PATCH, "version");
    FZ_CHECK(bi.sizeof_count == (uint32_t)GS_SIZEOF_COUNT, "sizeof_count %u", (unsigned)bi.sizeof_count);
    FZ_CHECK(gs_build_info(0) == GS_ERR_NULL, "build_info NULL");
    while (fz_more(&f)) {
        const uint8_t mode = fz_u8(&f);
        const int32_t id = (mode & 1u) ? fz_i32(&f) : (int32_t)(int8_t)fz_u8(&f);
        n = n0 = fz_u32(&f);
        s = gs_sizeof(id, &n);
        FZ_STATUS(s);
        if (id >= 1 && id <= GS_SIZEOF_COUNT) {
            const uint32_t e = expected(id);
            FZ_CHECK(s == GS_OK && n > 0u && (e == 0u || n == e), "gs_sizeof(%d) = %d, %u (expected %u)", (int)id, (int)s, (unsigned)n, (unsigned)e);
        } else {
            FZ_CHECK(s == GS_ERR_RANGE && n == n0, "gs_sizeof(%d) = %d, bytes %u", (int)id, (int)s, (unsigned)n);
        }
        FZ_CHECK(gs_sizeof(id, 0) == GS_ERR_NULL, "gs_sizeof NULL");
    }
    return 0;
}
