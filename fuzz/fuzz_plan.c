/* plan.h: gs_plan_natural and gs_plan_spin on fuzzed requests (inertia, attitudes, T,
 * w_max, cones, targets, v free, cost, join/leave rates). Invariants: a known status;
 * *out untouched on error; a GS_OK plan finite and in range: rates within w_max, q_T unit,
 * angle_error >= 0 (and within GS_PLAN_ANGLE_TOL where plan.h documents one), energy / F2 /
 * effort >= 0, cone margin >= 0 under a cone, at least one root; and the plan re-flown by
 * the public reference modules (gs_natural / gs_spin, independent of the planner's own
 * forward model) reaches the target within 1e-3 rad (the review's slender-body misses were
 * up to pi). Bounded time: the campaign's -timeout (FUZZ_TIMEOUT s) turns a hang into a
 * finding; with the resumable planner (GS_PLAN_CAP_*) the work is checked against its cap
 * in fuzz_planner.c. */
#include "fuzz_plan_req.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    fz_guard_t g;
    gs_status_t s;
    if (fz_u8(&f) & 1u) {
        gs_plan_spin_req_t req;
        gs_plan_spin_out_t out;
        read_spin(&f, &req);
        fz_reals(&f, (gs_real_t *)&out, 8);
        fz_guard(&g, &out, sizeof out);
        s = gs_plan_spin(&req, &out);
        FZ_STATUS(s);
        if (s == GS_OK) { check_spin(&req, &out); } else { FZ_UNTOUCHED(&g, s); }
    } else {
        gs_plan_natural_req_t req;
        gs_plan_natural_out_t out;
        read_natural(&f, &req);
        fz_reals(&f, (gs_real_t *)&out, 8);
        fz_guard(&g, &out, sizeof out);
        s = gs_plan_natural(&req, &out);
        FZ_STATUS(s);
        if (s == GS_OK) { check_natural(&req, &out); } else { FZ_UNTOUCHED(&g, s); }
    }
    return 0;
}
