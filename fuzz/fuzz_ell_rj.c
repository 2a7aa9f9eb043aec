/* elliptic.h, the resumable Carlson RJ: gs_ell_rj_start / gs_ell_rj_next / gs_ell_rj_end on
 * fuzzed arguments (raw, special, or on a log scale inside the documented domain) and deltas
 * (the product gs_ell_rj computes, the exact one, or anything), run with fuzzed step counts
 * (0, negative, small, huge), a copy of the run taken mid-way and finished in one call, and
 * runs whose fields were fuzzed (started or not). Invariants: a known status (GS_PENDING only
 * from gs_ell_rj_next); on error the run (start, and next with steps < 1) and every output
 * untouched (byte copies); and
 *  - start: the status of the one-shot gs_ell_rj_delta on the same arguments when either is
 *    an error of validation; GS_OK leaves state 1, n = 0;
 *  - next: GS_PENDING after exactly `steps` duplication steps (state 1), GS_OK after at most
 *    `steps` (state 2, and at once again), an error leaves state 0; n never above
 *    GS_ELL_DUP_MAX, so at most GS_ELL_DUP_MAX GS_PENDING in a run; a finished run's status
 *    never changes; steps < 1 is GS_ERR_RANGE;
 *  - end: GS_ERR_NOT_INIT unless converged; GS_OK finite and > 0;
 *  - the resumable result equals the one-shot gs_ell_rj_delta bit for bit (the same status),
 *    whatever the split, the mid-way copy's too, and gs_ell_rj when delta is its product
 *    (GS_OK together, then the same bits);
 *  - a run with fuzzed fields (and state 1 or 2): any known status, never UB, bounded. */
#include "fuzz_common.h"

#include "geoslew/elliptic.h"

static gs_real_t arg_in(fz_t *f, double lo, double hi) { return fz_real_log(f, 0x40u, 0x48u, lo, hi); }

static int32_t steps_of(fz_t *f)
{
    const uint8_t m = fz_u8(f);
    switch (m & 7u) {
    case 0: return 0;
    case 1: return -(int32_t)(m >> 3);
    case 2: return INT32_MAX;
    case 3: return INT32_MIN;
    case 4: return GS_ELL_DUP_MAX;
    default: return 1 + (int32_t)(m >> 5);   /* 1..8 */
    }
}

static int status_final(gs_status_t s) { return s != GS_PENDING; }

/* run s to its end with the step counts from f; returns the final status and the result */
static gs_status_t run(gs_ell_rj_run_t *s, fz_t *f, gs_ell_rj_run_t *copy, int *copied, gs_real_t *out)
{
    gs_status_t st = GS_PENDING;
    uint32_t pend = 0;
    while (st == GS_PENDING) {
        const int32_t k = steps_of(f);
        const gs_ell_rj_run_t before = *s;
        if (copied != 0 && !*copied && (fz_u8(f) & 3u) == 0u) { *copy = *s; *copied = 1; }
        st = gs_ell_rj_next(s, k);
        FZ_CHECK(fz_status_known(st, 1) && (st == GS_OK || st == GS_PENDING || st < 0), "next status %d", (int)st);
        FZ_CHECK(s->n >= 0 && s->n <= GS_ELL_DUP_MAX, "n %d", (int)s->n);
        if (k < 1) {
            FZ_CHECK(st == GS_ERR_RANGE && memcmp(&before, s, sizeof before) == 0, "steps %d: status %d, run changed", (int)k, (int)st);
            st = GS_PENDING;   /* not a final status: go on */
            if (!fz_more(f)) {
                st = gs_ell_rj_next(s, GS_ELL_DUP_MAX);
            }
            continue;
        }
        if (st == GS_PENDING) {
            FZ_CHECK(s->state == 1 && s->n - before.n == k, "PENDING after %d steps of %d (state %d)", (int)(s->n - before.n), (int)k,
                     (int)s->state);
            FZ_CHECK(++pend <= (uint32_t)GS_ELL_DUP_MAX, "more than GS_ELL_DUP_MAX PENDING");
            if (!fz_more(f)) { st = gs_ell_rj_next(s, INT32_MAX); FZ_CHECK(status_final(st), "INT32_MAX steps still PENDING"); }
        } else if (st == GS_OK) {
            FZ_CHECK(s->state == 2 && s->n - before.n <= k, "GS_OK with state %d after %d steps of %d", (int)s->state,
                     (int)(s->n - before.n), (int)k);
        } else {
            FZ_CHECK(s->state == 0, "error %d with state %d", (int)st, (int)s->state);
        }
    }
    /* a final status does not change */
    {
        const gs_ell_rj_run_t fin = *s;
        const gs_status_t again = gs_ell_rj_next(s, 1 + (int32_t)(fz_u8(f) % 8u));
        FZ_CHECK(st == GS_OK ? again == GS_OK : again == GS_ERR_NOT_INIT, "final %d then %d", (int)st, (int)again);
        FZ_CHECK(memcmp(&fin, s, sizeof fin) == 0, "a finished run changed");
    }
    {
        fz_guard_t g;
        gs_status_t se;
        *out = fz_real(f);
        fz_guard(&g, out, sizeof *out);
        se = gs_ell_rj_end(s, out);
        FZ_STATUS(se);
        if (st != GS_OK) {
            FZ_CHECK(se == GS_ERR_NOT_INIT, "end on a failed run: %d", (int)se);
        }
        if (se == GS_OK) {
            FZ_CHECK(fz_finite(*out) && *out > 0, "RJ = %g", (double)*out);
        } else {
            FZ_UNTOUCHED(&g, se);
        }
        return (st == GS_OK) ? se : st;
    }
}

static void fuzz_garbage(fz_t *f)
{
    gs_ell_rj_run_t s;
    gs_real_t out = 0;
    fz_guard_t g;
    gs_status_t st;
    int i;
    memset(&s, (int)fz_u8(f), sizeof s);
    s.x = fz_real(f); s.y = fz_real(f); s.z = fz_real(f); s.p = fz_real(f);
    s.a = fz_real(f); s.q = fz_real(f); s.f = fz_real(f); s.sum = fz_real(f); s.delta = fz_real(f);
    s.n = fz_i32(f);
    s.state = (int32_t)(fz_u8(f) % 4u);
    if (s.state == 3) { s.state = fz_i32(f); }
    for (i = 0; i < 4 && fz_more(f); ++i) {
        st = gs_ell_rj_next(&s, steps_of(f));
        FZ_CHECK(fz_status_known(st, 1), "garbage next status %d", (int)st);
    }
    fz_guard(&g, &out, sizeof out);
    st = gs_ell_rj_end(&s, &out);
    FZ_STATUS(st);
    if (st == GS_OK) { FZ_CHECK(fz_finite(out), "garbage end GS_OK non-finite"); } else { FZ_UNTOUCHED(&g, st); }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    const double lo = (double)GS_ELL_ARG_MIN, hi = (double)GS_ELL_ARG_MAX;
    gs_ell_rj_run_t s, s0, copy;
    gs_real_t x, y, z, p, delta, out = 0, one = 0, cp = 0;
    gs_status_t st, s1, sr;
    int copied = 0;
    const uint8_t mode = fz_u8(&f);
    if ((mode & 7u) == 7u) { fuzz_garbage(&f); return 0; }
    x = arg_in(&f, lo, hi); y = arg_in(&f, lo, hi); z = arg_in(&f, lo, hi); p = arg_in(&f, lo, hi);
    if (mode & 8u) { y = x; }
    if (mode & 16u) { p = z; }
    switch ((mode >> 5) & 3u) {
    case 0: delta = (p - x) * (p - y) * (p - z); break;   /* the product gs_ell_rj forms */
    case 1: {
        const long double dl = ((long double)p - x) * ((long double)p - y) * ((long double)p - z);
        delta = (fabsl(dl) < (long double)FZ_REAL_MAX) ? (gs_real_t)dl : fz_real(&f);
        break;
    }
    default: delta = fz_real(&f); break;
    }
    memset(&s, (int)fz_u8(&f), sizeof s);
    s0 = s;
    st = gs_ell_rj_start(&s, x, y, z, p, delta);
    FZ_STATUS(st);
    FZ_CHECK(gs_ell_rj_start(0, x, y, z, p, delta) == GS_ERR_NULL, "start NULL");
    FZ_CHECK(gs_ell_rj_next(0, 1) == GS_ERR_NULL && gs_ell_rj_end(0, &out) == GS_ERR_NULL, "next / end NULL");
    {
        fz_guard_t g;
        one = fz_real(&f);
        fz_guard(&g, &one, sizeof one);
        s1 = gs_ell_rj_delta(x, y, z, p, delta, &one);
        FZ_STATUS(s1);
        if (s1 != GS_OK) { FZ_UNTOUCHED(&g, s1); }
        FZ_CHECK(gs_ell_rj_delta(x, y, z, p, delta, 0) == GS_ERR_NULL, "rj_delta NULL");
    }
    if (st != GS_OK) {
        FZ_CHECK(memcmp(&s, &s0, sizeof s) == 0, "start wrote the run on error %d", (int)st);
        FZ_CHECK(s1 == st, "start %d, one-shot rj_delta %d", (int)st, (int)s1);
        return 0;
    }
    FZ_CHECK(s.state == 1 && s.n == 0, "started with state %d n %d", (int)s.state, (int)s.n);
    {
        gs_real_t o2 = 0;
        FZ_CHECK(gs_ell_rj_end(&s, &o2) == GS_ERR_NOT_INIT && o2 == 0, "end before the duplication");
    }
    sr = run(&s, &f, &copy, &copied, &out);
    FZ_CHECK(sr == s1, "resumable %d, one-shot rj_delta %d", (int)sr, (int)s1);
    if (sr == GS_OK) {
        FZ_CHECK(memcmp(&out, &one, sizeof out) == 0, "resumable RJ %a, one-shot %a", (double)out, (double)one);
    }
    if (copied) {
        /* the copy finished in one call (or a fuzzed split) gives the same */
        const gs_status_t sc = run(&copy, &f, 0, 0, &cp);
        FZ_CHECK(sc == sr, "copy %d, original %d", (int)sc, (int)sr);
        if (sc == GS_OK) { FZ_CHECK(memcmp(&cp, &out, sizeof cp) == 0, "copy RJ %a, original %a", (double)cp, (double)out); }
    }
    if (((mode >> 5) & 3u) == 0u) {
        /* gs_ell_rj forms this delta itself: GS_OK together, then the same bits */
        gs_real_t r = 0;
        const gs_status_t sj = gs_ell_rj(x, y, z, p, &r);
        FZ_STATUS(sj);
        FZ_CHECK((sj == GS_OK) == (sr == GS_OK), "gs_ell_rj %d, resumable %d", (int)sj, (int)sr);
        if (sj == GS_OK) { FZ_CHECK(memcmp(&r, &out, sizeof r) == 0, "gs_ell_rj %a, resumable %a", (double)r, (double)out); }
    }
    return 0;
}
