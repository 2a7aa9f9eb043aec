/* spin.h: gs_spin_init on fuzzed (v, zeta, psi, beta, q_i), then evaluation, grid
 * sampling, torque N(t), F2, gs_spin_from_natural and gs_purespin_eval. Invariants: a known
 * status; the instance and every output untouched on error; GS_OK outputs finite, samples
 * unit with w1 = v and |w23| = zeta (relative 1e-4), F2 >= 0, purespin unit. */
#include "fuzz_common.h"

#include "geoslew/spin.h"

#define NMAX 300u

static void check_sample(const gs_spin_t *sp, const gs_real_t q[4], const gs_real_t w[3])
{
    const double z = fabs((double)sp->cfg.zeta), w23 = sqrt((double)w[1] * w[1] + (double)w[2] * w[2]);
    FZ_FINITE(q, 4);
    FZ_FINITE(w, 3);
    FZ_CHECK(fz_unit(q, 1e-4), "spin sample |q| = %.9g", fz_norm(q, 4));
    FZ_CHECK(fabs((double)w[0] - (double)sp->cfg.v) <= 1e-5 * (fabs((double)sp->cfg.v) + fabs((double)sp->cfg.psi)) + 1e-30,
             "w1 %.9g vs v %.9g", (double)w[0], (double)sp->cfg.v);
    FZ_CHECK(fabs(w23 - z) <= 1e-4 * z + 1e-30, "|w23| %.9g vs zeta %.9g", w23, z);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static gs_real_t qs[4 * NMAX], ws[3 * NMAX];
    fz_t f = fz_init(data, size);
    gs_spin_cfg_t cfg, c0;
    gs_spin_t sp, sp0;
    gs_real_t J[3], w0[3], qi[4], pw[3];
    gs_status_t s;
    fz_guard_t g;
    {
        /* gs_spin_from_natural and gs_purespin_eval: pure functions */
        const gs_real_t J1 = fz_pos(&f), Js = fz_pos(&f), t = fz_real(&f);
        gs_real_t q[4];
        fz_reals(&f, w0, 3);
        fz_quat(&f, qi);
        fz_reals(&f, (gs_real_t *)&c0, sizeof c0 / sizeof(gs_real_t));
        cfg = c0;
        s = gs_spin_from_natural(J1, Js, w0, qi, &cfg);
        FZ_STATUS(s);
        if (s == GS_OK) {
            FZ_CHECK(fz_finite(cfg.v) && fz_finite(cfg.zeta) && fz_finite(cfg.psi) && fz_finite(cfg.beta) &&
                     fz_all_finite(cfg.q_i, 4) && cfg.zeta >= 0, "from_natural output");
            FZ_CHECK(fz_unit(cfg.q_i, 1e-5), "from_natural q_i");
        } else {
            FZ_CHECK(memcmp(&c0, &cfg, sizeof cfg) == 0, "from_natural wrote on error %d", (int)s);
        }
        fz_reals(&f, q, 4);
        fz_guard(&g, q, sizeof q);
        s = gs_purespin_eval(w0, qi, t, q);
        FZ_STATUS(s);
        if (s == GS_OK) { FZ_FINITE(q, 4); FZ_CHECK(fz_unit(q, 1e-5), "purespin |q| %.9g", fz_norm(q, 4)); }
        else { FZ_UNTOUCHED(&g, s); }
    }
    cfg.v = fz_real(&f);
    cfg.zeta = fz_real(&f);
    cfg.psi = fz_real(&f);
    cfg.beta = fz_real(&f);
    fz_quat(&f, cfg.q_i);
    J[0] = fz_pos(&f); J[1] = fz_pos(&f); J[2] = fz_pos(&f);
    memset(&sp, 0x5A, sizeof sp);
    sp0 = sp;
    s = gs_spin_init(&sp, &cfg);
    FZ_STATUS(s);
    if (s != GS_OK) {
        FZ_CHECK(memcmp(&sp0, &sp, sizeof sp) == 0, "init wrote *sp on error %d", (int)s);
        return 0;
    }
    FZ_CHECK(fz_finite(sp.alpha) && fz_finite(sp.motion.t_max) && sp.motion.t_max > 0, "derived alpha / t_max");
    while (fz_more(&f)) {
        const uint8_t op = fz_u8(&f) % 4u;
        gs_real_t t = fz_real(&f), dt = fz_real(&f), q[4], w[3], F2;
        const uint32_t n = 1u + (uint32_t)fz_u16(&f) % NMAX;
        uint32_t k;
        if (fz_u8(&f) & 1u) { t = (gs_real_t)((double)sp.motion.t_max * (double)fz_u16(&f) / 65535.0); }
        fz_reals(&f, q, 4);
        fz_reals(&f, w, 3);
        fz_reals(&f, pw, 3);
        switch (op) {
        case 0:
            fz_guard(&g, q, sizeof q);
            s = gs_spin_eval(&sp, t, q, w);
            FZ_STATUS(s);
            if (s == GS_OK) { check_sample(&sp, q, w); } else { FZ_UNTOUCHED(&g, s); }
            break;
        case 1:
            fz_guard(&g, qs, 4 * sizeof *qs * (n < 64u ? n : 64u));
            s = gs_spin_sample_grid(&sp, t, dt, n, qs, ws);
            FZ_STATUS(s);
            if (s != GS_OK) { FZ_UNTOUCHED(&g, s); break; }
            for (k = 0; k < n; ++k) { check_sample(&sp, &qs[4 * k], &ws[3 * k]); }
            break;
        case 2:
            fz_guard(&g, pw, sizeof pw);
            s = gs_spin_torque(&sp, J, t, pw);
            FZ_STATUS(s);
            if (s == GS_OK) { FZ_FINITE(pw, 3); } else { FZ_UNTOUCHED(&g, s); }
            break;
        default:
            F2 = fz_real(&f);
            fz_guard(&g, &F2, sizeof F2);
            s = gs_spin_f2(&sp, J, t, &F2);
            FZ_STATUS(s);
            if (s == GS_OK) { FZ_CHECK(fz_finite(F2) && F2 >= 0, "F2 = %g", (double)F2); } else { FZ_UNTOUCHED(&g, s); }
            break;
        }
    }
    return 0;
}
