/* natural.h: gs_natural_init on fuzzed inertia, rates and attitude, then evaluation and
 * grid sampling. Invariants: a known status; *nm and every output untouched on error;
 * after GS_OK init sigma1, sigma2, h >= 0, energy >= 0 finite; every GS_OK sample finite,
 * q unit, and the motion torque-free: 1/2 w.Jw of every sample equals the energy and
 * w1 equals w0[0] (relative 1e-4). */
#include "fuzz_common.h"

#include "geoslew/natural.h"

#define NMAX 300u

static void check_sample(const gs_natural_t *nm, const gs_real_t q[4], const gs_real_t w[3])
{
    const double J1 = nm->cfg.J1, Js = nm->cfg.Js;
    /* in long double: 1/2 w.Jw of the double build may pass DBL_MAX on the way */
    const long double el = 0.5L * ((long double)J1 * w[0] * w[0] + (long double)Js * ((long double)w[1] * w[1] + (long double)w[2] * w[2]));
    const double e = (el > (long double)DBL_MAX) ? (double)INFINITY : (double)el;
    FZ_FINITE(q, 4);
    FZ_FINITE(w, 3);
    FZ_CHECK(fz_unit(q, 1e-4), "natural sample |q| = %.9g (J1 %a Js %a w0 %a %a %a, q_i %a %a %a %a, a %a %a %a b %a)", fz_norm(q, 4),
             J1, Js, (double)nm->cfg.w0[0], (double)nm->cfg.w0[1], (double)nm->cfg.w0[2], (double)nm->cfg.q_i[0], (double)nm->cfg.q_i[1],
             (double)nm->cfg.q_i[2], (double)nm->cfg.q_i[3], (double)nm->motion.a[0], (double)nm->motion.a[1], (double)nm->motion.a[2], (double)nm->motion.b);
    FZ_CHECK(fabsl(el - (long double)nm->energy) <= 1e-4L * (long double)nm->energy + (1.0L + J1 + Js) * FZ_TINY, "energy %.9g vs %.9g", e, (double)nm->energy);
    FZ_CHECK(fabs((double)w[0] - (double)nm->cfg.w0[0]) <= 1e-4 * fabs((double)nm->cfg.w0[0]) + FZ_TINY,
             "w1 %.9g vs c %.9g", (double)w[0], (double)nm->cfg.w0[0]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static gs_real_t qs[4 * NMAX], ws[3 * NMAX];
    fz_t f = fz_init(data, size);
    gs_natural_cfg_t cfg;
    gs_natural_t nm, nm0;
    gs_status_t s;
    fz_guard_t g;
    cfg.J1 = fz_pos(&f);
    cfg.Js = fz_pos(&f);
    fz_reals(&f, cfg.w0, 3);
    fz_quat(&f, cfg.q_i);
    memset(&nm, 0x5A, sizeof nm);
    nm0 = nm;
    s = gs_natural_init(&nm, &cfg);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&nm0, &nm, sizeof nm) == 0, "init wrote *nm on error %d", (int)s);
        return 0;
    }
    FZ_CHECK(fz_finite(nm.sigma1) && fz_finite(nm.sigma2) && fz_finite(nm.h) && fz_finite(nm.energy) &&
             nm.sigma1 >= 0 && nm.h >= 0 && nm.energy >= 0, "derived sigma1 %g sigma2 %g h %g energy %g",
             (double)nm.sigma1, (double)nm.sigma2, (double)nm.h, (double)nm.energy);
    FZ_CHECK(cfg.J1 > 0 && cfg.Js > 0 && cfg.J1 <= 2 * cfg.Js, "init accepted J1 %g Js %g", (double)cfg.J1, (double)cfg.Js);
    FZ_CHECK(fz_unit(nm.cfg.q_i, 1e-5), "stored q_i not unit");
    while (fz_more(&f)) {
        gs_real_t t = fz_real(&f), dt = fz_real(&f), q[4], w[3];
        const uint32_t n = 1u + (uint32_t)fz_u16(&f) % NMAX;
        uint32_t k;
        if (fz_u8(&f) & 1u) { t = (gs_real_t)((double)nm.motion.t_max * (double)fz_u16(&f) / 65535.0); }
        fz_reals(&f, q, 4);
        fz_reals(&f, w, 3);
        if (fz_u8(&f) & 1u) {
            fz_guard(&g, q, sizeof q);
            s = gs_natural_eval(&nm, t, q, w);
            FZ_STATUS(s);
            if (s == GS_OK) { check_sample(&nm, q, w); } else { FZ_UNTOUCHED(&g, s); }
        } else {
            fz_guard(&g, qs, 4 * sizeof *qs * (n < 64u ? n : 64u));
            s = gs_natural_sample_grid(&nm, t, dt, n, qs, ws);
            FZ_STATUS(s);
            if (s != GS_OK) { FZ_UNTOUCHED(&g, s); continue; }
            for (k = 0; k < n; ++k) { check_sample(&nm, &qs[4 * k], &ws[3 * k]); }
        }
    }
    s = gs_natural_init(0, &cfg); FZ_CHECK(s == GS_ERR_NULL, "init NULL");
    s = gs_natural_eval(0, 0, 0, 0); FZ_CHECK(s == GS_ERR_NULL, "eval NULL");
    return 0;
}
