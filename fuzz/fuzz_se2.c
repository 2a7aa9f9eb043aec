/* se2.h: the SE(2) robot of Chapter 3. Motions (thesis family from (H, M, c), from a fuzzed
 * solution record, general extremal from a costate) with samples, the resumable planner
 * (begin / resume with fuzzed budgets / progress / result, the instance copied mid-way, and
 * the one-shot gs_se2_plan), the reachable-set ratio and the unit-speed extremal.
 * Invariants:
 *  - known statuses (GS_PENDING only from resume / result); every output untouched on error
 *    (byte copies), a failed begin leaves the planner not started;
 *  - motions: GS_OK init gives ready = 1; GS_OK samples finite, only for 0 <= tau <= T;
 *  - planner work: every resume spends at most budget + GS_SE2_STEP_UNITS_MAX - 1 units,
 *    budget 0 is GS_ERR_RANGE with no work, the cap is one of the documented caps and
 *    work_used never exceeds it; final once the cap is spent; a final status never
 *    changes; result GS_OK only for a GS_OK plan;
 *  - a GS_OK plan: finite, n_seg 1 or 2, end_err <= GS_SE2_END_TOL, collision_free = 1,
 *    cost >= 0; a one-segment plan re-flown by gs_se2_motion_from_sol/eval ends at the
 *    target (X, Y within 1e-3 + 1e-4 |target|, heading modulo 2 pi); the one-shot plan has
 *    the same status and the same segments;
 *  - reach ratio: GS_OK outputs finite, z uniform in [GS_SE2_Z_MIN, GS_SE2_Z_MAX], ratio >= 0;
 *  - unit speed: GS_OK state finite with v = 1. */
#include "fuzz_common.h"

#include "geoslew/se2.h"

#define RMAX 1024u

static gs_se2_planner_t pa, pb, p1;
static gs_real_t zb[RMAX], rb[RMAX];

static void fill_state(fz_t *f, gs_se2_state_t *st) { fz_reals(f, (gs_real_t *)st, 5); }

static void check_state(const gs_se2_state_t *st)
{
    FZ_CHECK(fz_finite(st->X) && fz_finite(st->Y) && fz_finite(st->theta) && fz_finite(st->v) && fz_finite(st->omega),
             "non-finite state %g %g %g %g %g", (double)st->X, (double)st->Y, (double)st->theta, (double)st->v, (double)st->omega);
}

static void samples(fz_t *f, const gs_se2_motion_t *mo)
{
    int k;
    for (k = 0; k < 4 && fz_more(f); ++k) {
        gs_se2_state_t st;
        fz_guard_t g;
        gs_real_t tau;
        gs_status_t s;
        if (fz_u8(f) & 1u) { tau = (gs_real_t)((double)mo->T * (double)fz_u16(f) / 65535.0); }
        else { tau = fz_real(f); }
        fill_state(f, &st);
        fz_guard(&g, &st, sizeof st);
        s = gs_se2_motion_eval(mo, tau, &st);
        FZ_STATUS(s);
        if (s == GS_OK) {
            check_state(&st);
            FZ_CHECK(tau >= 0 && tau <= mo->T, "sample GS_OK at tau %g outside [0, %g]", (double)tau, (double)mo->T);
        } else {
            FZ_UNTOUCHED(&g, s);
        }
    }
}

static void motion_case(fz_t *f, int how)
{
    static gs_se2_motion_t mo, mo0;
    gs_status_t s;
    memset(&mo, (int)fz_u8(f), sizeof mo);
    mo0 = mo;
    if (how == 0) {
        const gs_real_t H = fz_real(f), M = fz_real(f), c = fz_real(f), T = fz_real(f);
        s = gs_se2_motion_init(&mo, H, M, c, T);
    } else if (how == 1) {
        gs_se2_sol_t sol;
        const gs_real_t T = fz_real(f);
        sol.H = fz_real(f); sol.M = fz_real(f); sol.c = fz_real(f); sol.cost = fz_real(f);
        sol.regime = (int32_t)(fz_u8(f) % 3u) - ((fz_u8(f) & 0x80u) ? 7 : 0);
        sol.branch = (fz_u8(f) & 1u) ? fz_i32(f) : (int32_t)(fz_u8(f) % 16u);
        sol.mp = fz_real(f);
        sol.nhalf = (fz_u8(f) & 1u) ? fz_i32(f) : (int32_t)(int8_t)fz_u8(f);
        sol.r = fz_real(f); sol.scale = fz_real(f);
        sol.sv = (fz_u8(f) & 1u) ? 1 : -1;
        sol.sr = (fz_u8(f) & 1u) ? 1 : fz_i32(f);
        sol.family = (int32_t)(fz_u8(f) % 3u);
        fz_reals(f, sol.l0, 3);
        s = gs_se2_motion_from_sol(&mo, &sol, T);
    } else {
        gs_real_t l0[3];
        fz_reals(f, l0, 3);
        {
            const gs_real_t c = fz_real(f), T = fz_real(f);
            s = gs_se2_motion_init_costate(&mo, l0, c, T);
        }
    }
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&mo, &mo0, sizeof mo) == 0, "motion init %d wrote the motion on error %d", how, (int)s);
        {
            gs_se2_state_t st;
            fz_guard_t g;
            fill_state(f, &st);
            fz_guard(&g, &st, sizeof st);
            s = gs_se2_motion_eval(&mo, 0, &st);
            FZ_CHECK(s != GS_OK || mo.ready == 1, "eval of a motion never initialised: %d", (int)s);
            if (s != GS_OK) { FZ_UNTOUCHED(&g, s); }
        }
        return;
    }
    FZ_CHECK(mo.ready == 1 && fz_finite(mo.T) && mo.T > 0, "motion ready %d T %g", (int)mo.ready, (double)mo.T);
    samples(f, &mo);
}

static int known_cap(uint32_t c)
{
    return c == GS_SE2_CAP_FREE || c == GS_SE2_CAP_OBST || c == GS_SE2_CAP_FIXED || c == GS_SE2_CAP_FIXED + 40000u;
}

static void read_req(fz_t *f, gs_se2_plan_req_t *r)
{
    const uint8_t mode = fz_u8(f);
    uint32_t i;
    memset(r, 0, sizeof *r);
    if (mode < 0x40u) {
        r->X = fz_real(f); r->Y = fz_real(f); r->theta = fz_real(f); r->T = fz_real(f);
    } else {
        r->X = (gs_real_t)((double)(int16_t)fz_u16(f) / 3276.7);
        r->Y = (gs_real_t)((double)(int16_t)fz_u16(f) / 3276.7);
        r->theta = (gs_real_t)((double)(int16_t)fz_u16(f) / 32767.0 * 7.0);
        r->T = (gs_real_t)(0.1 + (double)fz_u16(f) / 65535.0 * 20.0);
    }
    {
        const uint8_t cm = fz_u8(f);
        r->c = (cm < 0xA0u) ? (gs_real_t)0 : (cm < 0xF0u ? (gs_real_t)(0.01 + (double)fz_u16(f) / 65535.0 * 10.0) : fz_real(f));
    }
    {
        const uint8_t om = fz_u8(f);
        r->n_obst = (om < 0xE0u) ? 0u : ((om < 0xFCu) ? 1u + (om & 1u) : fz_u32(f) % 12u);
    }
    for (i = 0u; i < GS_SE2_OBST_MAX; ++i) {
        if (i < r->n_obst) {
            r->obst[i].x = fz_real(f); r->obst[i].y = fz_real(f); r->obst[i].r = fz_pos(f);
        }
    }
}

static int same_out(const gs_se2_plan_out_t *a, const gs_se2_plan_out_t *b)
{
    return a->n_found == b->n_found && a->n_seg == b->n_seg && memcmp(&a->cost, &b->cost, sizeof a->cost) == 0 &&
           memcmp(&a->end_err, &b->end_err, sizeof a->end_err) == 0 && a->collision_free == b->collision_free &&
           memcmp(&a->seg[0].H, &b->seg[0].H, sizeof a->seg[0].H) == 0 && memcmp(&a->seg[0].M, &b->seg[0].M, sizeof a->seg[0].M) == 0;
}

static void check_plan(const gs_se2_plan_req_t *r, const gs_se2_plan_out_t *o)
{
    FZ_CHECK(o->n_seg == 1 || o->n_seg == 2, "n_seg %d", (int)o->n_seg);
    FZ_CHECK(fz_finite(o->cost) && o->cost >= 0 && fz_finite(o->end_err) && fz_finite(o->clearance), "plan cost %g end_err %g clearance %g",
             (double)o->cost, (double)o->end_err, (double)o->clearance);
    FZ_FINITE(o->waypoint, o->n_seg == 2 ? 3u : 0u);
    /* the endpoint check is relative to the target's size (se2.c check_step) */
    const double tol = (double)GS_SE2_END_TOL * (fmax(1.0, fmax(fabs((double)r->X), fabs((double)r->Y))) +
                                                 (o->n_seg == 2 ? fabs((double)o->waypoint[0]) + fabs((double)o->waypoint[1]) : 0.0));
    FZ_CHECK(o->end_err >= 0 && (double)o->end_err <= tol * (1.0 + 4 * FZ_EPS), "end_err %g (n_seg %d, c %g, n_obst %u, target %a %a %a T %a)", (double)o->end_err, (int)o->n_seg, (double)r->c, (unsigned)r->n_obst, (double)r->X, (double)r->Y, (double)r->theta, (double)r->T);
    FZ_CHECK(o->collision_free == 1, "GS_OK plan not collision-free");
    if (o->n_seg == 1) {
        static gs_se2_motion_t mo;
        gs_se2_state_t st;
        gs_status_t s = gs_se2_motion_from_sol(&mo, &o->seg[0], r->T);
        double dth;
        FZ_CHECK(s == GS_OK, "re-fly from_sol %d", (int)s);
        s = gs_se2_motion_eval(&mo, r->T, &st);
        FZ_CHECK(s == GS_OK, "re-fly eval %d", (int)s);
        check_state(&st);
        dth = fmod(fabs((double)st.theta - (double)r->theta), 2.0 * M_PI);
        dth = fmin(dth, 2.0 * M_PI - dth);
        FZ_CHECK(fabs((double)st.X - (double)r->X) <= 1e-3 + 1e-4 * fabs((double)r->X) &&
                 fabs((double)st.Y - (double)r->Y) <= 1e-3 + 1e-4 * fabs((double)r->Y) && dth <= 1e-3,
                 "re-flown plan ends at %g %g %g, target %g %g %g", (double)st.X, (double)st.Y, (double)st.theta, (double)r->X, (double)r->Y,
                 (double)r->theta);
    }
}

static void planner_case(fz_t *f)
{
    gs_se2_plan_req_t req;
    gs_se2_plan_out_t out, out1;
    gs_se2_progress_t pr, pr0;
    gs_se2_planner_t *p = &pa;
    gs_status_t s, last = GS_PENDING, one;
    fz_guard_t g;
    uint32_t calls = 0u, copy_at;
    read_req(f, &req);
    memset(&pa, 0xE7, sizeof pa);
    s = gs_se2_planner_begin(p, &req);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(gs_se2_planner_resume(p, 10u) == GS_ERR_NOT_INIT, "resume after a failed begin");
        memset(&pr, 0x11, sizeof pr);
        pr0 = pr;
        FZ_CHECK(gs_se2_planner_progress(p, &pr) == GS_ERR_NOT_INIT && memcmp(&pr, &pr0, sizeof pr) == 0, "progress after a failed begin");
        memset(&out, 0x22, sizeof out);
        fz_guard(&g, &out, sizeof out);
        one = gs_se2_plan(&p1, &req, &out);
        FZ_CHECK(one == s, "one-shot %d vs begin %d", (int)one, (int)s);
        FZ_UNTOUCHED(&g, one);
        return;
    }
    FZ_CHECK(gs_se2_planner_progress(p, &pr0) == GS_OK, "progress after begin");
    FZ_CHECK(known_cap(pr0.work_cap) && pr0.work_used == 0u, "cap %u used %u", (unsigned)pr0.work_cap, (unsigned)pr0.work_used);
    copy_at = fz_u8(f);
    for (;;) {
        const uint8_t b = fz_u8(f);
        uint32_t budget;
        gs_status_t r;
        if (!fz_more(f)) { budget = 0xFFFFFFFFu; }
        else if (b == 0u) { budget = 0u; }
        else if (b < 0x80u) { budget = b; }
        else if (b < 0xF0u) { budget = (uint32_t)(b - 0x7Fu) * 256u; }
        else { budget = fz_u32(f); }
        if (calls == copy_at) { memcpy(&pb, p, sizeof pb); memset(p, 0x99, sizeof *p); p = (p == &pa) ? &pb : &pa; }
        s = gs_se2_planner_resume(p, budget);
        ++calls;
        FZ_CHECK(fz_status_known(s, 1) && (s == GS_PENDING || (int)s <= 0), "resume status %d", (int)s);
        FZ_CHECK(gs_se2_planner_progress(p, &pr) == GS_OK, "progress");
        FZ_CHECK(pr.work_cap == pr0.work_cap, "cap changed");
        FZ_CHECK(pr.work_used <= pr.work_cap + GS_SE2_STEP_UNITS_MAX - 1u, "work %u beyond the cap %u", (unsigned)pr.work_used, (unsigned)pr.work_cap);
        FZ_CHECK(pr.stage >= GS_SE2_STAGE_SETUP && pr.stage <= GS_SE2_STAGE_DONE, "stage %d", (int)pr.stage);
        if (budget == 0u) {
            FZ_CHECK(pr.work_used == pr0.work_used, "budget 0 did work");
            FZ_CHECK(last == GS_PENDING ? s == GS_ERR_RANGE : s == last, "budget 0: %d", (int)s);
            continue;
        }
        FZ_CHECK((uint64_t)(pr.work_used - pr0.work_used) <= (uint64_t)budget + GS_SE2_STEP_UNITS_MAX - 1u, "resume(%u) spent %u", (unsigned)budget,
                 (unsigned)(pr.work_used - pr0.work_used));
        if (last != GS_PENDING) {
            FZ_CHECK(s == last && pr.work_used == pr0.work_used, "final status %d changed to %d", (int)last, (int)s);
            break;
        }
        if (s == GS_PENDING) {
            FZ_CHECK(pr.work_used < pr.work_cap, "pending with the cap spent");
            FZ_CHECK(pr.stage != GS_SE2_STAGE_DONE, "pending in stage DONE");
        } else {
            FZ_CHECK(s != GS_ERR_WORK_CAP || pr.work_used >= pr.work_cap, "GS_ERR_WORK_CAP at %u of %u", (unsigned)pr.work_used, (unsigned)pr.work_cap);
            last = s;
        }
        memset(&out, (int)fz_u8(f), sizeof out);
        fz_guard(&g, &out, sizeof out);
        r = gs_se2_planner_result(p, &out);
        FZ_CHECK(r == s, "result %d vs status %d", (int)r, (int)s);
        if (r != GS_OK) { FZ_UNTOUCHED(&g, r); }
        pr0 = pr;
        FZ_CHECK(calls <= pr.work_cap + 2u, "more resumes than work units");
    }
    if (last == GS_OK) {
        FZ_CHECK(gs_se2_planner_result(p, &out) == GS_OK, "result of a GS_OK plan");
        check_plan(&req, &out);
    }
    /* the one-shot plan (the same work: only when it is cheap enough to run twice) */
    if (pr0.work_used <= 4000u) {
        memset(&out1, 0x33, sizeof out1);
        fz_guard(&g, &out1, sizeof out1);
        one = gs_se2_plan(&p1, &req, &out1);
        FZ_CHECK(one == last, "one-shot %d vs resumable %d", (int)one, (int)last);
        if (one == GS_OK) { FZ_CHECK(same_out(&out, &out1), "one-shot plan differs"); }
        else { FZ_UNTOUCHED(&g, one); }
    }
    FZ_CHECK(gs_se2_planner_begin(0, &req) == GS_ERR_NULL, "begin NULL");
    FZ_CHECK(gs_se2_planner_resume(0, 1u) == GS_ERR_NULL, "resume NULL");
}

static void reach_case(fz_t *f)
{
    const gs_real_t theta = (fz_u8(f) & 1u) ? fz_real(f) : (gs_real_t)((double)(int16_t)fz_u16(f) / 32767.0 * 10.0);
    const int32_t k = (fz_u8(f) & 1u) ? fz_i32(f) : (int32_t)(fz_u8(f) % 16u) - 1;
    const uint32_t n = (fz_u8(f) & 1u) ? fz_u32(f) : (uint32_t)(fz_u16(f) % 1100u);
    const uint32_t ng = (n < 256u) ? n : 256u;
    fz_guard_t gz, gr;
    gs_status_t s;
    uint32_t i;
    memset(zb, (int)fz_u8(f), sizeof zb);
    memset(rb, (int)fz_u8(f), sizeof rb);
    fz_guard(&gz, zb, ng * sizeof *zb);
    fz_guard(&gr, rb, ng * sizeof *rb);
    s = gs_se2_reach_ratio(theta, k, n, zb, rb);
    FZ_STATUS(s);
    if (s != GS_OK) { FZ_UNTOUCHED(&gz, s); FZ_UNTOUCHED(&gr, s); return; }
    FZ_CHECK(n >= 2u && n <= RMAX, "GS_OK for n = %u", (unsigned)n);
    for (i = 0u; i < n; ++i) {
        FZ_CHECK(fz_finite(zb[i]) && fz_finite(rb[i]) && rb[i] >= 0, "reach point %u: z %g ratio %g", (unsigned)i, (double)zb[i], (double)rb[i]);
        FZ_CHECK(zb[i] >= GS_SE2_Z_MIN * (1 - 4 * FZ_EPS) && zb[i] <= GS_SE2_Z_MAX * (1 + 4 * FZ_EPS), "z %g", (double)zb[i]);
    }
    FZ_CHECK(gs_se2_reach_ratio(theta, k, n, 0, rb) == GS_ERR_NULL, "reach NULL");
}

static void unit_case(fz_t *f)
{
    gs_real_t l0[3];
    gs_se2_state_t st;
    fz_guard_t g;
    gs_status_t s;
    gs_real_t t;
    fz_reals(f, l0, 3);
    t = (fz_u8(f) & 1u) ? fz_real(f) : (gs_real_t)((double)fz_u16(f) / 65535.0 * 1000.0);
    fill_state(f, &st);
    fz_guard(&g, &st, sizeof st);
    s = gs_se2_unit_eval(l0, t, &st);
    FZ_STATUS(s);
    if (s != GS_OK) { FZ_UNTOUCHED(&g, s); return; }
    check_state(&st);
    FZ_CHECK(st.v == 1, "unit speed v = %g", (double)st.v);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    const uint8_t which = fz_u8(&f) % 6u;
    if (which < 3u) { motion_case(&f, (int)which); }
    else if (which == 3u) { planner_case(&f); }
    else if (which == 4u) { reach_case(&f); }
    else { unit_case(&f); }
    return 0;
}
