/* plan.h, resumable planner: gs_planner_begin_natural / _spin on fuzzed requests, then
 * gs_planner_resume with fuzzed budgets (0 included), gs_planner_progress and the results,
 * with the instance copied to another one at a fuzzed point (it holds no pointers into
 * caller memory). Invariants:
 *  - known statuses (GS_PENDING only from resume / result); a failed begin leaves the
 *    planner not started (resume, progress: GS_ERR_NOT_INIT);
 *  - work: every resume spends at most budget + GS_PLAN_STEP_UNITS_MAX - 1 units; budget 0
 *    is GS_ERR_RANGE with no work; work_used never exceeds work_cap +
 *    GS_PLAN_STEP_UNITS_MAX - 1, and the cap is one of the documented GS_PLAN_CAP_*; the
 *    plan is final once its cap is spent (bounded total work);
 *  - once final, resume returns the same status and does no work;
 *  - the result functions: GS_OK only for a GS_OK plan of their kind (GS_ERR_CONFIG for the
 *    other kind, the planner's status otherwise), output untouched unless GS_OK;
 *  - a GS_OK plan meets every invariant of the one-shot plans (fuzz_plan_req.h), and the
 *    one-shot function gives the same status and the same plan, whatever the budget split. */
#include "fuzz_plan_req.h"

static int known_cap(uint32_t c)
{
    return c == GS_PLAN_CAP_NATURAL || c == GS_PLAN_CAP_SPIN || c == GS_PLAN_CAP_FAMILY || c == GS_PLAN_CAP_VFREE;
}

static gs_planner_t pa, pb;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_plan_natural_req_t nreq;
    gs_plan_spin_req_t sreq;
    gs_plan_natural_out_t nout, nout1;
    gs_plan_spin_out_t sout, sout1;
    gs_plan_progress_t pr, pr0;
    gs_planner_t *p = &pa;
    const int is_spin = (fz_u8(&f) & 1u) != 0;
    gs_status_t s, last = GS_PENDING, one;
    fz_guard_t g;
    uint32_t calls = 0u, copy_at;
    memset(&pa, 0xE7, sizeof pa);
    if (is_spin) { read_spin(&f, &sreq); s = gs_planner_begin_spin(p, &sreq); }
    else { read_natural(&f, &nreq); s = gs_planner_begin_natural(p, &nreq); }
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(gs_planner_resume(p, 1000u) == GS_ERR_NOT_INIT, "resume after a failed begin");
        memset(&pr, 0x11, sizeof pr);
        pr0 = pr;
        FZ_CHECK(gs_planner_progress(p, &pr) == GS_ERR_NOT_INIT && memcmp(&pr, &pr0, sizeof pr) == 0, "progress after a failed begin");
        /* the one-shot function fails the same way */
        one = is_spin ? gs_plan_spin(&sreq, &sout1) : gs_plan_natural(&nreq, &nout1);
        FZ_CHECK(one == s, "one-shot %d vs begin %d", (int)one, (int)s);
        return 0;
    }
    FZ_CHECK(gs_planner_progress(p, &pr0) == GS_OK, "progress after begin");
    FZ_CHECK(known_cap(pr0.work_cap) && pr0.work_used == 0u, "cap %u used %u after begin", (unsigned)pr0.work_cap, (unsigned)pr0.work_used);
    copy_at = fz_u8(&f);
    for (;;) {
        const uint8_t b = fz_u8(&f);
        uint32_t budget;
        if (!fz_more(&f)) { budget = 0xFFFFFFFFu; }                 /* input spent: finish */
        else if (b == 0u) { budget = 0u; }
        else if (b < 0x80u) { budget = b; }
        else if (b < 0xF0u) { budget = (uint32_t)(b - 0x7Fu) * 64u; }
        else { budget = fz_u32(&f); }
        if (calls == copy_at) { memcpy(&pb, p, sizeof pb); memset(p, 0x99, sizeof *p); p = (p == &pa) ? &pb : &pa; }
        s = gs_planner_resume(p, budget);
        ++calls;
        FZ_CHECK(fz_status_known(s, 1), "resume status %d", (int)s);
        FZ_CHECK(gs_planner_progress(p, &pr) == GS_OK, "progress");
        FZ_CHECK(pr.work_cap == pr0.work_cap, "cap changed %u -> %u", (unsigned)pr0.work_cap, (unsigned)pr.work_cap);
        FZ_CHECK(pr.work_used <= pr.work_cap + GS_PLAN_STEP_UNITS_MAX - 1u, "work %u beyond the cap %u", (unsigned)pr.work_used, (unsigned)pr.work_cap);
        FZ_CHECK(pr.stage >= 0 && pr.stage <= 6, "stage %d", (int)pr.stage);
        if (budget == 0u) {
            FZ_CHECK(pr.work_used == pr0.work_used, "budget 0 did work");
            if (last == GS_PENDING) { FZ_CHECK(s == GS_ERR_RANGE, "budget 0: %d", (int)s); }
            continue;
        }
        FZ_CHECK(pr.work_used - pr0.work_used <= budget + GS_PLAN_STEP_UNITS_MAX - 1u || budget > 0xFFFFFFFFu - GS_PLAN_STEP_UNITS_MAX,
                 "resume(%u) spent %u units", (unsigned)budget, (unsigned)(pr.work_used - pr0.work_used));
        if (last != GS_PENDING) {
            FZ_CHECK(s == last && pr.work_used == pr0.work_used, "final status %d changed to %d (work %u -> %u)", (int)last, (int)s,
                     (unsigned)pr0.work_used, (unsigned)pr.work_used);
            break;
        }
        if (s == GS_PENDING) {
            FZ_CHECK(pr.work_used < pr.work_cap, "still pending with the cap spent (%u of %u)", (unsigned)pr.work_used, (unsigned)pr.work_cap);
            FZ_CHECK(pr.stage != 6, "pending in stage DONE");
        } else {
            FZ_CHECK(pr.stage == 6, "final status %d in stage %d", (int)s, (int)pr.stage);
            FZ_CHECK(s != GS_ERR_WORK_CAP || pr.work_used + GS_PLAN_STEP_UNITS_MAX > pr.work_cap, "GS_ERR_WORK_CAP at %u of %u", (unsigned)pr.work_used, (unsigned)pr.work_cap);
            last = s;
        }
        /* results while running / after */
        {
            gs_status_t r;
            if (is_spin) {
                fz_reals(&f, (gs_real_t *)&sout, 8);
                fz_guard(&g, &sout, sizeof sout);
                r = gs_planner_result_spin(p, &sout);
                FZ_CHECK(r == s, "result_spin %d vs status %d", (int)r, (int)s);
                if (r != GS_OK) { FZ_UNTOUCHED(&g, r); }
                memset(&nout, 0x77, sizeof nout);
                fz_guard(&g, &nout, sizeof nout);
                r = gs_planner_result_natural(p, &nout);
                FZ_CHECK(r == GS_ERR_CONFIG || (s != GS_OK && r == s), "result_natural of a spin plan: %d", (int)r);
                FZ_UNTOUCHED(&g, r);
            } else {
                fz_reals(&f, (gs_real_t *)&nout, 8);
                fz_guard(&g, &nout, sizeof nout);
                r = gs_planner_result_natural(p, &nout);
                FZ_CHECK(r == s, "result_natural %d vs status %d", (int)r, (int)s);
                if (r != GS_OK) { FZ_UNTOUCHED(&g, r); }
                memset(&sout, 0x77, sizeof sout);
                fz_guard(&g, &sout, sizeof sout);
                r = gs_planner_result_spin(p, &sout);
                FZ_CHECK(r == GS_ERR_CONFIG || (s != GS_OK && r == s), "result_spin of a natural plan: %d", (int)r);
                FZ_UNTOUCHED(&g, r);
            }
        }
        pr0 = pr;
        FZ_CHECK(calls <= pr.work_cap + 2u, "more resumes than work units");
    }
    /* the one-shot wrapper: same status, same plan */
    if (is_spin) {
        memset(&sout1, 0, sizeof sout1);
        one = gs_plan_spin(&sreq, &sout1);
        FZ_CHECK(one == last, "one-shot spin %d vs resumable %d", (int)one, (int)last);
        if (last == GS_OK) {
            check_spin(&sreq, &sout);
            FZ_CHECK(memcmp(&sout, &sout1, sizeof sout) == 0, "resumable spin plan differs from the one-shot plan");
        }
    } else {
        memset(&nout1, 0, sizeof nout1);
        one = gs_plan_natural(&nreq, &nout1);
        FZ_CHECK(one == last, "one-shot natural %d vs resumable %d", (int)one, (int)last);
        if (last == GS_OK) {
            check_natural(&nreq, &nout);
            FZ_CHECK(memcmp(&nout, &nout1, sizeof nout) == 0, "resumable natural plan differs from the one-shot plan");
        }
    }
    return 0;
}
