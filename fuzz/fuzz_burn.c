/* burn.h: gs_burn_design and gs_burn_plan on fuzzed bounds (raw, special, or on a log scale
 * inside their domains), then gs_burn_eval and gs_burn_warp at fuzzed times, on the designed
 * burns and on burns with fuzzed fields. Invariants: a known status; every output
 * untouched on error (byte copies); GS_ERR_NULL for NULL outputs; and
 *  - a GS_OK burn (design, plan) is one burn_check accepts: finite, 0 <= t_r <= t_b / 2,
 *    t_b <= GS_BURN_T_MAX, g_max = 1 / (t_b - t_r) (0 when t_b = 0); the design's t_b >= t_min
 *    and its bounds of burn.h: g_max H <= u_lim and (g_max / t_r) H + g_max^2 D <= du_lim
 *    (rounding allowance; with H > 0);
 *  - plan: 2 t_b < T, scale = T / (T - t_b) >= 1 bit for bit, the burn designed for H0 s,
 *    D0 s^2 within those bounds;
 *  - eval (GS_OK only on a valid burn and a finite t): r in [0, 1], g in [0, g_max],
 *    sigma in [0, t_b / 2]; on a grid of [0, t_b]: r and sigma non-decreasing, r Lipschitz
 *    with g_max and sigma with 1, r(0) = sigma(0) = 0, r(t_b) = 1, sigma(t_b) = t_b / 2 and
 *    the symmetry r(t_b - t) = 1 - r(t) (rounding allowances);
 *  - warp (GS_OK only with T >= 2 t_b): r in [0, 1], |g| <= g_max (g >= 0 on the spin-up,
 *    <= 0 on the spin-down, 0 on the coast), sigma in [0, T - t_b]; equal to the eval bit for
 *    bit on the spin-up, sigma(T - t) = T - t_b - sigma(t) on the spin-down, sigma Lipschitz
 *    with 1 and non-decreasing over a grid of [0, T]. */
#include "fuzz_common.h"

#include "geoslew/burn.h"

#ifdef GS_REAL_DOUBLE
#define BU_TOL 1e-12
#else
#define BU_TOL 1e-5
#endif

static gs_real_t arg_log(fz_t *f, double lo, double hi) { return fz_real_log(f, 0x50u, 0x58u, lo, hi); }

/* the fields of a burn as burn_check accepts them */
static int burn_valid(const gs_burn_t *b)
{
    if (!fz_finite(b->t_b) || !fz_finite(b->t_r) || !fz_finite(b->g_max)) { return 0; }
    if (b->t_b < 0 || b->t_b > GS_BURN_T_MAX || b->t_r < 0 || b->t_r > GS_R(0.5) * b->t_b || b->g_max < 0) { return 0; }
    if (b->t_b > 0 && !(b->g_max > 0)) { return 0; }
    return 1;
}

static void check_burn_shape(const gs_burn_t *b)
{
    FZ_CHECK(burn_valid(b), "GS_OK burn t_b %a t_r %a g_max %a not valid", (double)b->t_b, (double)b->t_r, (double)b->g_max);
    if (b->t_b > 0) {
        FZ_CHECK(b->g_max == GS_R(1.0) / (b->t_b - b->t_r), "g_max %a != 1 / (t_b - t_r)", (double)b->g_max);
    } else {
        FZ_CHECK(b->g_max == 0 && b->t_r == 0, "zero burn with g_max %g t_r %g", (double)b->g_max, (double)b->t_r);
    }
}

/* the torque and torque-rate bounds of burn.h for a momentum bound H and turning bound D */
static void check_bounds(const gs_burn_t *b, double H, double D, double u_lim, double du_lim, const char *what)
{
    const double gm = (double)b->g_max;
    if (!(H > 0)) { return; }
    /* (+ FZ_TINY: limits and momenta below the normal range, where every product is a
     * subnormal with an absolute rounding; 1e-36 N m (/s) in float, 1e-300 in double) */
    FZ_CHECK(gm * H <= u_lim * (1.0 + 8 * BU_TOL) + FZ_TINY, "%s: g_max H = %.9g > u_lim %.9g (H %a D %a)", what, gm * H, u_lim, H, D);
    FZ_CHECK(b->t_r > 0, "%s: t_r = 0 with H %g", what, H);
    {
        /* in long double: g_max / t_r overflows double for the double build's short burns */
        const double rate = (double)((long double)gm / (long double)b->t_r * (long double)H + (long double)gm * gm * D);
        FZ_CHECK(rate <= du_lim * (1.0 + 8 * BU_TOL) + FZ_TINY, "%s: rate bound %.9g > du_lim %.9g (H %a D %a u %a du %a; t_b %a t_r %a)",
                 what, rate, du_lim, H, D, u_lim, du_lim, (double)b->t_b, (double)b->t_r);
    }
}

/* eval over a grid of [0, t_b] and its symmetry */
static void check_eval_grid(const gs_burn_t *b, uint32_t n)
{
    const double tb = b->t_b, gm = b->g_max;
    const double tol = 64 * FZ_EPS;
    double pr = 0, ps = 0, pt = 0;
    uint32_t k;
    for (k = 0; k <= n; ++k) {
        const gs_real_t t = (k == n) ? b->t_b : (gs_real_t)(tb * ((double)k / (double)n));
        gs_real_t r, g, s, r2, g2, s2;
        FZ_CHECK(gs_burn_eval(b, t, &r, &g, &s) == GS_OK, "eval on the grid");
        FZ_CHECK(gs_burn_eval(b, (gs_real_t)(tb - (double)t), &r2, &g2, &s2) == GS_OK, "eval mirrored");
        if (tb > 0) {
            /* r(t_b - t) = 1 - r(t): the rounding of t_b - t moves r by g_max ulps of t_b */
            FZ_CHECK(fabs((double)r2 - (1.0 - (double)r)) <= tol + 4 * FZ_EPS * gm * tb, "symmetry r %.9g r' %.9g at t %a (t_b %a t_r %a g_max %a)", (double)r, (double)r2, (double)t, tb, (double)b->t_r, gm);
            FZ_CHECK(fabs((double)g2 - (double)g) <= tol * gm + 4 * FZ_EPS * gm / ((double)b->t_r > 0 ? (double)b->t_r : 1) * tb + FZ_TINY,
                     "symmetry g %.9g g' %.9g", (double)g, (double)g2);
        }
        if (k == 0) {
            FZ_CHECK(tb == 0 ? (r == 1 && g == 0 && s == 0) : (r == 0 && g == 0 && s == 0), "eval at 0: r %g g %g sigma %g", (double)r, (double)g, (double)s);
        } else {
            const double dt = (double)t - pt;
            FZ_CHECK((double)r >= pr - tol && (double)s >= ps - tol * tb - FZ_TINY, "r or sigma decreasing at t %a: r %a -> %a, sigma %a -> %a (t_b %a t_r %a g_max %a)", (double)t, pr, (double)r, ps,
                     (double)s, tb, (double)b->t_r, gm);
            FZ_CHECK((double)r - pr <= gm * dt * (1.0 + 1e-4) + tol, "r jumps %.9g over %.9g s (g_max %.9g)", (double)r - pr, dt, gm);
            FZ_CHECK((double)s - ps <= dt * (1.0 + 1e-4) + tol * tb + FZ_TINY, "sigma jumps %.9g over %.9g s", (double)s - ps, dt);
        }
        if (k == n && tb > 0) {
            FZ_CHECK(fabs((double)r - 1.0) <= tol && g == 0 && fabs((double)s - 0.5 * tb) <= FZ_DENORM,
                     "eval at t_b: r %.9g g %.9g sigma %.9g (t %a t_b %a t_r %a g_max %a)", (double)r, (double)g, (double)s, (double)t, tb,
                     (double)b->t_r, gm);
        }
        pr = r; ps = s; pt = t;
    }
}

static void fuzz_eval(const gs_burn_t *b, int valid, gs_real_t t, fz_t *f)
{
    gs_real_t r = fz_real(f), g = fz_real(f), s = fz_real(f);
    fz_guard_t gr, gg, gs;
    gs_status_t st;
    fz_guard(&gr, &r, sizeof r); fz_guard(&gg, &g, sizeof g); fz_guard(&gs, &s, sizeof s);
    st = gs_burn_eval(b, t, &r, &g, &s);
    FZ_STATUS(st);
    if (st != GS_OK) {
        FZ_UNTOUCHED(&gr, st); FZ_UNTOUCHED(&gg, st); FZ_UNTOUCHED(&gs, st);
        FZ_CHECK(!(valid && fz_finite(t)), "eval %d on a valid burn, t %g", (int)st, (double)t);
        return;
    }
    FZ_CHECK(valid && fz_finite(t), "eval GS_OK on an invalid burn or t %g", (double)t);
    FZ_CHECK(fz_finite(r) && fz_finite(g) && fz_finite(s), "eval non-finite");
    FZ_CHECK(r >= 0 && r <= 1 && g >= 0 && (double)g <= (double)b->g_max * (1.0 + 16 * FZ_EPS) && s >= 0 && s <= GS_R(0.5) * b->t_b,
             "eval r %g g %g (g_max %g) sigma %g (t_b %g)", (double)r, (double)g, (double)b->g_max, (double)s, (double)b->t_b);
}

static void fuzz_warp(const gs_burn_t *b, int valid, gs_real_t T, gs_real_t t, fz_t *f)
{
    gs_real_t r = fz_real(f), g = fz_real(f), s = fz_real(f);
    fz_guard_t gr, gg, gs;
    gs_status_t st;
    fz_guard(&gr, &r, sizeof r); fz_guard(&gg, &g, sizeof g); fz_guard(&gs, &s, sizeof s);
    st = gs_burn_warp(b, T, t, &r, &g, &s);
    FZ_STATUS(st);
    if (st != GS_OK) {
        FZ_UNTOUCHED(&gr, st); FZ_UNTOUCHED(&gg, st); FZ_UNTOUCHED(&gs, st);
        if (valid && fz_finite(t) && fz_finite(T)) { FZ_CHECK(st == GS_ERR_TIME && !(T >= 2 * b->t_b), "warp %d", (int)st); }
        return;
    }
    FZ_CHECK(valid && fz_finite(t) && fz_finite(T) && T >= 2 * b->t_b, "warp GS_OK on T %g t %g", (double)T, (double)t);
    FZ_CHECK(fz_finite(r) && fz_finite(g) && fz_finite(s), "warp non-finite");
    FZ_CHECK(r >= 0 && r <= 1 && fabs((double)g) <= (double)b->g_max * (1.0 + 16 * FZ_EPS), "warp r %g g %g", (double)r, (double)g);
    FZ_CHECK((double)s >= -64 * FZ_EPS * (double)T && (double)s <= ((double)T - (double)b->t_b) * (1.0 + 64 * FZ_EPS),
             "warp sigma %.9g outside [0, T - t_b = %.9g]", (double)s, (double)T - (double)b->t_b);
    {
        const gs_real_t tc = (t < 0) ? 0 : ((t > T) ? T : t);
        if (tc < b->t_b) {
            gs_real_t r2, g2, s2;
            FZ_CHECK(gs_burn_eval(b, tc, &r2, &g2, &s2) == GS_OK && r2 == r && g2 == g && s2 == s, "warp on the spin-up differs from eval");
        } else if (tc > T - b->t_b) {
            gs_real_t r2, g2, s2;
            FZ_CHECK(g <= 0, "spin-down with g %g", (double)g);
            FZ_CHECK(gs_burn_eval(b, T - tc, &r2, &g2, &s2) == GS_OK && r2 == r && g2 == -g && s == (T - b->t_b) - s2,
                     "warp on the spin-down is not the mirrored eval");
        } else {
            FZ_CHECK(r == 1 && g == 0, "coast with r %g g %g", (double)r, (double)g);
        }
    }
}

static void warp_grid(const gs_burn_t *b, gs_real_t T, uint32_t n)
{
    double ps = 0, pt = 0;
    uint32_t k;
    const double tol = 64 * FZ_EPS * (double)T + FZ_TINY;
    for (k = 0; k <= n; ++k) {
        const gs_real_t t = (k == n) ? T : (gs_real_t)((double)T * ((double)k / (double)n));
        gs_real_t r, g, s;
        const gs_status_t st = gs_burn_warp(b, T, t, &r, &g, &s);
        FZ_CHECK(st == GS_OK, "warp on the grid: %d (T %a t %a t_b %a t_r %a g_max %a)", (int)st, (double)T, (double)t, (double)b->t_b,
                 (double)b->t_r, (double)b->g_max);
        if (k > 0) {
            FZ_CHECK((double)s >= ps - tol && (double)s - ps <= ((double)t - pt) * (1.0 + 1e-4) + tol,
                     "warp sigma %.9g -> %.9g over %.9g s", ps, (double)s, (double)t - pt);
        } else {
            FZ_CHECK(s == 0, "warp sigma(0) = %g", (double)s);
        }
        if (k == n) { FZ_CHECK(fabs((double)s - ((double)T - (double)b->t_b)) <= tol, "sigma(T) %.9g vs T - t_b", (double)s); }
        ps = s; pt = t;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_burn_t b, b0;
    gs_real_t scale, sc0, T;
    fz_guard_t g;
    gs_status_t s;
    int valid = 0;
    const uint8_t which = fz_u8(&f);
    const gs_real_t H = arg_log(&f, 1e-8, 1e2), D = arg_log(&f, 1e-12, 1e2);
    const gs_real_t u = arg_log(&f, 1e-6, 10.0), du = arg_log(&f, 1e-6, 100.0);
    memset(&b, (int)fz_u8(&f), sizeof b);
    scale = fz_real(&f);
    if ((which & 3u) == 0u) {
        /* a fuzzed burn */
        b.t_b = fz_real(&f); b.t_r = fz_real(&f); b.g_max = fz_real(&f);
        if (fz_u8(&f) & 1u) { b.g_max = (b.t_b > 0) ? GS_R(1.0) / (b.t_b - b.t_r) : 0; }
        valid = burn_valid(&b);
        T = (fz_u8(&f) & 1u) ? (gs_real_t)(2.0 * (double)b.t_b * (1.0 + (double)fz_u8(&f) / 16.0)) : fz_real(&f);
    } else if ((which & 3u) == 1u) {
        const gs_real_t t_min = (fz_u8(&f) & 1u) ? fz_real(&f) : 0;
        b0 = b;
        s = gs_burn_design(H, D, u, du, t_min, &b);
        FZ_STATUS(s);
        FZ_CHECK(gs_burn_design(H, D, u, du, t_min, 0) == GS_ERR_NULL, "design NULL");
        if (s != GS_OK) {
            FZ_CHECK(memcmp(&b, &b0, sizeof b) == 0, "design wrote the burn on error %d", (int)s);
            return 0;
        }
        check_burn_shape(&b);
        FZ_CHECK(b.t_b >= t_min && b.t_b <= GS_BURN_T_MAX, "t_b %g (t_min %g)", (double)b.t_b, (double)t_min);
        check_bounds(&b, H, D, u, du, "design");
        valid = 1;
        T = (gs_real_t)(2.0 * (double)b.t_b * (1.0 + (double)fz_u8(&f) / 16.0));
    } else {
        T = arg_log(&f, 1e-3, (double)GS_BURN_T_MAX);
        b0 = b;
        sc0 = scale;
        fz_guard(&g, &scale, sizeof scale);
        s = gs_burn_plan(H, D, T, u, du, &b, &scale);
        FZ_STATUS(s);
        FZ_CHECK(gs_burn_plan(H, D, T, u, du, 0, &sc0) == GS_ERR_NULL && gs_burn_plan(H, D, T, u, du, &b0, 0) == GS_ERR_NULL, "plan NULL");
        if (s != GS_OK) {
            FZ_CHECK(memcmp(&b, &b0, sizeof b) == 0, "plan wrote the burn on error %d", (int)s);
            FZ_UNTOUCHED(&g, s);
            return 0;
        }
        check_burn_shape(&b);
        FZ_CHECK(2 * b.t_b < T, "plan: 2 t_b %g >= T %g", (double)(2 * b.t_b), (double)T);
        FZ_CHECK(fz_finite(scale) && scale >= 1 && scale == T / (T - b.t_b), "scale %a vs T / (T - t_b) %a", (double)scale,
                 (double)(T / (T - b.t_b)));
        {
            /* the bounds the plan designs for, H0 s and D0 s^2 in gs_real_t (a subnormal H0 s
             * rounds by up to half of its value) */
            const gs_real_t Hs = H * scale, Ds = D * scale * scale;
            check_bounds(&b, (double)Hs, (double)Ds, u, du, "plan");
        }
        valid = 1;
    }
    FZ_CHECK(gs_burn_eval(&b, 0, 0, &scale, &scale) == GS_ERR_NULL && gs_burn_eval(0, 0, &scale, &sc0, &T) == GS_ERR_NULL, "eval NULL");
    FZ_CHECK(gs_burn_warp(&b, T, 0, &scale, 0, &sc0) == GS_ERR_NULL && gs_burn_warp(0, T, 0, &scale, &sc0, &T) == GS_ERR_NULL, "warp NULL");
    /* the shape's identities (symmetry, r(t_b) = 1) need g_max = 1 / (t_b - t_r): a fuzzed
     * burn that burn_check accepts with another g_max is checked for ranges only */
    if (valid && (b.t_b > 0 ? b.g_max == GS_R(1.0) / (b.t_b - b.t_r) : (b.g_max == 0 && b.t_r == 0))) {
        check_eval_grid(&b, 8u + (uint32_t)(fz_u8(&f) % 56u));
        if (fz_finite(T) && T >= 2 * b.t_b) { warp_grid(&b, T, 8u + (uint32_t)(fz_u8(&f) % 56u)); }
    }
    while (fz_more(&f)) {
        const uint8_t op = fz_u8(&f);
        gs_real_t t;
        if (op & 1u) {
            const double span = (op & 2u) ? (double)b.t_b : (double)T;
            t = (gs_real_t)(span * (double)(int16_t)fz_u16(&f) / 16384.0);
        } else {
            t = fz_real(&f);
        }
        if (op & 4u) { fuzz_eval(&b, valid, t, &f); } else { fuzz_warp(&b, valid, T, t, &f); }
    }
    return 0;
}
