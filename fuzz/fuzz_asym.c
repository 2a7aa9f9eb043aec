/* asym.h: gs_asym_init on fuzzed inertias (three distinct, near-symmetric, equal), rates
 * (pure spins, near the separatrix, raw) and attitudes, then direct samples. Invariants: a
 * known status; *a untouched on a failed init, q and w untouched on a failed sample (NULL
 * q or w allowed); after GS_OK init a kind GS_ASYM_KIND_*, h, energy >= 0 and t_max >= 0
 * finite, 0 <= m' <= 1, J positive with the triangle inequality; every GS_OK sample finite
 * with q unit (1e-4) and the motion torque-free: |J w| = h, 1/2 w.Jw = energy and the
 * inertial momentum q (J w) q* equal to its value at t = 0 (relative 2e-3 float, 1e-7
 * double, within the kernels' accuracy); GS_ERR_TIME exactly outside [0, t_max]. */
#include "fuzz_common.h"

#include "geoslew/asym.h"

#ifdef GS_REAL_DOUBLE
#define AS_TOL 1e-7
#else
#define AS_TOL 2e-3
#endif

/* v' = q v q* (body -> inertial), in double */
static void rot(const gs_real_t q[4], const double v[3], double o[3])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double t0 = 2.0 * (y * v[2] - z * v[1]);
    const double t1 = 2.0 * (z * v[0] - x * v[2]);
    const double t2 = 2.0 * (x * v[1] - y * v[0]);
    o[0] = v[0] + w * t0 + (y * t2 - z * t1);
    o[1] = v[1] + w * t1 + (z * t0 - x * t2);
    o[2] = v[2] + w * t2 + (x * t1 - y * t0);
}

/* J w / |J w| [unitless]: the body momentum scaled by the motion's |h| (1 when h = 0), in long
 * double, so that the rotations of the double build's momenta near DBL_MAX do not overflow the
 * harness's own arithmetic (a smoke run found inf - inf at h = 9.7e307) */
static void scaled_momentum(const gs_asym_t *a, const gs_real_t w[3], double o[3])
{
    const long double hs = ((double)a->h > 0.0) ? (long double)a->h : 1.0L;
    int i;
    for (i = 0; i < 3; ++i) { o[i] = (double)((long double)a->cfg.J[i] * (long double)w[i] / hs); }
}

static void check_sample(const gs_asym_t *a, const gs_real_t q[4], const gs_real_t w[3], const double hI0[3])
{
    const double *J0 = 0;
    double Jw[3], hI[3], e = 0.0, hn, scale;
    int i;
    (void)J0;
    FZ_FINITE(q, 4);
    FZ_FINITE(w, 3);
    FZ_CHECK(fz_unit(q, 1e-4), "asym sample |q| = %.9g (kind %d, J %a %a %a, w0 %a %a %a, q_i %a %a %a %a, mc %a, t_max %g)", fz_norm(q, 4), (int)a->kind,
             (double)a->cfg.J[0], (double)a->cfg.J[1], (double)a->cfg.J[2], (double)a->cfg.w0[0], (double)a->cfg.w0[1], (double)a->cfg.w0[2],
             (double)a->cfg.q_i[0], (double)a->cfg.q_i[1], (double)a->cfg.q_i[2], (double)a->cfg.q_i[3], (double)a->mc, (double)a->t_max);
    long double el = 0.0L, hl = 0.0L;
    for (i = 0; i < 3; ++i) {
        const long double jw = (long double)a->cfg.J[i] * (long double)w[i];
        Jw[i] = (double)a->cfg.J[i] * (double)w[i];
        el += 0.5L * jw * (long double)w[i];
        hl += jw * jw;
    }
    /* in long double: the double build's momenta may pass DBL_MAX when squared */
    e = (double)el;
    hn = (double)sqrtl(hl);
    scale = (double)a->h;
    FZ_CHECK(fabs(hn - (double)a->h) <= AS_TOL * (double)a->h + 1e-30, "|Jw| %.9g vs h %.9g (kind %d, mc %g)", hn, (double)a->h, (int)a->kind, (double)a->mc);
    FZ_CHECK(fabs(e - (double)a->energy) <= AS_TOL * (double)a->energy + 1e-30, "energy %.9g vs %.9g (kind %d, mc %g)", e, (double)a->energy, (int)a->kind, (double)a->mc);
    scaled_momentum(a, w, Jw);
    rot(q, Jw, hI);   /* the inertial momentum over |h|: conserved, each component within [-1, 1] */
    for (i = 0; i < 3; ++i) {
        FZ_CHECK(fabs(hI[i] - hI0[i]) <= 4 * AS_TOL + ((scale > 0.0) ? 1e-30 / scale : 1e-30), "inertial momentum %d: %.9g vs %.9g (h %g, kind %d, mc %g)", i, hI[i], hI0[i], scale,
                 (int)a->kind, (double)a->mc);
    }
}

static void read_cfg(fz_t *f, gs_asym_cfg_t *c)
{
    const uint8_t mode = fz_u8(f);
    int i;
    if (mode < 0x30u) {
        fz_reals(f, c->J, 3);
    } else {
        /* positive inertias satisfying the triangle inequality, some nearly equal */
        double J[3];
        for (i = 0; i < 3; ++i) { J[i] = 1.0 + (double)fz_u16(f) / 65535.0 * 9.0; }
        if (mode >= 0xC0u) { J[1] = J[0] * (1.0 + (double)(int8_t)fz_u8(f) * 1e-9); }
        if (J[0] >= J[1] + J[2]) { J[0] = 0.99 * (J[1] + J[2]); }
        if (J[1] >= J[0] + J[2]) { J[1] = 0.99 * (J[0] + J[2]); }
        if (J[2] >= J[0] + J[1]) { J[2] = 0.99 * (J[0] + J[1]); }
        {
            const double sc = ldexp(1.0, (int)(fz_u8(f) % 41u) - 20);
            for (i = 0; i < 3; ++i) { c->J[i] = (gs_real_t)(J[i] * sc); }
        }
    }
    if (fz_u8(f) < 0x30u) {
        fz_reals(f, c->w0, 3);
    } else {
        for (i = 0; i < 3; ++i) {
            const uint8_t z = fz_u8(f);
            c->w0[i] = (z < 0x30u) ? (gs_real_t)0 : (gs_real_t)((double)(int16_t)fz_u16(f) / 32767.0 * (z & 1u ? 1.0 : 1e-3));
        }
    }
    fz_quat(f, c->q_i);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f = fz_init(data, size);
    gs_asym_cfg_t cfg;
    static gs_asym_t a, a0;
    gs_status_t s;
    fz_guard_t gq, gw;
    double hI0[3] = {0, 0, 0};
    read_cfg(&f, &cfg);
    memset(&a, (int)fz_u8(&f), sizeof a);
    a0 = a;
    s = gs_asym_init(&a, &cfg);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&a, &a0, sizeof a) == 0, "init wrote *a on error %d", (int)s);
        return 0;
    }
    FZ_CHECK(a.kind == GS_ASYM_KIND_ASYM || a.kind == GS_ASYM_KIND_SPIN || a.kind == GS_ASYM_KIND_AXISYM, "kind %d", (int)a.kind);
    FZ_CHECK(fz_finite(a.h) && fz_finite(a.energy) && fz_finite(a.t_max) && a.h >= 0 && a.energy >= 0 && a.t_max >= 0,
             "h %g energy %g t_max %g", (double)a.h, (double)a.energy, (double)a.t_max);
    FZ_CHECK(a.mc >= 0 && a.mc <= 1, "mc %g", (double)a.mc);
    FZ_CHECK(cfg.J[0] > 0 && cfg.J[1] > 0 && cfg.J[2] > 0 && cfg.J[0] <= cfg.J[1] + cfg.J[2] && cfg.J[1] <= cfg.J[0] + cfg.J[2] &&
             cfg.J[2] <= cfg.J[0] + cfg.J[1], "init accepted J %g %g %g", (double)cfg.J[0], (double)cfg.J[1], (double)cfg.J[2]);
    {
        gs_real_t q[4], w[3];
        s = gs_asym_eval(&a, 0, q, w);
        FZ_CHECK(s == GS_OK, "eval at t = 0: %d", (int)s);
        {
            double Jw[3];
            scaled_momentum(&a, w, Jw);
            rot(q, Jw, hI0);
        }
        check_sample(&a, q, w, hI0);
    }
    while (fz_more(&f)) {
        gs_real_t t, q[4], w[3];
        const uint8_t m = fz_u8(&f);
        if (m & 1u) { t = (gs_real_t)((double)a.t_max * (double)fz_u16(&f) / 65535.0); }
        else { t = fz_real(&f); }
        fz_reals(&f, q, 4);
        fz_reals(&f, w, 3);
        fz_guard(&gq, q, sizeof q);
        fz_guard(&gw, w, sizeof w);
        s = gs_asym_eval(&a, t, (m & 2u) ? 0 : q, (m & 4u) ? 0 : w);
        FZ_STATUS(s);
        if (s != GS_OK) {
            FZ_UNTOUCHED(&gq, s);
            FZ_UNTOUCHED(&gw, s);
            if (fz_finite(t)) { FZ_CHECK(s != GS_ERR_TIME || t < 0 || t > a.t_max, "GS_ERR_TIME at t = %g <= t_max %g", (double)t, (double)a.t_max); }
            continue;
        }
        FZ_CHECK(t >= 0 && t <= a.t_max, "GS_OK at t = %g outside [0, %g]", (double)t, (double)a.t_max);
        if ((m & 6u) == 0u) { check_sample(&a, q, w, hI0); }
        else if (!(m & 2u)) { FZ_FINITE(q, 4); FZ_CHECK(fz_unit(q, 1e-4), "q alone not unit"); }
        else if (!(m & 4u)) { FZ_FINITE(w, 3); }
    }
    FZ_CHECK(gs_asym_init(0, &cfg) == GS_ERR_NULL, "init NULL");
    FZ_CHECK(gs_asym_eval(0, 0, 0, 0) == GS_ERR_NULL, "eval NULL");
    return 0;
}
