/* plan_asym.h: the resumable asymmetric-body planner (begin / resume with fuzzed budgets /
 * progress / result, the instance copied mid-way) and the one-shot gs_plan_asym. Invariants:
 *  - known statuses (GS_PENDING only from resume / result); a failed begin leaves the
 *    planner not started (resume, progress, result: GS_ERR_NOT_INIT) and the one-shot
 *    function fails with the same status;
 *  - work: every resume spends at most budget + GS_PLAN_ASYM_STEP_UNITS_MAX units, budget 0
 *    is GS_ERR_RANGE with no work, work_used never exceeds the reported cap (PA_CAP) +
 *    GS_PLAN_ASYM_STEP_UNITS_MAX - 1 and the plan is final once the cap is spent; once
 *    final the status never changes and no work is done; stage DONE exactly when final;
 *  - result: GS_OK only for a GS_OK plan, the planner's status otherwise, output untouched
 *    unless GS_OK; the one-shot plan equals the resumable one whatever the budget split;
 *  - a GS_OK plan: finite, |w0| <= w_max, q_T unit, angle_error <= GS_PLAN_ASYM_ANGLE_TOL,
 *    energy = 1/2 w0.J w0, cone_margin >= 0 under a cone (0 without), roots_found >= 1, and
 *    the plan re-flown by gs_asym_init/gs_asym_eval reaches q_T (1e-5) and q_f within
 *    GS_PLAN_ASYM_ANGLE_TOL (+ rounding). */
#include "fuzz_common.h"

#include "geoslew/plan_asym.h"

/* the planner's reported cap (progress work_cap): its staged continuation and check plus the
 * seed planner's cap per seed */
#define PA_CAP (GS_PLAN_ASYM_CAP * GS_PLAN_ASYM_UNIT_STAGES * GS_PLAN_ASYM_STAGE_UNITS + GS_PLAN_ASYM_SEEDS * GS_PLAN_CAP_NATURAL)

static gs_asym_planner_t pa, pb;

static gs_real_t read_T(fz_t *f)
{
    return (fz_u8(f) & 1u) ? fz_pos(f) : (gs_real_t)(1.0 + (double)fz_u16(f) * (300.0 / 65535.0));
}

static gs_real_t read_wmax(fz_t *f)
{
    return (fz_u8(f) & 1u) ? fz_pos(f) : (gs_real_t)(1e-3 + (double)fz_u16(f) * (0.3 / 65535.0));
}

static void read_req(fz_t *f, gs_plan_asym_req_t *r)
{
    const uint8_t mode = fz_u8(f);
    int i;
    memset(r, 0, sizeof *r);
    if (mode < 0x40u) {
        for (i = 0; i < 3; ++i) { r->J[i] = fz_pos(f); }
    } else {
        double J[3];
        for (i = 0; i < 3; ++i) { J[i] = 1.0 + (double)fz_u16(f) / 65535.0 * 4.0; }
        if (J[0] >= J[1] + J[2]) { J[0] = 0.99 * (J[1] + J[2]); }
        if (J[1] >= J[0] + J[2]) { J[1] = 0.99 * (J[0] + J[2]); }
        if (J[2] >= J[0] + J[1]) { J[2] = 0.99 * (J[0] + J[1]); }
        for (i = 0; i < 3; ++i) { r->J[i] = (gs_real_t)J[i]; }
    }
    fz_quat(f, r->q_i);
    fz_quat(f, r->q_f);
    r->T = read_T(f);
    r->w_max = read_wmax(f);
    {
        const uint8_t k = fz_u8(f);
        r->cone.kind = (k < 0xD0u) ? 0 : (int32_t)(k % 4u);
        fz_reals(f, r->cone.boresight_B, 3);
        fz_reals(f, r->cone.axis_R, 3);
        r->cone.half_angle = fz_real(f);
    }
}

/* angle between two unit quaternions [rad], in double */
static double qangle(const gs_real_t a[4], const gs_real_t b[4])
{
    double d = 0.0;
    int i;
    for (i = 0; i < 4; ++i) { d += (double)a[i] * (double)b[i]; }
    d = fabs(d) / (fz_norm(a, 4) * fz_norm(b, 4));
    return 2.0 * acos(d > 1.0 ? 1.0 : d);
}

static int same_plan(const gs_plan_asym_out_t *a, const gs_plan_asym_out_t *b)
{
    return memcmp(a->w0, b->w0, sizeof a->w0) == 0 && memcmp(a->q_T, b->q_T, sizeof a->q_T) == 0 &&
           memcmp(&a->angle_error, &b->angle_error, sizeof a->angle_error) == 0 && memcmp(&a->energy, &b->energy, sizeof a->energy) == 0 &&
           memcmp(&a->cone_margin, &b->cone_margin, sizeof a->cone_margin) == 0 && a->roots_found == b->roots_found &&
           a->iterations == b->iterations && a->evaluations == b->evaluations;
}

static void check_plan(const gs_plan_asym_req_t *r, const gs_plan_asym_out_t *o)
{
    gs_asym_cfg_t c;
    static gs_asym_t m;
    gs_real_t q[4], w[3];
    double e = 0.0;
    int i;
    gs_status_t s;
    FZ_FINITE(o->w0, 3);
    FZ_FINITE(o->q_T, 4);
    FZ_CHECK(fz_finite(o->angle_error) && fz_finite(o->energy) && fz_finite(o->cone_margin), "non-finite plan scalars");
    FZ_CHECK(fz_norm(o->w0, 3) <= (double)r->w_max * (1.0 + 4 * FZ_EPS), "|w0| %.9g > w_max %.9g", fz_norm(o->w0, 3), (double)r->w_max);
    FZ_CHECK(fz_unit(o->q_T, 1e-5), "q_T not unit");
    FZ_CHECK(o->angle_error >= 0 && (double)o->angle_error <= (double)GS_PLAN_ASYM_ANGLE_TOL, "angle_error %g", (double)o->angle_error);
    for (i = 0; i < 3; ++i) { e += 0.5 * (double)r->J[i] * (double)o->w0[i] * (double)o->w0[i]; }
    FZ_CHECK(fabs(e - (double)o->energy) <= 1e-4 * e + 1e-30, "energy %.9g vs 1/2 w0.J w0 %.9g", (double)o->energy, e);
    if (r->cone.kind == 0) { FZ_CHECK(o->cone_margin == 0, "cone margin %g without a cone", (double)o->cone_margin); }
    else { FZ_CHECK(o->cone_margin >= 0, "cone margin %g < 0", (double)o->cone_margin); }
    FZ_CHECK(o->roots_found >= 1u, "roots_found 0 on GS_OK");
    /* re-fly */
    memcpy(c.J, r->J, sizeof c.J);
    memcpy(c.w0, o->w0, sizeof c.w0);
    memcpy(c.q_i, r->q_i, sizeof c.q_i);
    s = gs_asym_init(&m, &c);
    FZ_CHECK(s == GS_OK, "re-fly init %d", (int)s);
    s = gs_asym_eval(&m, r->T, q, w);
    FZ_CHECK(s == GS_OK, "re-fly eval at T %d (t_max %g)", (int)s, (double)m.t_max);
    FZ_CHECK(qangle(q, o->q_T) <= 1e-5, "re-flown q(T) differs from q_T by %g", qangle(q, o->q_T));
    FZ_CHECK(qangle(q, r->q_f) <= (double)GS_PLAN_ASYM_ANGLE_TOL + 1e-5, "re-flown plan misses q_f by %g", qangle(q, r->q_f));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_plan_asym_req_t req;
    gs_plan_asym_out_t out, out1;
    gs_asym_plan_progress_t pr, pr0;
    gs_asym_planner_t *p = &pa;
    gs_status_t s, last = GS_PENDING, one;
    fz_guard_t g;
    uint32_t calls = 0u, copy_at;
    read_req(&f, &req);
    memset(&pa, 0xE7, sizeof pa);
    s = gs_asym_planner_begin(p, &req);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(gs_asym_planner_resume(p, 1000u) == GS_ERR_NOT_INIT, "resume after a failed begin");
        memset(&pr, 0x11, sizeof pr);
        pr0 = pr;
        FZ_CHECK(gs_asym_planner_progress(p, &pr) == GS_ERR_NOT_INIT && memcmp(&pr, &pr0, sizeof pr) == 0, "progress after a failed begin");
        memset(&out, 0x22, sizeof out);
        fz_guard(&g, &out, sizeof out);
        FZ_CHECK(gs_asym_planner_result(p, &out) == GS_ERR_NOT_INIT, "result after a failed begin");
        FZ_UNTOUCHED(&g, s);
        fz_guard(&g, &out, sizeof out);
        one = gs_plan_asym(&req, &out);
        FZ_CHECK(one == s, "one-shot %d vs begin %d", (int)one, (int)s);
        FZ_UNTOUCHED(&g, one);
        return 0;
    }
    FZ_CHECK(gs_asym_planner_progress(p, &pr0) == GS_OK, "progress after begin");
    FZ_CHECK(pr0.work_cap == PA_CAP && pr0.work_used == 0u, "cap %u used %u after begin", (unsigned)pr0.work_cap, (unsigned)pr0.work_used);
    copy_at = fz_u8(&f);
    for (;;) {
        const uint8_t b = fz_u8(&f);
        uint32_t budget;
        gs_status_t r;
        if (!fz_more(&f)) { budget = 0xFFFFFFFFu; }
        else if (b == 0u) { budget = 0u; }
        else if (b < 0xF0u) { budget = b; }
        else { budget = fz_u32(&f); }
        if (calls == copy_at) { memcpy(&pb, p, sizeof pb); memset(p, 0x99, sizeof *p); p = (p == &pa) ? &pb : &pa; }
        s = gs_asym_planner_resume(p, budget);
        ++calls;
        FZ_CHECK(fz_status_known(s, 1), "resume status %d", (int)s);
        FZ_CHECK(s == GS_PENDING || s <= 0, "resume status %d", (int)s);
        FZ_CHECK(gs_asym_planner_progress(p, &pr) == GS_OK, "progress");
        FZ_CHECK(pr.work_cap == PA_CAP, "cap changed");
        FZ_CHECK(pr.work_used <= PA_CAP + GS_PLAN_ASYM_STEP_UNITS_MAX - 1u, "work %u beyond the cap", (unsigned)pr.work_used);
        FZ_CHECK(pr.stage >= GS_PLAN_ASYM_STAGE_SETUP && pr.stage <= GS_PLAN_ASYM_STAGE_DONE, "stage %d", (int)pr.stage);
        if (budget == 0u) {
            FZ_CHECK(pr.work_used == pr0.work_used, "budget 0 did work");
            if (last == GS_PENDING) { FZ_CHECK(s == GS_ERR_RANGE, "budget 0: %d", (int)s); }
            else { FZ_CHECK(s == last, "final status changed with budget 0"); }
            continue;
        }
        FZ_CHECK((uint64_t)(pr.work_used - pr0.work_used) <= (uint64_t)budget + GS_PLAN_ASYM_STEP_UNITS_MAX, "resume(%u) spent %u units", (unsigned)budget,
                 (unsigned)(pr.work_used - pr0.work_used));
        if (last != GS_PENDING) {
            FZ_CHECK(s == last && pr.work_used == pr0.work_used, "final status %d changed to %d", (int)last, (int)s);
            break;
        }
        if (s == GS_PENDING) {
            FZ_CHECK(pr.work_used < PA_CAP, "still pending with the cap spent (%u)", (unsigned)pr.work_used);
            FZ_CHECK(pr.stage != GS_PLAN_ASYM_STAGE_DONE, "pending in stage DONE");
        } else {
            FZ_CHECK(s != GS_ERR_WORK_CAP || pr.work_used >= GS_PLAN_ASYM_CAP, "GS_ERR_WORK_CAP at %u", (unsigned)pr.work_used);
            last = s;
        }
        fz_reals(&f, (gs_real_t *)&out, 8);
        fz_guard(&g, &out, sizeof out);
        r = gs_asym_planner_result(p, &out);
        FZ_CHECK(r == s, "result %d vs status %d", (int)r, (int)s);
        if (r != GS_OK) { FZ_UNTOUCHED(&g, r); }
        pr0 = pr;
        FZ_CHECK(calls <= PA_CAP + 2u, "more resumes than work units");
    }
    if (last == GS_OK) {
        FZ_CHECK(gs_asym_planner_result(p, &out) == GS_OK, "result of a GS_OK plan");
        check_plan(&req, &out);
    }
    memset(&out1, 0x33, sizeof out1);
    fz_guard(&g, &out1, sizeof out1);
    one = gs_plan_asym(&req, &out1);
    FZ_CHECK(one == last, "one-shot %d vs resumable %d", (int)one, (int)last);
    if (one == GS_OK) { FZ_CHECK(same_plan(&out, &out1), "one-shot plan differs from the resumable one"); }
    else { FZ_UNTOUCHED(&g, one); }
    FZ_CHECK(gs_asym_planner_begin(0, &req) == GS_ERR_NULL, "begin NULL");
    FZ_CHECK(gs_asym_planner_resume(0, 1u) == GS_ERR_NULL, "resume NULL");
    FZ_CHECK(gs_plan_asym(&req, 0) == GS_ERR_NULL, "one-shot NULL");
    return 0;
}
